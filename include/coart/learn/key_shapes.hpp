#pragma once
/// \file key_shapes.hpp
/// Data-driven key shapes: each phone's mean sample in the training channel space (the paper's
/// key shapes come from an animator; these are what the data says, for evaluation and defaults).
/// data_key_shapes (model/data_key_shapes.hpp) turns them into the key shapes a synthesis blends.

#include <coart/learn/dataset.hpp>
#include <coart/model/data_key_shapes.hpp>
#include <coart/model/model.hpp>

namespace coart {

/// Phone means of the sample frames of every utterance (lag applied), with the PCA basis.
/// Phones never sampled get NaN rows and count 0.
template <class = void>
ModelInfo::KeyShapes phone_mean_key_shapes(const Dataset& ds, double lag, std::size_t phone_count) {
  ModelInfo::KeyShapes ks;
  ks.channels = ds.channels;
  ks.frame = ds.frame;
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

}  // namespace coart
