#pragma once
/// \file nnls.hpp
/// Non-negative least squares for small systems: minimize ||A x - b||^2 subject to x >= 0, where
/// A is K x N with N <= 16 known at compile time (K any). This is eq. 1 and eq. 5 of the paper:
/// a frame P_T expressed as a non-negative blend of the n phoneme samples around it.
///
/// The solver is Lawson-Hanson's active-set method run on the normal equations (N x N Gram
/// matrix G = A^T A, c = A^T b). Each step solves a fixed-size N x N system, with the inactive
/// variables masked out, by a pivoted LDL^T whose tiny pivots are treated as zero, so collinear
/// or zero columns and K < N are handled. It is exact (finite termination at the optimum, up to
/// rounding) and allocates nothing.
///
/// Two entry points:
///  - nnls<N>(A, b): A is K x N (any Eigen expression), b has K entries.
///  - nnls_gram<N>(G, c, btb): when many right-hand sides share one A (all frames of one
///    n-gram occurrence), form G once and pass c = A^T b and btb = b.b per frame.
///
/// Non-finite input throws coart::NumericError: a NaN never turns into a plausible answer.
///
/// Example:
///     Eigen::Matrix<double, 9, 2> a = ...;  Eigen::Matrix<double, 9, 1> p = ...;
///     auto r = coart::nnls<2>(a, p);        // r.x >= 0, r.residual = ||a r.x - p||^2

#include <coart/core/error.hpp>

#include <Eigen/Core>

#define COART_DETAIL_INSIDE
#include <coart/detail/small_symmetric.hpp>
#undef COART_DETAIL_INSIDE

#include <algorithm>
#include <cmath>
#include <limits>

