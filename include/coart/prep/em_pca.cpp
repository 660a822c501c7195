// The bodies of coart/prep/em_pca.hpp (core/precompiled.hpp).
#include <coart/prep/em_pca.hpp>

#include <coart/core/error.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <cmath>
#include <random>
#include <string>

namespace coart {

namespace detail {
/// The principal axes inside the subspace spanned by the orthonormal columns of c (d by k):
/// d by k, ordered by decreasing variance (into `var`), each with its largest entry positive.
COART_FUNCTION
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

COART_FUNCTION_BODY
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

COART_FUNCTION_BODY
Pca em_pca(const Eigen::MatrixXd& data, const PcaOptions& o) {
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

COART_FUNCTION_BODY
Pca weighted_pca(const Eigen::MatrixXd& data, const Eigen::VectorXd& weights, const PcaOptions& o) {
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
}  // namespace coart
