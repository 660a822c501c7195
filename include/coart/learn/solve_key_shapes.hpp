#pragma once
/// \file solve_key_shapes.hpp
/// Key shapes solved for a model's own blending: the phone key shapes K that make the model's
/// synthesis of the training phones closest to the training frames (an extension; the paper takes
/// key shapes from an animator).
///
/// Each training frame f inside a planned span is sum_m F_m(t_f) K_(p_m), linear in K. Collecting
/// the weights per phone into w_f (#phones), the key shapes minimize
///
///     sum_f |w_f^T K - y_f|^2 + ridge * |K - K_mean|^2          (y_f, K about the PCA mean)
///
/// with K_mean the phone means (data_key_shapes): a phone seen rarely stays near its mean, one
/// never seen keeps it. One #phones x #phones Cholesky solve for all channels; the result goes
/// through the training PCA like the means do.
///
///     m.info.key_shapes->solved = coart::solve_key_shapes(m, dataset, lag, {.ridge = 300});

#include <coart/core/precompiled.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/synth/planner.hpp>

#include <Eigen/Core>

namespace coart {

struct SolveKeyOptions {
  double ridge = 300;  ///< pull toward the phone means, in frames' worth (> 0)
  PlanOptions plan{};  ///< how the model plans (as in synthesis)
};

/// #phones by #C key shapes in channel space; needs the model's phone-mean key shapes.
template <class M>
Eigen::MatrixXd solve_key_shapes(const M& model, const Dataset& ds, double lag,
                                 const SolveKeyOptions& o = {});
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/solve_key_shapes.cpp>
#endif
