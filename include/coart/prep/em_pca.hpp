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

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>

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

namespace detail {
/// The principal axes inside the subspace spanned by the orthonormal columns of c (d by k):
/// d by k, ordered by decreasing variance (into `var`), each with its largest entry positive.
template <class = void>
Eigen::MatrixXd principal_axes(const Eigen::MatrixXd& centered, const Eigen::MatrixXd& c,
                               Eigen::VectorXd& var) {
  const double denom = static_cast<double>(std::max<Eigen::Index>(centered.rows() - 1, 1));
  const Eigen::MatrixXd proj = centered * c;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(proj.transpose() * proj / denom);
  const Eigen::Index kk = c.cols();
  Eigen::MatrixXd basis(c.rows(), kk);
  var.resize(kk);
  for (Eigen::Index i = 0; i < kk; ++i) {
    basis.col(i) = c * es.eigenvectors().col(kk - 1 - i);
    var[i] = std::max(0.0, es.eigenvalues()[kk - 1 - i]);
    Eigen::Index arg;
    basis.col(i).cwiseAbs().maxCoeff(&arg);
    if (basis(arg, i) < 0) basis.col(i) *= -1;
  }
  return basis;
}
}  // namespace detail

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
  const bool covariance =
      o.method == PcaOptions::Method::covariance ||
      (o.method == PcaOptions::Method::automatic && d <= o.covariance_max_channels);
  Eigen::MatrixXd c;
  if (covariance) {  // every component, exactly; the variance criterion below picks K
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(centered.transpose() * centered / denom);
    const Eigen::Index k = o.dims > 0 ? std::min<Eigen::Index>(o.dims, rank_cap) : rank_cap;
    c = es.eigenvectors().rightCols(std::max<Eigen::Index>(k, 1)).rowwise().reverse();
    p.iterations = 0;
  } else {
    c = em_pca_subspace(centered, std::max<Eigen::Index>(k_run, 1), o, p.iterations);
  }
  Eigen::VectorXd var;
  Eigen::MatrixXd basis = detail::principal_axes(centered, c, var);
  const Eigen::Index kk = basis.cols();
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

/// PCA whose subspace is chosen on weighted channels (column c times weights[c]), so that
/// channels in small units (a jaw rotation in radians beside expression coefficients near 1) are
/// not lost; K is chosen by the weighted variance. The result is an ordinary Pca of the
/// unweighted data: the same subspace, orthonormal in the data's own units, its axes and
/// variances those of the data inside it. Equal weights give em_pca(data, o).
template <class = void>
Pca weighted_pca(const Eigen::MatrixXd& data, const Eigen::VectorXd& weights,
                 const PcaOptions& o = {}) {
  if (weights.size() != data.cols())
    throw DimensionError("PCA: " + std::to_string(weights.size()) + " channel weights for " +
                         std::to_string(data.cols()) + " channels");
  if (!weights.allFinite() || (weights.array() <= 0).any())
    throw OptionError("PCA: channel weights must be finite and > 0");
  const Pca w = em_pca(data * weights.asDiagonal(), o);
  const Eigen::MatrixXd span = weights.cwiseInverse().asDiagonal() * w.basis;
  const Eigen::MatrixXd c = Eigen::HouseholderQR<Eigen::MatrixXd>(span).householderQ() *
                            Eigen::MatrixXd::Identity(span.rows(), span.cols());
  Pca p;
  p.mean = data.colwise().mean();
  const Eigen::MatrixXd centered = data.rowwise() - p.mean.transpose();
  p.total_variance = centered.squaredNorm() / static_cast<double>(data.rows() - 1);
  p.iterations = w.iterations;
  p.basis = detail::principal_axes(centered, c, p.variances);
  return p;
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_PCA template Eigen::MatrixXd em_pca_subspace<>(const Eigen::MatrixXd&,
                                                                 Eigen::Index, const PcaOptions&,
                                                                 int&);
COART_PRECOMPILED_PCA template Pca em_pca<>(const Eigen::MatrixXd&, const PcaOptions&);
COART_PRECOMPILED_PCA template Pca weighted_pca<>(const Eigen::MatrixXd&, const Eigen::VectorXd&,
                                                  const PcaOptions&);
#endif
}  // namespace coart
