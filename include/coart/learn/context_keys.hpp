#pragma once
/// \file context_keys.hpp
/// Learning context-dependent key shapes (model/context_keys.hpp) from the training samples:
/// each sample's frame (channel space, lag applied) minus its phone's mean is the residual to
/// explain; the left and right diphone offsets L(l, p), R(p, r) are fitted to it together
/// (backfitting: each the shrunk mean of what the other leaves), then the triphone offsets
/// T(l, p, r) to what both leave. Every mean is shrunk toward zero as sum / (n + lambda).
///
/// lambda is chosen by k-fold cross-validation over the recordings (pieces) of the training data
/// (choose_context_shrink): the error of predicting each held-out sample's frame by its phone
/// mean plus the offsets learned on the other folds. The cost is a few passes over the samples:
/// no curve fitting.
///
/// Example:
///     const double lambda = coart::choose_context_shrink(ds, lag, phones.size());
///     info.key_shapes->context = coart::learn_context_keys(ds, lag, phones.size(), lambda);

#include <coart/core/precompiled.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/model/context_keys.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <utility>
#include <vector>

namespace coart {

struct ContextKeyOptions {
  std::vector<double> shrink_grid = {2, 5, 10, 20, 50, 100};  ///< lambdas cross-validation tries
  int folds = 5;       ///< over the recordings; fewer recordings than folds: one a fold
  int iterations = 4;  ///< backfitting passes of the diphone offsets
};

namespace detail {
/// The samples of the data set: per piece, the phone ids in order and their frames (#S by #C).
struct ContextSamples {
  std::vector<std::vector<PhoneId>> ids;
  std::vector<Eigen::MatrixXd> frames;
};

/// The samples of every piece of `ds` (lag applied).
COART_FUNCTION ContextSamples context_samples(const Dataset& ds, double lag);

/// Phone means and context offsets from the pieces `use` of `cs`.
COART_FUNCTION std::pair<Eigen::MatrixXd, ContextKeys> fit_context_keys(
    const ContextSamples& cs, const std::vector<std::size_t>& use, std::size_t phone_count,
    double lambda, int iterations);
}  // namespace detail

/// The context offsets of the data set's samples (lag applied) with shrinkage lambda.
COART_FUNCTION ContextKeys learn_context_keys(const Dataset& ds, double lag,
                                              std::size_t phone_count, double lambda,
                                              const ContextKeyOptions& o = {});

/// The lambda of ContextKeyOptions::shrink_grid whose offsets best predict held-out samples
/// (k-fold over the pieces: piece u in fold u % k); the RMSE of each in `errors` when given.
/// Infinity (no offsets) wins when none helps; then learn_context_keys is not worth calling.
COART_FUNCTION double choose_context_shrink(
    const Dataset& ds, double lag, std::size_t phone_count, const ContextKeyOptions& o = {},
    std::vector<std::pair<double, double>>* errors = nullptr);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/context_keys.cpp>
#endif
