#pragma once
/// \file key_shapes.hpp
/// Data-driven key shapes: each phone's mean sample in the training channel space (the paper's
/// key shapes come from an animator; these are what the data says, for evaluation and defaults).

#include <coart/learn/dataset.hpp>
#include <coart/model/model.hpp>

namespace coart {

/// Phone means of the sample frames of every utterance (lag applied), with the PCA basis.
/// Phones never sampled get NaN rows and count 0.
inline ModelInfo::KeyShapes phone_mean_key_shapes(const Dataset& ds, double lag,
                                                  std::size_t phone_count) {
  ModelInfo::KeyShapes ks;
  ks.channels = ds.channels;
  const auto c = static_cast<Eigen::Index>(ds.channels.size());
  ks.means = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(phone_count), c);
  ks.counts.assign(phone_count, 0);
  const auto us = ds.utterances(lag);
  for (std::size_t i = 0; i < us.size(); ++i)
    for (const auto& s : phone_samples(us[i].times, us[i].phones)) {
      ks.means.row(s.id) += ds.pieces[i].channels.row(s.frame);
      ++ks.counts[s.id];
    }
  for (std::size_t p = 0; p < phone_count; ++p) {
    const auto row = static_cast<Eigen::Index>(p);
    if (ks.counts[p] > 0)
      ks.means.row(row) /= static_cast<double>(ks.counts[p]);
    else
      ks.means.row(row).setConstant(std::numeric_limits<double>::quiet_NaN());
  }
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

/// Phone key shapes in channel space from the model's phone means, reconstructed through the
/// training PCA so that truncation counts; a phone never seen in training takes its viseme
/// class's mean, else the mean of all phones. #phones by #C.
inline Eigen::MatrixXd data_key_shapes(const ModelInfo& info) {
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
