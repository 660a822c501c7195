// detail/small_symmetric.hpp and detail/levenberg_marquardt.hpp: the private solvers, against
// known answers.
#define COART_DETAIL_INSIDE
#include <coart/detail/levenberg_marquardt.hpp>
#include <coart/detail/small_symmetric.hpp>
#undef COART_DETAIL_INSIDE

#include <doctest/doctest.h>

#include <cmath>

namespace {
// G = A^T A for a well-conditioned 3 x 3 A, so the exact solution is known: x = (1, -2, 0.5).
Eigen::Matrix3d spd3() {
  Eigen::Matrix3d a;
  a << 2, 1, 0, 0, 3, 1, 1, 0, 4;
  return a.transpose() * a;
}
const Eigen::Vector3d x3(1, -2, 0.5);
}  // namespace

TEST_CASE("psd_solve_pivoted: full rank gives the exact solution") {
  const Eigen::Matrix3d g = spd3();
  const Eigen::Vector3d c = g * x3;
  Eigen::Vector3d x;
  CHECK(coart::detail::psd_solve_pivoted<3, double>(g, c, x, 1e-12) == 3);
  CHECK((x - x3).norm() < 1e-12);
}

TEST_CASE("psd_solve_pivoted: a dependent variable is zero, the rest solve the system") {
  // columns 0 and 2 of A equal: G is rank 2; the pivoted solution leaves one of them at 0 and
  // still satisfies G x = c for c in G's range
  Eigen::Matrix<double, 4, 3> a;
  a << 1, 2, 1, 0, 1, 0, 3, -1, 3, 1, 1, 1;
  const Eigen::Matrix3d g = a.transpose() * a;
  const Eigen::Vector3d c = g * Eigen::Vector3d(1, 1, 1);
  Eigen::Vector3d x;
  CHECK(coart::detail::psd_solve_pivoted<3, double>(g, c, x, 1e-9) == 2);
  CHECK((g * x - c).norm() < 1e-9);
  CHECK((x[0] == 0 || x[2] == 0));
  CHECK(x[0] + x[2] == doctest::Approx(2));
}

TEST_CASE("psd_solve_min_norm: the pseudo-inverse solution of a rank-deficient system") {
  // G = diag(4, 1, 0) rotated: the minimum-norm solution has no component along the null vector
  Eigen::Matrix3d rz, rx;  // a rotation, as the product of two plane rotations
  rz << std::cos(0.3), -std::sin(0.3), 0, std::sin(0.3), std::cos(0.3), 0, 0, 0, 1;
  rx << 1, 0, 0, 0, std::cos(1.1), -std::sin(1.1), 0, std::sin(1.1), std::cos(1.1);
  const Eigen::Matrix3d q = rz * rx;
  const Eigen::Matrix3d g = q * Eigen::Vector3d(4, 1, 0).asDiagonal() * q.transpose();
  const Eigen::Vector3d want = q * Eigen::Vector3d(0.5, -1, 0);  // in G's range
  const Eigen::Vector3d c = g * (want + 7 * q.col(2));           // plus a null-space component
  Eigen::Vector3d x;
  CHECK(coart::detail::psd_solve_min_norm<3, double>(g, c, x, 1e-9) == 2);
  CHECK((x - want).norm() < 1e-9);
  Eigen::Vector3d full;
  CHECK(coart::detail::psd_solve_min_norm<3, double>(spd3(), spd3() * x3, full, 1e-12) == 3);
  CHECK((full - x3).norm() < 1e-9);
}

TEST_CASE("spd_solve: Cholesky solves several right-hand sides; refuses an indefinite matrix") {
  Eigen::MatrixXd b(3, 2);
  b.col(0) = spd3() * x3;
  b.col(1) = spd3() * Eigen::Vector3d(0, 1, 0);
  CHECK(coart::detail::spd_solve(spd3(), b));
  CHECK((b.col(0) - x3).norm() < 1e-12);
  CHECK((b.col(1) - Eigen::Vector3d(0, 1, 0)).norm() < 1e-12);
  Eigen::MatrixXd indefinite(2, 2), rhs = Eigen::MatrixXd::Ones(2, 1);
  indefinite << 1, 2, 2, 1;  // eigenvalues 3 and -1
  CHECK_FALSE(coart::detail::spd_solve(indefinite, rhs));
}

TEST_CASE("levenberg_marquardt: recovers an exponential decay's amplitude and rate") {
  // y = 2 exp(-1.5 t) sampled exactly: the least-squares minimum is the true (2, 1.5)
  std::vector<double> t, y;
  for (int i = 0; i <= 20; ++i) t.push_back(0.1 * i), y.push_back(2 * std::exp(-1.5 * 0.1 * i));
  auto residuals = [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
    r.resize(static_cast<Eigen::Index>(t.size()));
    for (std::size_t i = 0; i < t.size(); ++i)
      r[static_cast<Eigen::Index>(i)] = x[0] * std::exp(-x[1] * t[i]) - y[i];
  };
  coart::detail::LmOptions o;
  o.iterations = 100;
  o.step = 1e-7;
  o.tolerance = 1e-14;
  const Eigen::VectorXd x =
      coart::detail::levenberg_marquardt(residuals, Eigen::Vector2d(1, 0.5), o);
  CHECK(x[0] == doctest::Approx(2).epsilon(1e-4));
  CHECK(x[1] == doctest::Approx(1.5).epsilon(1e-4));
}

TEST_CASE("levenberg_marquardt: never returns a worse point than the start") {
  // at the minimum already: the start comes back unchanged
  auto residuals = [](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
    r.resize(2);
    r << x[0] - 3, 10 * (x[1] + 1);
  };
  const Eigen::VectorXd x = coart::detail::levenberg_marquardt(residuals, Eigen::Vector2d(3, -1));
  CHECK(x[0] == 3);
  CHECK(x[1] == -1);
}
