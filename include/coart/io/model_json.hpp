#pragma once
/// \file model_json.hpp
/// A model as JSON (what `coart info --json` prints): its options, info, every table with its
/// curves (monomial coefficients) and its fitted blends. Apart from model_file.hpp so that reading
/// and writing model files does not compile nlohmann_json.

#include <coart/core/precompiled.hpp>
#include <coart/model/model.hpp>
#include <coart/model/model_file.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace coart {

/// A fitted blend's parameters as JSON (its key shapes only as a flag).
COART_FUNCTION nlohmann::json blend_to_json(const ModelInfo::Blend& b);

/// The model as JSON: options, info, every table with its curves (monomial coefficients).
template <class M>
nlohmann::json model_to_json(const M& m);

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/model_json.cpp>
#endif
