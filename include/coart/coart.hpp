#pragma once
/// \file coart.hpp
/// The umbrella header for users: everything coart offers. coart's own headers never include it.

#include <coart/version.hpp>

#include <coart/core/concepts.hpp>
#include <coart/core/error.hpp>
#include <coart/core/nnls.hpp>
#include <coart/core/polynomial.hpp>

#include <coart/phone/alignment.hpp>
#include <coart/phone/phone_set.hpp>
#include <coart/phone/viseme_map.hpp>

#include <coart/prep/em_pca.hpp>
#include <coart/prep/fill_gaps.hpp>
#include <coart/prep/motion_track.hpp>
#include <coart/prep/resample.hpp>
#include <coart/prep/rigid_normalize.hpp>

#include <coart/learn/dataset.hpp>
#include <coart/learn/degree_sweep.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/lag.hpp>
#include <coart/learn/learner.hpp>
#include <coart/learn/ngram_table.hpp>
#include <coart/learn/relations.hpp>

#include <coart/model/model.hpp>
#include <coart/model/model_file.hpp>

#include <coart/eval/cohen_massaro.hpp>
#include <coart/eval/evaluate.hpp>
#include <coart/eval/metrics.hpp>
#include <coart/io/gltf.hpp>
#include <coart/io/key_set_json.hpp>
#include <coart/io/read.hpp>
#include <coart/io/write.hpp>
#include <coart/learn/solve_key_shapes.hpp>
#include <coart/synth/key_set.hpp>
#include <coart/synth/planner.hpp>
#include <coart/synth/render.hpp>
#include <coart/synth/stream.hpp>
#include <coart/synth/synthesize.hpp>
#include <coart/synth/viterbi.hpp>
// coart/io/obj_blendshapes.hpp and coart/io/npz.hpp are not included here: they need
// tinyobjloader and libzip linked.
