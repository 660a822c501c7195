#pragma once
/// \file em_pca.hpp
/// EM-PCA (Roweis, "EM Algorithms for PCA and SPCA", NIPS 1998): the principal subspace of
/// centred data by alternating least squares, without forming the d x d covariance. The paper
/// (sec. 4) uses it to reduce mouth motion to 5 PCA coefficients covering 97.5% of the variance.
///
///     data: #frames by d;  Pca::basis: d by K (orthonormal columns, by decreasing variance);
///     Pca::mean: d;  Pca::variances: K (per component);  Pca::total_variance
///
/// Each iteration costs O(n d K): E-step X = (C^T C)^-1 C^T Y, M-step C = Y X^T (X X^T)^-1. After
/// convergence the subspace is orthonormalized and rotated so its axes are the principal axes
/// (a K x K eigen-problem). K is fixed, or the least K whose components cover a variance fraction:
/// then EM runs with K_max = min(d, n - 1, 64) components and the leading ones are kept.
///
/// Up to PcaOptions::covariance_max_channels channels (1000) em_pca takes the exact route
/// instead: the d x d covariance and its eigenvectors, O(n d^2 + d^3), exact where EM converges
/// slowly (components of nearly equal or tiny variance: on BEAT2's 103 FLAME channels EM with 64
/// components stopped far from the principal subspace and lost the jaw). Above, EM, O(n d K) per
/// iteration: the covariance of 4000 channels already costs a minute and that of a dense mesh
/// does not fit (80,157 channels: 51 GB). The threshold is where neither route loses by more than
/// about 5x to the other, whether EM converges fast or runs to its iteration cap (bench/pca.cpp,
/// bench/README.md "pick the route by size").
///
/// Example:
///     auto pca = coart::em_pca(frames, coart::PcaOptions{.variance = 0.975});
///     Eigen::MatrixXd coeffs = pca.project(frames);     // #frames by K

#include <coart/core/precompiled.hpp>

#include <Eigen/Core>

#include <algorithm>

namespace coart {

struct PcaOptions {
  int dims = 0;             ///< K; 0 = choose by `variance`
  double variance = 0.975;  ///< the fraction to cover when dims == 0
  /// How the subspace is found: the d by d covariance and its eigenvectors (exact; fast up to a
  /// few thousand channels), or EM (the paper's route: no d by d matrix, for dense meshes);
  /// automatic = covariance up to `covariance_max_channels` channels, EM above.
  enum class Method { automatic, covariance, em } method = Method::automatic;
  int covariance_max_channels = 1000;
  int max_iterations = 500;
  double tolerance =
      1e-12;  ///< stop when the subspace moves less than this (1 - cos of principal angles)
  unsigned seed = 1;
};

struct Pca {
  Eigen::VectorXd mean;       ///< d
  Eigen::MatrixXd basis;      ///< d by K, orthonormal columns
  Eigen::VectorXd variances;  ///< K, decreasing
  double total_variance = 0;  ///< sum of all d variances
  int iterations = 0;

  Eigen::Index dims() const { return basis.cols(); }
  /// The fraction of the variance the K components cover, in [0, 1] (rounding can put the sum
  /// of all d variances a few ulps past the total).
  double covered() const {
    return total_variance > 0 ? std::min(1.0, variances.sum() / total_variance) : 1.0;
  }
  /// #frames by K coefficients of #frames by d data.
  Eigen::MatrixXd project(const Eigen::MatrixXd& data) const {
    return (data.rowwise() - mean.transpose()) * basis;
  }
  /// #frames by d reconstruction from #frames by K coefficients.
  Eigen::MatrixXd reconstruct(const Eigen::MatrixXd& coeffs) const {
    return (coeffs * basis.transpose()).rowwise() + mean.transpose();
  }
};

/// The subspace found by EM, K components. `centered` is #frames by d with zero column means.
COART_FUNCTION Eigen::MatrixXd em_pca_subspace(const Eigen::MatrixXd& centered, Eigen::Index k,
                                               const PcaOptions& o, int& iterations);

/// PCA of #frames by d data by EM. Throws NumericError for NaN, OptionError for a bad K.
COART_FUNCTION Pca em_pca(const Eigen::MatrixXd& data, const PcaOptions& o = {});

/// PCA whose subspace is chosen on weighted channels (column c times weights[c]), so that
/// channels in small units (a jaw rotation in radians beside expression coefficients near 1) are
/// not lost; K is chosen by the weighted variance. The result is an ordinary Pca of the
/// unweighted data: the same subspace, orthonormal in the data's own units, its axes and
/// variances those of the data inside it. Equal weights give em_pca(data, o).
COART_FUNCTION Pca weighted_pca(const Eigen::MatrixXd& data, const Eigen::VectorXd& weights,
                                const PcaOptions& o = {});
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/prep/em_pca.cpp>
#endif
