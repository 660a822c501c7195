// The bodies of coart/model/data_key_shapes.hpp (core/precompiled.hpp).
#include <coart/model/data_key_shapes.hpp>

#include <coart/core/error.hpp>

namespace coart {

COART_FUNCTION_BODY
Eigen::MatrixXd pca_reconstruct(const ModelInfo::KeyShapes& ks, const Eigen::MatrixXd& centred) {
  const Eigen::MatrixXd& b = ks.pca_basis;
  const Eigen::RowVectorXd mu = ks.pca_mean.transpose();
  return ((centred * b) * b.transpose()).rowwise() + mu;
}

COART_FUNCTION_BODY
Eigen::MatrixXd data_key_shapes(const ModelInfo& info) {
  if (!info.key_shapes) throw OptionError("the model has no data-driven key shapes");
  const auto& ks = *info.key_shapes;
  auto samples = [&](Eigen::Index p) {
    const std::uint32_t n = ks.counts.at(static_cast<std::size_t>(p));
    return n > 0 && ks.means.row(p).allFinite() ? double(n) : 0.0;
  };
  Eigen::MatrixXd keys = ks.means;
  Eigen::RowVectorXd grand = Eigen::RowVectorXd::Zero(keys.cols());
  double n = 0;
  for (Eigen::Index p = 0; p < keys.rows(); ++p)
    if (samples(p) > 0) grand += ks.means.row(p) * samples(p), n += samples(p);
  if (n > 0) grand /= n;
  for (Eigen::Index p = 0; p < keys.rows(); ++p) {
    if (samples(p) > 0) continue;
    Eigen::RowVectorXd cls = Eigen::RowVectorXd::Zero(keys.cols());
    double m = 0;
    for (Eigen::Index q = 0; q < keys.rows(); ++q)
      if (samples(q) > 0 && info.class_of.at(static_cast<std::size_t>(q)) ==
                                info.class_of.at(static_cast<std::size_t>(p)))
        cls += ks.means.row(q) * samples(q), m += samples(q);
    keys.row(p) = m > 0 ? Eigen::RowVectorXd(cls / m) : grand;
  }
  const Eigen::RowVectorXd mu = ks.pca_mean.transpose();
  return pca_reconstruct(ks, keys.rowwise() - mu);
}
}  // namespace coart
