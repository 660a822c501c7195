// The bodies of coart/learn/solve_key_shapes.hpp (core/precompiled.hpp).
#include <coart/learn/solve_key_shapes.hpp>

#include <coart/learn/key_shapes.hpp>
#include <coart/model/midpoint_samples.hpp>
#include <coart/synth/render.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/small_symmetric.hpp>
#undef COART_DETAIL_INSIDE

namespace coart {

template <class M>
Eigen::MatrixXd solve_key_shapes(const M& model, const Dataset& ds, double lag,
                                 const SolveKeyOptions& o) {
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
#define COART_DETAIL_INSTANCES(D, N)                                        \
  template Eigen::MatrixXd solve_key_shapes<Model<Degree<D>, MaxOrder<N>>>( \
      const Model<Degree<D>, MaxOrder<N>>&, const Dataset&, double, const SolveKeyOptions&);
COART_MODEL_GRID(COART_DETAIL_INSTANCES)
#undef COART_DETAIL_INSTANCES
#endif
}  // namespace coart
