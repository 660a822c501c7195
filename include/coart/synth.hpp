#pragma once
/// \file synth.hpp
/// The umbrella header for synthesis only: read a model and key shapes, plan and render phone
/// sequences, stream them. No learning, PCA or evaluation code (coart/coart.hpp has everything);
/// coart's own headers never include it.

#include <coart/version.hpp>

#include <coart/core/blend_matrix.hpp>
#include <coart/core/concepts.hpp>
#include <coart/core/error.hpp>

#include <coart/phone/alignment.hpp>
#include <coart/phone/phone_set.hpp>
#include <coart/phone/viseme_map.hpp>

#include <coart/model/data_key_shapes.hpp>
#include <coart/model/dominance.hpp>
#include <coart/model/model.hpp>
#include <coart/model/model_file.hpp>

#include <coart/io/key_set_json.hpp>
#include <coart/synth/key_set.hpp>
#include <coart/synth/planner.hpp>
#include <coart/synth/render.hpp>
#include <coart/synth/stream.hpp>
#include <coart/synth/synthesize.hpp>
#include <coart/synth/viterbi.hpp>
