#pragma once
/// \file solve_context_keys.hpp
/// Context-dependent key offsets solved for a model's own blending (an extension, as
/// solve_key_shapes is for the phone keys). learn_context_keys takes each offset from the
/// frames at phone midpoints; but a blend rarely reaches its keys at the midpoints (each frame
/// mixes a phone with its neighbours), so those offsets are too small where the curves undershoot
/// and wrong where neighbours overlap. Here the offsets O (one row per context of `start`) are
/// the least-squares answer for the model's synthesis of the training frames:
///
///     frame_f = mu + sum_i w_fi (K_(p_i) - mu + sum_(c in ctx(i)) O_c)
///
///     minimize  sum_f |a_f^T O - r_f|^2 + ridge * |O - O_start|^2
///
/// with r_f the training frame minus the synthesis with the phone keys K alone, a_f the blend
/// weights of frame f summed per context (each sample counts toward its left, right and
/// triphone contexts), and O_start the midpoint offsets: a context seen rarely keeps them.
/// Each phone of the table also gets its own shift S(p) (the context (any, p, any), starting at
/// zero): the phone keys K were solved without the offsets, so their share of the offsets' mean
/// moves too. One #contexts x #contexts Cholesky solve for all channels.
///
/// The ridge is chosen by k-fold cross-validation over the recordings (piece u in fold u % k):
/// each fold's normal equations are summed once, each candidate ridge solves on the other folds
/// (their own midpoint offsets as O_start) and scores the held-out frames exactly from the
/// held-out fold's sums. The phone keys K stay those given (solved on all the training data).
///
///     const auto s = coart::solve_context_keys(m, ds, lag, m.info.key_shapes->solved, ck);
///     m.info.key_shapes->context = s.context;

#include <coart/core/precompiled.hpp>
#include <coart/learn/context_keys.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/synth/planner.hpp>

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace coart {

struct SolveContextOptions {
  std::vector<double> ridges = {3, 10, 30, 100, 300, 1000};  ///< cross-validation tries these
  int folds = 5;                    ///< over the recordings; fewer recordings: no solve
  std::size_t max_contexts = 6000;  ///< above this the normal equations are too large: no solve
  double lambda = 10;               ///< the midpoint offsets' shrinkage (learn_context_keys)
  PlanOptions plan{};               ///< how the model plans (as in synthesis)
};

struct ContextSolve {
  ContextKeys context;  ///< the solved offsets (the midpoint offsets when not `solved`)
  bool solved = false;  ///< false: too few recordings, too many contexts, or no ridge helped
  double ridge = 0;     ///< the ridge cross-validation chose
  /// (ridge, held-out RMSE) per candidate; infinity = the midpoint offsets unchanged
  std::vector<std::pair<double, double>> search;
};

/// Offsets for the contexts of `start` (learn_context_keys's), solved for the model's curves
/// with the phone keys `keys` (#phones by #C, channel space: the model's solved keys).
template <class M>
ContextSolve solve_context_keys(const M& model, const Dataset& ds, double lag,
                                const Eigen::MatrixXd& keys, const ContextKeys& start,
                                const SolveContextOptions& o = {});
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/solve_context_keys.cpp>
#endif
