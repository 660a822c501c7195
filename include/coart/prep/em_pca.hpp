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
/// Example:
///     auto pca = coart::em_pca(frames, coart::PcaOptions{.variance = 0.975});
///     Eigen::MatrixXd coeffs = pca.project(frames);     // #frames by K

#include <coart/core/error.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <random>

namespace coart {

struct PcaOptions {
  int dims = 0;             ///< K; 0 = choose by `variance`
  double variance = 0.975;  ///< the fraction to cover when dims == 0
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
  double covered() const { return total_variance > 0 ? variances.sum() / total_variance : 1.0; }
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
template <class = void>
Eigen::MatrixXd em_pca_subspace(const Eigen::MatrixXd& centered, Eigen::Index k,
                                const PcaOptions& o, int& iterations) {
  const Eigen::Index d = centered.cols();
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd c(d, k);
  for (Eigen::Index i = 0; i < c.size(); ++i) c.data()[i] = g(rng);
  c = Eigen::HouseholderQR<Eigen::MatrixXd>(c).householderQ() * Eigen::MatrixXd::Identity(d, k);
  iterations = 0;
  for (int it = 0; it < o.max_iterations; ++it) {
    ++iterations;
    // E-step: X (k x n) = (C^T C)^-1 C^T Y^T; with orthonormal C, C^T C = I.
    const Eigen::MatrixXd x = c.transpose() * centered.transpose();
    // M-step: C = Y^T X^T (X X^T)^-1
    const Eigen::MatrixXd xxt = x * x.transpose();
    Eigen::MatrixXd c_new =
        (centered.transpose() * x.transpose()) * xxt.ldlt().solve(Eigen::MatrixXd::Identity(k, k));
    c_new = Eigen::HouseholderQR<Eigen::MatrixXd>(c_new).householderQ() *
            Eigen::MatrixXd::Identity(d, k);
    // subspace change: singular values of C^T C_new are the cosines of the principal angles
    const Eigen::VectorXd cosines =
        Eigen::JacobiSVD<Eigen::MatrixXd>(c.transpose() * c_new).singularValues();
    c = c_new;
    if (1.0 - cosines.minCoeff() < o.tolerance) break;
  }
  return c;
}

/// PCA of #frames by d data by EM. Throws NumericError for NaN, OptionError for a bad K.
template <class = void>
Pca em_pca(const Eigen::MatrixXd& data, const PcaOptions& o = {}) {
  if (!data.allFinite())
    throw NumericError("PCA: the data contains NaN or infinity (fill gaps first)");
  const Eigen::Index n = data.rows(), d = data.cols();
  if (n < 2 || d < 1) throw OptionError("PCA: needs at least 2 frames and 1 channel");
  if (o.dims < 0 || o.dims > d)
    throw OptionError("PCA: " + std::to_string(o.dims) + " dimensions asked of " +
                      std::to_string(d) + " channels");
  if (o.dims == 0 && !(o.variance > 0 && o.variance <= 1))
    throw OptionError("PCA: the variance fraction must be in (0, 1]");
  Pca p;
  p.mean = data.colwise().mean();
  const Eigen::MatrixXd centered = data.rowwise() - p.mean.transpose();
  const double denom = static_cast<double>(n - 1);
  p.total_variance = centered.squaredNorm() / denom;
  const Eigen::Index rank_cap = std::min<Eigen::Index>(d, n - 1);
  const Eigen::Index k_run =
      o.dims > 0 ? std::min<Eigen::Index>(o.dims, rank_cap) : std::min<Eigen::Index>(rank_cap, 64);
  Eigen::MatrixXd c = em_pca_subspace(centered, std::max<Eigen::Index>(k_run, 1), o, p.iterations);
  // rotate to the principal axes inside the subspace
  const Eigen::MatrixXd proj = centered * c;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(proj.transpose() * proj / denom);
  const Eigen::Index kk = c.cols();
  Eigen::MatrixXd basis(d, kk);
  Eigen::VectorXd var(kk);
  for (Eigen::Index i = 0; i < kk; ++i) {
    basis.col(i) = c * es.eigenvectors().col(kk - 1 - i);
    var[i] = std::max(0.0, es.eigenvalues()[kk - 1 - i]);
    // a deterministic sign: the largest entry positive
    Eigen::Index arg;
    basis.col(i).cwiseAbs().maxCoeff(&arg);
    if (basis(arg, i) < 0) basis.col(i) *= -1;
  }
  Eigen::Index keep = kk;
  if (o.dims == 0) {
    double acc = 0;
    for (keep = 0; keep < kk;) {
      acc += var[keep++];
      if (acc >= o.variance * p.total_variance * (1 - 1e-12)) break;
    }
  }
  p.basis = basis.leftCols(keep);
  p.variances = var.head(keep);
  return p;
}

}  // namespace coart
