// A user's program: includes coart, fits a curve, solves an NNLS, blends key shapes. With
// COART_CONSUMER_CORE (the add_subdirectory and FetchContent builds, which check how coart is
// found, not what it compiles) only the headers it uses; otherwise the umbrella header.
#ifdef COART_CONSUMER_CORE
#include <coart/core/concepts.hpp>
#include <coart/core/nnls.hpp>
#include <coart/core/polynomial.hpp>
#include <coart/version.hpp>
#else
#include <coart/coart.hpp>
#endif

#include <cstdio>
#include <vector>

int main() {
  std::vector<double> t{0, 0.5, 1}, w{1, 0.5, 0};
  const auto fit = coart::Polynomial<1>::fit(t, w);
  const Eigen::Matrix<double, 3, 2> a = Eigen::Matrix<double, 3, 2>::Identity();
  const auto r = coart::nnls<2>(a, Eigen::Vector3d(0.25, 0.75, 0));
  Eigen::VectorXf k0 = Eigen::VectorXf::Zero(4), k1 = Eigen::VectorXf::Ones(4), out(4);
  coart::blend(std::vector<double>{r.x[0], r.x[1]}, std::vector{&k0, &k1}, out);
  const bool ok = std::abs(fit.curve(0.25) - 0.75) < 1e-12 && std::abs(out[0] - 0.75f) < 1e-6f;
  std::printf("coart %s %s\n", coart::version_string, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
