#pragma once
/// \file blend_keys.hpp
/// Key shapes solved for any blending method: the phone key shapes K that make a method's blend
/// of the training samples closest to the training frames. Each frame is
/// origin + sum_i w_fi (K_p(i) - origin), linear in K, so K minimizes
///
///     sum_f |sum_i w_fi (K_p(i) - origin) - (y_f - origin)|^2 + ridge * |K - prior|^2
///
/// with one #phones x #phones Cholesky solve for every channel. `prior` (the phone means) keeps a
/// rarely seen phone near its mean and an unseen one at it. Each method gets keys solved for its
/// own weights, which is what a fair comparison of methods needs.
///
///     auto pieces = coart::blend_pieces(dataset, lag);                 // once
///     std::vector<coart::BlendMatrix> w = ...;                          // one per piece
///     Eigen::MatrixXd K = coart::solve_blend_keys(pieces, w, prior, origin, 300);
///
/// prior: #phones by #C (channel space); origin: #C; result: #phones by #C.

#include <coart/core/blend_matrix.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/learn/dataset.hpp>

#include <Eigen/Core>

#include <vector>

namespace coart {

/// One piece of training data as blending methods see it: samples at the phone midpoints (motion
/// time) and the frames from the first to the last sample.
struct BlendPiece {
  std::vector<double> sample_times;  ///< #S, increasing
  std::vector<PhoneId> phones;       ///< #S
  std::vector<double> durations;     ///< #S, phone durations (s)
  std::vector<double> times;         ///< #F frames between the first and the last sample
  Eigen::MatrixXd frames;            ///< #F by #C, channel space
};

/// Fill b.times and b.frames with the frames (`times`, #frames by #C `frames`) from b's first to
/// its last sample.
COART_FUNCTION void take_frames_between_samples(const std::vector<double>& times,
                                                const Eigen::MatrixXd& frames, BlendPiece& b);

/// The pieces of a dataset with phones moved by +lag; pieces with fewer than two samples are
/// left out.
COART_FUNCTION std::vector<BlendPiece> blend_pieces(const Dataset& ds, double lag);

/// Key shapes (#phones by #C) for the blends (one BlendMatrix per piece, #frames rows over the
/// piece's samples); ridge > 0.
COART_FUNCTION Eigen::MatrixXd solve_blend_keys(const std::vector<BlendPiece>& pieces,
                                                const std::vector<BlendMatrix>& blends,
                                                const Eigen::MatrixXd& prior,
                                                const Eigen::VectorXd& origin, double ridge);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/blend_keys.cpp>
#endif
