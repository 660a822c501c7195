#pragma once
// Private: Levenberg-Marquardt for small nonlinear least squares (a few dozen parameters, many
// residuals) with a forward-difference Jacobian. Minimizes |r(x)|^2; returns the best x seen.
#ifndef COART_DETAIL_INSIDE
#error "coart/detail/levenberg_marquardt.hpp is private: include a public coart header instead"
#endif

#include <coart/detail/small_symmetric.hpp>

#include <Eigen/Core>

#include <cmath>

namespace coart::detail {

struct LmOptions {
  int iterations = 20;
  double step = 1e-4;       ///< finite-difference step (parameters should be O(1): logs, logits)
  double tolerance = 1e-7;  ///< stop when the relative decrease of |r|^2 is below this
};

/// residuals(x, r) fills r (its size fixed by the first call). Returns the minimizing x.
template <class Residuals>
Eigen::VectorXd levenberg_marquardt(Residuals&& residuals, Eigen::VectorXd x,
                                    const LmOptions& o = {}) {
  Eigen::VectorXd r, r_try, r_step;
  residuals(x, r);
  double cost = r.squaredNorm();
  const Eigen::Index n = x.size();
  Eigen::MatrixXd J(r.size(), n);
  double mu = 1e-3;
  for (int it = 0; it < o.iterations && std::isfinite(cost); ++it) {
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::VectorXd xk = x;
      xk[k] += o.step;
      residuals(xk, r_step);
      J.col(k) = (r_step - r) / o.step;
    }
    const Eigen::MatrixXd jtj = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::MatrixXd a = jtj;
      a.diagonal().array() += mu * (jtj.diagonal().array() + 1e-12 * jtj.diagonal().maxCoeff());
      Eigen::MatrixXd dx = -g;
      if (!spd_solve(a, dx)) {
        mu *= 10;
        continue;
      }
      const Eigen::VectorXd x_try = x + dx.col(0);
      residuals(x_try, r_try);
      const double c = r_try.squaredNorm();
      if (std::isfinite(c) && c < cost) {
        const double decrease = (cost - c) / cost;
        x = x_try;
        r.swap(r_try);
        cost = c;
        mu = std::max(mu / 3, 1e-9);
        improved = true;
        if (decrease < o.tolerance) return x;
      } else {
        mu *= 4;
      }
    }
    if (!improved) break;
  }
  return x;
}

}  // namespace coart::detail
