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
#include <coart/learn/key_shapes.hpp>
#include <coart/model/midpoint_samples.hpp>
#include <coart/synth/render.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/small_symmetric.hpp>
#undef COART_DETAIL_INSIDE

namespace coart {

struct SolveKeyOptions {
  double ridge = 300;  ///< pull toward the phone means, in frames' worth (> 0)
  PlanOptions plan{};  ///< how the model plans (as in synthesis)
};

/// #phones by #C key shapes in channel space; needs the model's phone-mean key shapes.
template <class M>
Eigen::MatrixXd solve_key_shapes(const M& model, const Dataset& ds, double lag,
                                 const SolveKeyOptions& o = {}) {
  if (!model.info.key_shapes) throw OptionError("solve_key_shapes: the model has no phone means");
  if (!(o.ridge > 0)) throw OptionError("solve_key_shapes: the ridge must be > 0");
  const auto& ks = *model.info.key_shapes;
  const auto P = static_cast<Eigen::Index>(model.info.phones.size());
  const auto C = static_cast<Eigen::Index>(ks.channels.size());
  if (static_cast<Eigen::Index>(ds.channels.size()) != C)
    throw DimensionError("solve_key_shapes: the dataset's channels differ from the model's");
  const Eigen::RowVectorXd mu = ks.pca_mean.transpose();
  const Eigen::MatrixXd prior = data_key_shapes(model.info).rowwise() - mu;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(P, P), rhs = Eigen::MatrixXd::Zero(P, C);
  Planner<M> planner(model, o.plan);
  Renderer<Plan<M>> renderer;
  Eigen::VectorXd w(P);
  for (const auto& piece : ds.pieces) {
    if (piece.times.empty()) continue;
    const MidpointSamples samples = midpoint_samples(piece.phones, lag, piece.times);
    const std::vector<double>& times = samples.times;
    const std::vector<PhoneId>& ids = samples.phones;
    if (times.size() < 2) continue;
    const auto plan = planner.plan(times, ids);
    for (std::size_t f = 0; f < piece.times.size(); ++f) {
      const auto b = renderer.weights(plan, piece.times[f]);
      if (b.count == 0) continue;
      w.setZero();
      for (int m = 0; m < b.count; ++m)
        w[ids[static_cast<std::size_t>(b.sample[static_cast<std::size_t>(m)])]] +=
            b.weight[static_cast<std::size_t>(m)];
      gram.noalias() += w * w.transpose();
      rhs.noalias() += w * (piece.channels.row(static_cast<Eigen::Index>(f)) - mu);
    }
  }
  gram.diagonal().array() += o.ridge;
  Eigen::MatrixXd keys = rhs + o.ridge * prior;
  if (!detail::spd_solve(gram, keys))
    throw NumericError("solve_key_shapes: the normal equations are not positive definite");
  return pca_reconstruct(ks, keys);
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
#define COART_DETAIL_INSTANCES(D, N)                                        \
  COART_PRECOMPILED_MODELS(SOLVE, N)                                        \
  template Eigen::MatrixXd solve_key_shapes<Model<Degree<D>, MaxOrder<N>>>( \
      const Model<Degree<D>, MaxOrder<N>>&, const Dataset&, double, const SolveKeyOptions&);
COART_PRECOMPILED_MODEL_GRID(COART_DETAIL_INSTANCES)
#undef COART_DETAIL_INSTANCES
#endif
}  // namespace coart
