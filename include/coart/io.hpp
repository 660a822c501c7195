#pragma once
/// \file io.hpp
/// The umbrella header for file formats: every reader and writer in coart/io (alignments, motion,
/// key-set and shape-bounds JSON, the model file and its JSON export, glTF rigs and animation, CSV,
/// Live Link Face, Rhubarb cues), with the synthesis layers they read into (coart/synth.hpp's
/// headers, not learning), the model file (model/model_file.hpp, model/visit_model_file.hpp) and
/// the atomic output files (core/output_set.hpp). coart's own headers never include it.
// coart/io/obj_blendshapes.hpp and coart/io/npz.hpp are not included here: they need
// tinyobjloader and libzip linked.

#include <coart/core/output_set.hpp>
#include <coart/model/model_file.hpp>
#include <coart/model/visit_model_file.hpp>

#include <coart/io/beat_json.hpp>
#include <coart/io/blendshape_csv.hpp>
#include <coart/io/c3d.hpp>
#include <coart/io/est.hpp>
#include <coart/io/gltf.hpp>
#include <coart/io/head_rotations.hpp>
#include <coart/io/json.hpp>
#include <coart/io/key_set_json.hpp>
#include <coart/io/label_file.hpp>
#include <coart/io/landmarks_csv.hpp>
#include <coart/io/live_link_csv.hpp>
#include <coart/io/model_json.hpp>
#include <coart/io/npy.hpp>
#include <coart/io/read.hpp>
#include <coart/io/recording_list.hpp>
#include <coart/io/rhubarb.hpp>
#include <coart/io/rig_targets.hpp>
#include <coart/io/shape_bounds_json.hpp>
#include <coart/io/target_key.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/io/trc.hpp>
#include <coart/io/write.hpp>
#include <coart/io/write_alignment.hpp>
#include <coart/io/write_animation.hpp>