namespace coart {

/// The solution x >= 0, the squared residual ||A x - b||^2, and the number of active-set steps.
/// `converged` is false only if the iteration cap was hit (never seen; x is then the best
/// feasible point reached).
template <int N, class Scalar = double>
struct NnlsResult {
  Eigen::Matrix<Scalar, N, 1> x = Eigen::Matrix<Scalar, N, 1>::Zero();
  Scalar residual = 0;
  int iterations = 0;
  bool converged = true;
};

namespace detail {

/// Solve G_PP s_P = c_P with s_Z = 0, where `passive` marks P.
template <int N, class Scalar>
Eigen::Matrix<Scalar, N, 1> nnls_passive_solve(const Eigen::Matrix<Scalar, N, N>& g,
                                               const Eigen::Matrix<Scalar, N, 1>& c,
                                               const bool (&passive)[N]) {
  Eigen::Matrix<Scalar, N, N> gp = g;
  Eigen::Matrix<Scalar, N, 1> cp = c;
  for (int j = 0; j < N; ++j) {
    if (passive[j]) continue;
    for (int i = 0; i < N; ++i) gp(i, j) = gp(j, i) = 0;
    cp[j] = 0;
  }
  Eigen::Matrix<Scalar, N, 1> s;
  psd_solve_pivoted<N, Scalar>(gp, cp, s,
                               Scalar(N) * Scalar(64) * std::numeric_limits<Scalar>::epsilon());
  return s;
}

}  // namespace detail

/// NNLS in normal-equation form: G = A^T A (N x N, symmetric positive semi-definite),
/// c = A^T b, btb = b^T b. See the file comment.
template <int N, class Scalar = double>
NnlsResult<N, Scalar> nnls_gram(const Eigen::Matrix<Scalar, N, N>& g,
                                const Eigen::Matrix<Scalar, N, 1>& c, Scalar btb) {
  static_assert(N >= 1 && N <= 16, "coart: NNLS_SUPPORTS_1_TO_16_UNKNOWNS");
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  if (!g.allFinite() || !c.allFinite() || !std::isfinite(btb))
    throw NumericError("nnls: the system contains NaN or infinity");

  NnlsResult<N, Scalar> out;
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  const Scalar col_norm = std::sqrt(std::max(g.diagonal().maxCoeff(), Scalar(0)));
  const Scalar tol = Scalar(64) * eps * col_norm * std::sqrt(std::max(btb, Scalar(0)));

  Vector& x = out.x;
  bool passive[N] = {};
  bool blocked[N] = {};  // numerically dependent on the passive set at the current x
  constexpr int max_iterations = 8 * N * N + 16;
  int iter = 0;
  while (iter <= max_iterations) {
    const Vector w = c - g * x;  // the negative half-gradient
    int j_best = -1;
    Scalar w_best = tol;
    for (int j = 0; j < N; ++j)
      if (!passive[j] && !blocked[j] && w[j] > w_best) {
        w_best = w[j];
        j_best = j;
      }
    if (j_best < 0) break;  // KKT conditions hold: the optimum
    ++iter;
    passive[j_best] = true;
    Vector s = detail::nnls_passive_solve<N, Scalar>(g, c, passive);
    if (!(s[j_best] > 0)) {
      // In exact arithmetic the entering variable is positive; when rounding says otherwise its
      // column lies in the span of the passive ones. Skip it until x moves.
      passive[j_best] = false;
      blocked[j_best] = true;
      continue;
    }
    for (;;) {  // inner loop: keep the passive solution feasible
      bool feasible = true;
      for (int i = 0; i < N; ++i)
        if (passive[i] && s[i] <= 0) feasible = false;
      if (feasible) {
        x = s;
        break;
      }
      Scalar alpha = 1;
      for (int i = 0; i < N; ++i)
        if (passive[i] && s[i] <= 0) alpha = std::min(alpha, x[i] / (x[i] - s[i]));
      x += alpha * (s - x);
      for (int i = 0; i < N; ++i)
        if (passive[i] && (s[i] <= 0 && x[i] <= Scalar(16) * eps * x.cwiseAbs().maxCoeff())) {
          passive[i] = false;
          x[i] = 0;
        }
      if (++iter > max_iterations) break;
      s = detail::nnls_passive_solve<N, Scalar>(g, c, passive);
    }
    for (int j = 0; j < N; ++j) blocked[j] = false;
  }
  out.converged = iter <= max_iterations;
  x = x.cwiseMax(Scalar(0));
  out.iterations = iter;
  out.residual = std::max(Scalar(0), btb - Scalar(2) * c.dot(x) + x.dot(g * x));
  return out;
}

/// NNLS of a K x N system: minimize ||A x - b||^2, x >= 0. The residual is computed from A
/// directly (no cancellation).
template <int N, class DerivedA, class DerivedB>
NnlsResult<N, typename DerivedA::Scalar> nnls(const Eigen::MatrixBase<DerivedA>& a,
                                              const Eigen::MatrixBase<DerivedB>& b) {
  using Scalar = typename DerivedA::Scalar;
  static_assert(DerivedA::ColsAtCompileTime == N || DerivedA::ColsAtCompileTime == Eigen::Dynamic,
                "coart: NNLS_MATRIX_MUST_HAVE_N_COLUMNS");
  if (a.cols() != N || b.rows() != a.rows() || b.cols() != 1)
    throw DimensionError("nnls: A is " + std::to_string(a.rows()) + " x " +
                         std::to_string(a.cols()) + " and b is " + std::to_string(b.rows()) +
                         " x " + std::to_string(b.cols()) + "; expected K x " + std::to_string(N) +
                         " and K x 1");
  const Eigen::Matrix<Scalar, N, N> g = a.transpose().lazyProduct(a);  // no GEMM workspace
  const Eigen::Matrix<Scalar, N, 1> c = a.transpose().lazyProduct(b);
  auto out = nnls_gram<N, Scalar>(g, c, b.squaredNorm());
  out.residual = (a * out.x - b).squaredNorm();
  return out;
}

}  // namespace coart
