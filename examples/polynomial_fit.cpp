// Fit the paper's co-articulation curve shape: weights (t, w) of a starting phoneme that decays
// over a diphone, with a cubic, as in Figure 4; then a shrunk fit toward a prior curve.
#include <coart/core/polynomial.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  // [fit]
  std::vector<double> t, w;
  for (int i = 1; i < 20; ++i) {
    t.push_back(i / 20.0);
    w.push_back(1.0 / (1.0 + std::exp(10.0 * (t.back() - 0.4))));  // a smooth decay
  }
  const auto fit = coart::Polynomial<3>::fit(t, w);
  std::printf("F_s(t) = %.4f %+.4f t %+.4f t^2 %+.4f t^3, error %.2e\n", fit.curve.coeffs()[0],
              fit.curve.coeffs()[1], fit.curve.coeffs()[2], fit.curve.coeffs()[3],
              fit.mean_squared_error);
  // [fit]

  // [shrink] Few points? Pull the curve toward a parent (here: the line 1 - t).
  coart::Polynomial<3>::FitOptions opt;
  opt.ridge = 5.0;
  opt.prior = coart::Polynomial<3>(Eigen::Vector4d(1, -1, 0, 0));
  const std::vector<double> few_t{0.3, 0.6}, few_w{0.9, 0.2};
  const auto shrunk = coart::Polynomial<3>::fit(few_t, few_w, opt);
  std::printf("shrunk F(0.5) = %.4f (prior 0.5)\n", shrunk.curve(0.5));
  // [shrink]

  const bool ok = fit.mean_squared_error < 5e-3 && std::abs(fit.curve(0.4) - 0.5) < 0.05 &&
                  shrunk.curve(0.5) > 0.2 && shrunk.curve(0.5) < 0.8;
  return ok ? 0 : 1;
}
