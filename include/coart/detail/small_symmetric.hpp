#pragma once
// Private: solvers for tiny symmetric positive semi-definite systems of compile-time size N
// (N <= 17), written as plain loops over fixed-size Eigen storage. Eigen's LDLT and eigen-solvers
// do the same, but each instantiation costs seconds of compile time; these cost almost nothing,
// allocate nothing, and treat tiny pivots / eigenvalues as zero, so rank-deficient systems give
// a solution instead of garbage.
#ifndef COART_DETAIL_INSIDE
#error "coart/detail/small_symmetric.hpp is private: include a public coart header instead"
#endif

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace coart::detail {

/// Solve G x = c by LDL^T with symmetric (diagonal) pivoting. Pivots below
/// `rel_tol * max diagonal` end the factorization: the remaining (dependent) components of x are
/// zero, so the solution is a least-squares solution of G x ~ c supported on independent
/// variables. Returns the numerical rank.
template <int N, class S>
int psd_solve_pivoted(Eigen::Matrix<S, N, N> a, const Eigen::Matrix<S, N, 1>& c,
                      Eigen::Matrix<S, N, 1>& x, S rel_tol) {
  int perm[N];
  for (int i = 0; i < N; ++i) perm[i] = i;
  S dmax = 0;
  for (int i = 0; i < N; ++i) dmax = std::max(dmax, a(i, i));
  const S tol = rel_tol * dmax;
  int rank = 0;
  for (int k = 0; k < N; ++k) {
    int j = k;
    for (int i = k + 1; i < N; ++i)
      if (a(i, i) > a(j, j)) j = i;
    if (!(a(j, j) > tol)) break;
    if (j != k) {  // symmetric swap of rows and columns k, j
      for (int i = 0; i < N; ++i) std::swap(a(k, i), a(j, i));
      for (int i = 0; i < N; ++i) std::swap(a(i, k), a(i, j));
      std::swap(perm[k], perm[j]);
    }
    const S d = a(k, k);
    for (int i = k + 1; i < N; ++i) a(i, k) /= d;  // L below the diagonal
    for (int i = k + 1; i < N; ++i)
      for (int l = k + 1; l <= i; ++l) {
        a(i, l) -= a(i, k) * a(l, k) * d;
        a(l, i) = a(i, l);
      }
    rank = k + 1;
  }
  S y[N];
  for (int i = 0; i < N; ++i) y[i] = c[perm[i]];
  for (int i = 0; i < rank; ++i)  // L y = P c
    for (int l = 0; l < i; ++l) y[i] -= a(i, l) * y[l];
  for (int i = 0; i < rank; ++i) y[i] /= a(i, i);
  for (int i = rank; i < N; ++i) y[i] = 0;
  for (int i = rank - 1; i >= 0; --i)  // L^T z = y
    for (int l = i + 1; l < rank; ++l) y[i] -= a(l, i) * y[l];
  for (int i = 0; i < N; ++i) x[perm[i]] = y[i];
  return rank;
}

/// Minimum-norm least-squares solution of G x = c (the pseudo-inverse), by cyclic Jacobi
/// eigen-decomposition of G. Eigenvalues below `rel_tol * max eigenvalue` count as zero.
/// Returns the numerical rank.
template <int N, class S>
int psd_solve_min_norm(Eigen::Matrix<S, N, N> a, const Eigen::Matrix<S, N, 1>& c,
                       Eigen::Matrix<S, N, 1>& x, S rel_tol) {
  Eigen::Matrix<S, N, N> v = Eigen::Matrix<S, N, N>::Identity();
  const S eps = std::numeric_limits<S>::epsilon();
  for (int sweep = 0; sweep < 64; ++sweep) {
    S off = 0, diag = 0;
    for (int p = 0; p < N; ++p) {
      diag += a(p, p) * a(p, p);
      for (int q = p + 1; q < N; ++q) off += a(p, q) * a(p, q);
    }
    if (off <= eps * eps * diag || off == 0) break;
    for (int p = 0; p < N; ++p)
      for (int q = p + 1; q < N; ++q) {
        if (a(p, q) == 0) continue;
        const S theta = (a(q, q) - a(p, p)) / (S(2) * a(p, q));
        const S t =
            (theta >= 0 ? S(1) : S(-1)) / (std::abs(theta) + std::sqrt(theta * theta + S(1)));
        const S cs = S(1) / std::sqrt(t * t + S(1)), sn = t * cs;
        for (int k = 0; k < N; ++k) {  // A <- A J
          const S akp = a(k, p), akq = a(k, q);
          a(k, p) = cs * akp - sn * akq;
          a(k, q) = sn * akp + cs * akq;
        }
        for (int k = 0; k < N; ++k) {  // A <- J^T A
          const S apk = a(p, k), aqk = a(q, k);
          a(p, k) = cs * apk - sn * aqk;
          a(q, k) = sn * apk + cs * aqk;
        }
        for (int k = 0; k < N; ++k) {
          const S vkp = v(k, p), vkq = v(k, q);
          v(k, p) = cs * vkp - sn * vkq;
          v(k, q) = sn * vkp + cs * vkq;
        }
      }
  }
  S lmax = 0;
  for (int i = 0; i < N; ++i) lmax = std::max(lmax, a(i, i));
  const S tol = rel_tol * lmax;
  int rank = 0;
  x.setZero();
  for (int i = 0; i < N; ++i) {
    if (!(a(i, i) > tol)) continue;
    ++rank;
    S proj = 0;
    for (int k = 0; k < N; ++k) proj += v(k, i) * c[k];
    proj /= a(i, i);
    for (int k = 0; k < N; ++k) x[k] += proj * v(k, i);
  }
  return rank;
}

/// Solve A X = B in place (X into b) for a symmetric positive definite A of any size, by
/// Cholesky. Returns false (b unspecified) when A is not numerically positive definite.
inline bool spd_solve(Eigen::MatrixXd a, Eigen::MatrixXd& b) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    double d = a(k, k);
    for (Eigen::Index l = 0; l < k; ++l) d -= a(k, l) * a(k, l);
    if (!(d > 0)) return false;
    a(k, k) = std::sqrt(d);
    for (Eigen::Index i = k + 1; i < n; ++i) {
      double v = a(i, k);
      for (Eigen::Index l = 0; l < k; ++l) v -= a(i, l) * a(k, l);
      a(i, k) = v / a(k, k);
    }
  }
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    for (Eigen::Index i = 0; i < n; ++i) {  // L y = b
      double v = b(i, c);
      for (Eigen::Index l = 0; l < i; ++l) v -= a(i, l) * b(l, c);
      b(i, c) = v / a(i, i);
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {  // L^T x = y
      double v = b(i, c);
      for (Eigen::Index l = i + 1; l < n; ++l) v -= a(l, i) * b(l, c);
      b(i, c) = v / a(i, i);
    }
  }
  return true;
}

}  // namespace coart::detail
