#pragma once
/// \file synth.hpp
/// The umbrella header for synthesis: read a model file, make key sets, plan and render phone
/// sequences, stream them. The layers core, phone, model (with the model file) and synth; no
/// preparation, learning, PCA, evaluation, file formats or JSON code (coart/learn.hpp,
/// coart/eval.hpp, coart/io.hpp; coart/coart.hpp has everything). coart's own headers never
/// include it.

#include <coart/version.hpp>

#include <coart/core/blend_matrix.hpp>
#include <coart/core/concepts.hpp>
#include <coart/core/error.hpp>
#include <coart/core/motion_track.hpp>
#include <coart/core/nnls.hpp>
#include <coart/core/polynomial.hpp>

#include <coart/phone/alignment.hpp>
#include <coart/phone/phone_set.hpp>
#include <coart/phone/viseme_map.hpp>

#include <coart/model/data_key_shapes.hpp>
#include <coart/model/dominance.hpp>
#include <coart/model/model.hpp>
#include <coart/model/model_file.hpp>
#include <coart/model/ngram_table.hpp>
#include <coart/model/visit_model_file.hpp>
#include <coart/model/visit_model_type.hpp>

#include <coart/synth/context_overrides.hpp>
#include <coart/synth/key_set.hpp>
#include <coart/synth/planner.hpp>
#include <coart/synth/render.hpp>
#include <coart/synth/shape_bounds.hpp>
#include <coart/synth/stream.hpp>
#include <coart/synth/synthesize.hpp>
#include <coart/synth/visemes.hpp>
#include <coart/synth/viterbi.hpp>
