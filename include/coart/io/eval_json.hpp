#pragma once
/// \file eval_json.hpp
/// An evaluation as JSON (what `coart eval --json` prints): eval_json(result, keys, paper) gives
/// the frames, phones and lip aperture scored, every method's scores (RMSE, correlation, the
/// bilabial aperture error, range and jerk ratios, closures, per channel) under its id, with its
/// label (eval/method_label.hpp) and its paired-bootstrap intervals, the differences of the
/// learned methods against the others, the coverage of the n-gram plan, the method synthesis
/// writes by default ("synthesis") and the one of lowest RMSE ("best"). A method whose
/// predictions equal an earlier one's (in method_order()) has "same_as": that one's id. Numbers
/// that are not finite are null.
///
///     const coart::EvalResult r = coart::evaluate(model, motion, phones, o);
///     std::cout << coart::dump_json(coart::eval_json(r, o.keys), 2) << "\n";  // io/json.hpp
///
/// `paper`: scored under the paper's planning, where synthesis writes the n-gram curves.

#include <coart/core/precompiled.hpp>
#include <coart/eval/bootstrap.hpp>
#include <coart/eval/evaluate.hpp>
#include <coart/eval/method_label.hpp>
#include <coart/io/method_order.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <string>
#include <vector>

namespace coart {

/// The JSON of an evaluation scored with the key source `keys` (see the file comment).
COART_FUNCTION nlohmann::json eval_json(const EvalResult& r, KeySource keys, bool paper = false);

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/eval_json.cpp>
#endif
