#pragma once
/// \file cross_validation_json.hpp
/// cross_validation_json(cv): the results of cross_validate (app/cross_validation.hpp) as JSON,
/// the document `coart cv --json` prints:
///
///     {"by_take": false,
///      "folds": [{"fold": 0, "lag": 0.03, "frames": 1230, "take": 0, "start": 0.4, "end": 12.9,
///                 "methods": {"learned": {"rmse": 0.061, "corr": 0.71}, ...}}, ...],
///      "mean": {"learned": {"rmse": 0.062, "corr": 0.70, "frames": 4918,
///                           "label": "learned curves"}, ...}}
///
/// A fold held out by take lists its takes ("takes": [0, 3]) instead of a take's time block.
/// "frames" of a mean is fewer than the folds' frames together when some fold's model lacks the
/// method (PooledScores::frames).
///
///     std::cout << coart::dump_json(coart::cross_validation_json(cv, options.by_take), 2);

#include <coart/app/cross_validation.hpp>
#include <coart/eval/method_label.hpp>

#include <nlohmann/json.hpp>

namespace coart {

/// One held-out set: its fold, lag, frames, where it is (the takes, or a take's time block) and
/// each method's RMSE and correlation.
inline nlohmann::json held_out_json(const HeldOutScores& b, bool by_take) {
  nlohmann::json row = {{"fold", b.fold},
                        {"lag", b.lag},
                        {"frames", static_cast<double>(b.frames)},
                        {"methods", nlohmann::json::object()}};
  if (by_take)
    row["takes"] = b.takes;
  else
    row.update({{"take", b.takes.at(0)}, {"start", b.start}, {"end", b.end}});
  for (const auto& m : b.methods)
    row["methods"][m.method] = {{"rmse", m.scores.rmse}, {"corr", m.scores.corr}};
  return row;
}

/// The whole cross-validation: every held-out set ("folds"), the pooled scores ("mean") and
/// whether the sets are whole takes ("by_take", as the options said).
inline nlohmann::json cross_validation_json(const CrossValidation& cv, bool by_take) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& b : cv.blocks) rows.push_back(held_out_json(b, by_take));
  nlohmann::json mean = nlohmann::json::object();
  for (const auto& m : cv.pooled)
    mean[m.method] = {{"rmse", m.rmse},
                      {"corr", m.corr},
                      {"frames", static_cast<double>(m.frames)},
                      {"label", method_label(m.method)}};
  return {{"folds", rows}, {"mean", mean}, {"by_take", by_take}};
}

}  // namespace coart
