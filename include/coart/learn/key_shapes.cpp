// The bodies of coart/learn/key_shapes.hpp (core/precompiled.hpp).
#include <coart/learn/key_shapes.hpp>

#include <cmath>
#include <limits>

namespace coart {

COART_FUNCTION_BODY
ModelInfo::KeyShapes phone_mean_key_shapes(const Dataset& ds, double lag, std::size_t phone_count) {
  ModelInfo::KeyShapes ks;
  ks.channels = ds.channels;
  ks.frame = ds.frame;
  const auto c = static_cast<Eigen::Index>(ds.channels.size());
  const auto us = ds.utterances(lag);
  std::vector<std::vector<PhoneSample>> samples;
  for (const auto& u : us) samples.push_back(phone_samples(u.times, u.phones));
  PhoneMeans pm = phone_means(
      samples, [&](std::size_t u) -> const Eigen::MatrixXd& { return ds.pieces[u].channels; },
      phone_count, c);
  ks.means = std::move(pm.means);
  ks.counts = std::move(pm.counts);
  for (std::size_t p = 0; p < phone_count; ++p)
    if (ks.counts[p] == 0)
      ks.means.row(static_cast<Eigen::Index>(p))
          .setConstant(std::numeric_limits<double>::quiet_NaN());
  ks.pca_mean = ds.pca.mean;
  ks.pca_basis = ds.pca.basis;
  ks.lo = Eigen::VectorXd::Constant(c, INFINITY);
  ks.hi = Eigen::VectorXd::Constant(c, -INFINITY);
  for (const auto& piece : ds.pieces)
    if (piece.channels.rows() > 0) {
      ks.lo = ks.lo.cwiseMin(piece.channels.colwise().minCoeff().transpose());
      ks.hi = ks.hi.cwiseMax(piece.channels.colwise().maxCoeff().transpose());
    }
  if (!ks.lo.allFinite()) ks.lo.resize(0), ks.hi.resize(0);
  return ks;
}
}  // namespace coart
