#pragma once
/// \file learn_model.hpp
/// learn_model<M>: a model the way `coart learn` makes it, in one call. The recipe
/// (learn/learn_recipe.hpp, `--preset best|paper`) says what is learned; learn_model does it in
/// order:
///   1. the paper's n-gram curves (learn<M>, shrinkage lambda),
///   2. each phone's mean frame at its midpoint (the paper's keys) and the shared Cohen-Massaro
///      baseline fitted to them,
///   3. when the recipe fits blends: every method's blend (linear, Cohen-Massaro at full strength,
///      the learned dominance) and key shapes solved for the curves' own blending, one ridge
///      chosen by cross-validation (learn/fit_blends.hpp, learn/solve_key_shapes.hpp),
///   4. when the recipe asks for context keys: their shrinkage chosen by cross-validation over the
///      recordings, kept when they predict held-out samples better than the phone means, then
///      solved for the curves' blending (learn/context_keys.hpp, learn/solve_context_keys.hpp).
/// What was chosen on the way comes back as values beside the model.
///
///     coart::Dataset ds = ...;                              // learn/dataset.hpp
///     const coart::LearnRecipe recipe = coart::learn_recipe("best");
///     auto [model, report] = coart::learn_model<coart::Model<3, 3>>(ds, 0.15, recipe);
///     // report.key_ridge_search, report.context_shrink, ...; save with model/model_file.hpp
///
/// Progress (optional) is told what is being done ("fitting the Cohen-Massaro baseline",
/// "learning order 3: 120/840 pieces", ...) and when a step ends.

#include <coart/eval/evaluate.hpp>  // fit_cohen_massaro
#include <coart/learn/context_keys.hpp>
#include <coart/learn/fit_blends.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/learn_recipe.hpp>
#include <coart/learn/learner.hpp>
#include <coart/learn/solve_context_keys.hpp>
#include <coart/learn/solve_key_shapes.hpp>

#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace coart {

/// Where learn_model tells what it does: `step` with a line of progress, `done` at the end of a
/// step. Either may be empty.
struct LearnProgress {
  std::function<void(const std::string&)> step;
  std::function<void()> done;
};

/// What learn_model chose, as values.
struct LearnReport {
  KeyRidgeSearch key_ridge_search;                   ///< empty when the ridge was given
  std::optional<ExponentChoice> dominance_exponent;  ///< when the recipe let the folds decide
  bool context_tried = false;                        ///< the recipe asked for context keys
  /// (lambda, held-out RMSE) per candidate shrinkage; lambda infinity = no context keys
  std::vector<std::pair<double, double>> context_shrink_search;
  double context_shrink = INFINITY;  ///< the chosen lambda; infinity = no context keys kept
  std::size_t contexts = 0;          ///< contexts learned at the phone midpoints
  bool context_solve_tried = false;  ///< context keys kept and key shapes solved to solve them for
  ContextSolve context_solve;        ///< its search and choice (its offsets are in the model)
};

template <class M>
struct LearnedModel {
  M model;
  LearnReport report;
};

/// Learn a model of type M from `ds` with its phones moved by +lag, as `recipe` says (above).
/// Throws OptionError when the recipe's dominance features are not known, or the data too few to
/// fit blends.
template <class M>
LearnedModel<M> learn_model(const Dataset& ds, double lag, const LearnRecipe& recipe,
                            const LearnProgress& progress = {}) {
  auto step = [&](const std::string& what) {
    if (progress.step) progress.step(what);
  };
  auto done = [&] {
    if (progress.done) progress.done();
  };
  LearnedModel<M> out;
  LearnReport& report = out.report;
  LearnOptions lo = learn_options(recipe);
  if (progress.step)
    lo.progress = [&](int order, std::size_t finished, std::size_t total) {
      step("learning order " + std::to_string(order) + ": " + std::to_string(finished) + "/" +
           std::to_string(total) + " pieces");
    };
  out.model = learn<M>(ds.utterances(lag), lo);
  M& m = out.model;
  done();
  m.info.lag = lag;
  m.info.pca_covered = ds.pca.covered();
  m.info.key_shapes = phone_mean_key_shapes(ds, lag, m.info.phones.size());

  step("fitting the Cohen-Massaro baseline");
  std::vector<Eigen::MatrixXd> channels;
  channels.reserve(ds.pieces.size());
  for (const auto& p : ds.pieces) channels.push_back(p.channels);
  const CohenMassaro cm = fit_cohen_massaro(channels, ds.utterances(lag), data_key_shapes(m.info));
  done();
  m.info.cm_theta = cm.theta;
  m.info.cm_c = cm.c;

  if (recipe.fits_blends()) {  // every method gets its own keys
    BlendFitOptions bo = blend_fit_options(recipe);
    bo.progress = progress.step;
    const BlendFit bf = fit_blends(ds, lag, m.info, bo);
    m.info.blends = bf.blends;
    m.info.blend_ridge = bf.ridge;
    report.key_ridge_search = bf.search;
    report.dominance_exponent = bf.exponent;
    step("solving key shapes for the model's blending");
    SolveKeyOptions so;
    so.ridge = bf.ridge;
    m.info.key_shapes->solved = solve_key_shapes(m, ds, lag, so);
    m.info.key_shapes->solved_ridge = bf.ridge;
    done();
  }

  if (recipe.context) {
    report.context_tried = true;
    step("choosing the context keys' shrinkage");
    report.context_shrink =
        choose_context_shrink(ds, lag, m.info.phones.size(), {}, &report.context_shrink_search);
    if (std::isfinite(report.context_shrink)) {
      m.info.key_shapes->context =
          learn_context_keys(ds, lag, m.info.phones.size(), report.context_shrink);
      report.contexts = m.info.key_shapes->context.keys.size();
      if (m.info.key_shapes->solved.rows() > 0) {  // the offsets solved for the curves
        step("solving the context keys for the model's blending");
        SolveContextOptions co;
        co.lambda = report.context_shrink;
        report.context_solve_tried = true;
        report.context_solve = solve_context_keys(m, ds, lag, m.info.key_shapes->solved,
                                                  m.info.key_shapes->context, co);
        m.info.key_shapes->context = report.context_solve.context;
        report.context_solve.context = {};  // the model holds them
      }
    }
    done();
  }
  return out;
}

}  // namespace coart
