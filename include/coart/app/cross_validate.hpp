#pragma once
/// \file cross_validate.hpp
/// cross_validate<M>: k-fold cross-validation of the recipe that learn_model follows, the way
/// `coart cv` does it, with the scores as values. Each fold learns a model from the other folds
/// only (its own PCA, its own lag when none is given, learn_model with the recipe) and scores
/// its held-out part beside the baselines (evaluate_set). Two ways to fold the takes:
///   - time blocks (default): each take cut into `folds` contiguous blocks of its phones' span;
///     fold f holds out block f of every take (each take's block scored on its own) and learns
///     from the rest of every take;
///   - by take: whole takes held out, take i in fold i % folds (at most one fold a take); the
///     takes of a fold are scored as one set (frame-weighted).
/// Each fold's model is scored as a model file holds it (model_to_bytes, then model_from_bytes:
/// its numbers in single precision), so the scores are those of the model a user saves and loads.
///
///     std::vector<coart::TakeInput> takes = ...;            // learn/dataset.hpp
///     coart::CrossValidateOptions o;
///     o.folds = 4;
///     o.lag = 0.15;                                         // NaN: searched in each fold
///     const coart::CrossValidation cv = coart::cross_validate<coart::TriphoneModel>(
///         takes, coart::learn_recipe("best"), o);
///     for (const auto& m : cv.pooled) std::printf("%s %.4f\n", m.method.c_str(), m.rmse);
///
/// Pooling: over the held-out sets, RMSE as the root of the frame-weighted mean squared error,
/// correlation as the frame-weighted mean, each over the held-out sets that score the method: a
/// method some fold's model lacks (context keys, kept only where data are enough) is pooled over
/// fewer frames (PooledScores::frames), and is then not comparable with the others.
///
/// Progress (optional, as learn_model's): "fold 1/4", what each fold's learning does, and the
/// end of each step.

#include <coart/app/cross_validation.hpp>
#include <coart/app/learn_model.hpp>
#include <coart/eval/evaluate.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/learn/lag.hpp>
#include <coart/learn/learn_recipe.hpp>
#include <coart/model/model_file.hpp>
#include <coart/synth/key_set.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace coart {

/// Cross-validate learning M with `recipe` on `takes` (motion, phones and range each), as the
/// file comment says. Throws OptionError for fewer than two folds, by take with one take, a take
/// without phones in its range, and what build_dataset, learn_model and evaluate_set throw.
template <class M>
CrossValidation cross_validate(const std::vector<TakeInput>& takes, const LearnRecipe& recipe,
                               const CrossValidateOptions& o = {},
                               const LearnProgress& progress = {}) {
  if (o.folds < 2) throw OptionError("cross-validation: at least two folds");
  if (o.by_take && takes.size() < 2)
    throw OptionError("cross-validation by take: needs two recordings or more");
  const std::vector<std::pair<double, double>> span = phone_spans(takes);
  CrossValidation cv;
  cv.folds = cross_validation_fold_count(takes, o);
  for (int f = 0; f < cv.folds; ++f) {
    if (progress.step)
      progress.step("fold " + std::to_string(f + 1) + "/" + std::to_string(cv.folds));
    CrossValidationFold fold = cross_validation_fold(takes, span, f, cv.folds, o.by_take);
    const Dataset ds = build_dataset(fold.train, o.dataset);
    double lag = o.lag;
    if (std::isnan(lag)) {
      LagOptions lo;
      lo.learn = learn_options(recipe);
      lag = estimate_lag(ds, lo).best;
    }
    // the model as its file holds it
    const M m = model_from_bytes<M>(model_to_bytes(learn_model<M>(ds, lag, recipe, progress).model),
                                    "fold " + std::to_string(f + 1));
    EvalOptions eo = o.eval;
    if (o.paper) eo.plan = PlanOptions::paper();
    eo.keys = o.keys                                   ? *o.keys
              : !o.paper && KeySet::has_solved(m.info) ? KeySource::solved
                                                       : KeySource::data;
    for (std::size_t t = 0; t < fold.tests.size(); ++t) {
      const EvalResult r = evaluate_set(m, fold.tests[t], eo);
      HeldOutScores& s = fold.where[t];
      s.lag = lag;
      s.frames = r.learned.frames;
      s.methods = detail::method_scores(r);
      cv.frames += s.frames;
      cv.blocks.push_back(std::move(s));
    }
  }
  if (progress.done) progress.done();
  detail::pool_scores(cv);
  return cv;
}

}  // namespace coart
