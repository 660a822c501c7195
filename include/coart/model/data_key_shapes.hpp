#pragma once
/// \file data_key_shapes.hpp
/// The key shapes a model's phone means give (learn/key_shapes.hpp records the means), for
/// synthesis and evaluation. Needs only the model, not the learning code.

#include <coart/core/error.hpp>
#include <coart/model/model.hpp>

#include <Eigen/Core>

namespace coart {

/// Phone key shapes in channel space from the model's phone means, reconstructed through the
/// training PCA so that truncation counts; a phone never seen in training takes its viseme
/// class's mean, else the mean of all phones. #phones by #C.
template <class = void>
Eigen::MatrixXd data_key_shapes(const ModelInfo& info) {
  if (!info.key_shapes) throw OptionError("the model has no data-driven key shapes");
  const auto& ks = *info.key_shapes;
  const Eigen::MatrixXd& b = ks.pca_basis;
  Eigen::MatrixXd keys = ks.means;
  Eigen::RowVectorXd grand = Eigen::RowVectorXd::Zero(keys.cols());
  double n = 0;
  for (Eigen::Index p = 0; p < keys.rows(); ++p)
    if (ks.counts[static_cast<std::size_t>(p)] > 0)
      grand += ks.means.row(p) * ks.counts[static_cast<std::size_t>(p)],
          n += ks.counts[static_cast<std::size_t>(p)];
  if (n > 0) grand /= n;
  for (Eigen::Index p = 0; p < keys.rows(); ++p) {
    if (ks.counts[static_cast<std::size_t>(p)] > 0) continue;
    Eigen::RowVectorXd cls = Eigen::RowVectorXd::Zero(keys.cols());
    double m = 0;
    for (Eigen::Index q = 0; q < keys.rows(); ++q)
      if (ks.counts[static_cast<std::size_t>(q)] > 0 &&
          info.class_of.at(static_cast<std::size_t>(q)) ==
              info.class_of.at(static_cast<std::size_t>(p)))
        cls += ks.means.row(q) * ks.counts[static_cast<std::size_t>(q)],
            m += ks.counts[static_cast<std::size_t>(q)];
    keys.row(p) = m > 0 ? Eigen::RowVectorXd(cls / m) : grand;
  }
  // through the PCA: mean + B B^T (key - mean)
  const Eigen::RowVectorXd mu = ks.pca_mean.transpose();
  return ((keys.rowwise() - mu) * b * b.transpose()).rowwise() + mu;
}

}  // namespace coart
