#include <coart/core/nnls.hpp>

#include <doctest/doctest.h>
#include <Eigen/QR>

#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace {
// nnls<N> of a runtime system, its solution as a dynamic vector: the checks below are compiled
// once, not once per N.
struct Solved {
  Eigen::VectorXd x;
  double residual;
  bool converged;
};
using Solver = Solved (*)(const Eigen::MatrixXd&, const Eigen::VectorXd&);
template <int N>
Solved solve(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const auto r = coart::nnls<N>(a, b);
  return {r.x, r.residual, r.converged};
}

// The oracle: every support set S, the unconstrained least squares on A_S, the best feasible one.
double brute_force_objective(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(a.cols());
  double best = b.squaredNorm();  // S = {}
  for (int mask = 1; mask < (1 << n); ++mask) {
    Eigen::MatrixXd as(a.rows(), __builtin_popcount(static_cast<unsigned>(mask)));
    for (int j = 0, c = 0; j < n; ++j)
      if (mask & (1 << j)) as.col(c++) = a.col(j);
    const Eigen::VectorXd xs = as.completeOrthogonalDecomposition().solve(b);
    if (xs.minCoeff() < -1e-12) continue;
    best = std::min(best, (as * xs - b).squaredNorm());
  }
  return best;
}

void check_kkt(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, const Solved& r) {
  CHECK(r.converged);
  CHECK(r.x.minCoeff() >= 0);
  const Eigen::VectorXd w = a.transpose() * (b - a * r.x);  // -gradient / 2
  const double scale = 1e-9 * (1 + a.norm() * b.norm());
  for (Eigen::Index j = 0; j < r.x.size(); ++j) {
    CHECK(w[j] <= scale);                               // no descent direction into x_j > 0
    if (r.x[j] > 1e-9) CHECK(std::abs(w[j]) <= scale);  // stationary on the support
  }
}
}  // namespace

TEST_CASE("NNLS equals brute-force enumeration of active sets on random systems") {
  const std::pair<int, Solver> solvers[] = {{1, solve<1>}, {2, solve<2>}, {3, solve<3>},
                                            {4, solve<4>}, {5, solve<5>}, {6, solve<6>},
                                            {8, solve<8>}};
  for (const auto& [n, nnls] : solvers) {
    const int size = n;  // CAPTURE cannot take a structured binding on clang 14
    CAPTURE(size);
    std::mt19937 rng(static_cast<unsigned>(1234 + n));
    std::normal_distribution<double> g(0, 1);
    std::uniform_int_distribution<int> rows(1, 30);
    const int trials = n <= 4 ? 3000 : 600;
    int mismatches = 0;
    for (int trial = 0; trial < trials; ++trial) {
      const int k = rows(rng);  // includes K < N
      Eigen::MatrixXd a(k, n);
      Eigen::VectorXd b(k);
      for (int i = 0; i < k; ++i) {
        b[i] = g(rng);
        for (int j = 0; j < n; ++j) a(i, j) = g(rng);
      }
      if (trial % 5 == 1) a = a.cwiseAbs();  // the co-articulation case: b near the cone
      if (trial % 5 == 1) b = a * Eigen::VectorXd::Random(n).cwiseAbs() + 0.1 * b;
      const Solved r = nnls(a, b);
      const double brute = brute_force_objective(a, b);
      if (std::abs(r.residual - brute) > 1e-9 * (1 + brute)) ++mismatches;
      check_kkt(a, b, r);
    }
    CHECK(mismatches == 0);
  }
}

TEST_CASE("NNLS known answers") {
  Eigen::Matrix<double, 3, 2> a;
  a << 1, 0, 0, 1, 0, 0;
  // inside the cone: exact
  auto r = coart::nnls<2>(a, Eigen::Vector3d(0.3, 0.7, 0));
  CHECK(r.x[0] == doctest::Approx(0.3));
  CHECK(r.x[1] == doctest::Approx(0.7));
  CHECK(r.residual == doctest::Approx(0).scale(1));
  // one coordinate negative: clamped, the rest exact
  r = coart::nnls<2>(a, Eigen::Vector3d(-0.5, 0.7, 2));
  CHECK(r.x[0] == 0);
  CHECK(r.x[1] == doctest::Approx(0.7));
  CHECK(r.residual == doctest::Approx(0.25 + 4));
  // opposite the cone: zero
  r = coart::nnls<2>(a, Eigen::Vector3d(-1, -1, 0));
  CHECK(r.x.isZero());
}

TEST_CASE("NNLS degenerate systems: collinear and zero columns, K < N, zero b") {
  Eigen::Matrix<double, 4, 3> a;
  a.col(0) << 1, 2, 3, 4;
  a.col(1) = 2 * a.col(0);  // collinear
  a.col(2).setZero();       // zero column
  const Eigen::Vector4d b = 3 * a.col(0);
  auto r = coart::nnls<3>(a, b);
  CHECK(r.converged);
  CHECK(r.x.allFinite());
  CHECK(r.residual == doctest::Approx(0).scale(1));
  CHECK((a * r.x - b).norm() < 1e-10);

  Eigen::Matrix<double, 1, 3> wide;  // K = 1 < N = 3
  wide << 1, 2, -1;
  auto w = coart::nnls<3>(wide, Eigen::Matrix<double, 1, 1>(4));
  CHECK(w.residual == doctest::Approx(0).scale(1));
  CHECK(w.x.minCoeff() >= 0);

  auto z = coart::nnls<3>(a, Eigen::Vector4d::Zero());
  CHECK(z.x.isZero());
  CHECK(z.residual == 0);

  const Eigen::Matrix<double, 4, 3> zero = Eigen::Matrix<double, 4, 3>::Zero();
  auto zz = coart::nnls<3>(zero, b);
  CHECK(zz.x.isZero());
  CHECK(zz.residual == doctest::Approx(b.squaredNorm()));
}

TEST_CASE("NNLS rejects NaN and infinity, and mismatched sizes") {
  Eigen::Matrix<double, 3, 2> a = Eigen::Matrix<double, 3, 2>::Ones();
  Eigen::Vector3d b(1, std::numeric_limits<double>::quiet_NaN(), 0);
  CHECK_THROWS_AS(coart::nnls<2>(a, b), coart::NumericError);
  a(1, 1) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(coart::nnls<2>(a, Eigen::Vector3d(1, 1, 1)), coart::NumericError);
  const Eigen::MatrixXd wrong = Eigen::MatrixXd::Ones(3, 3);
  CHECK_THROWS_AS(coart::nnls<2>(wrong, Eigen::Vector3d(1, 1, 1)), coart::DimensionError);
}

TEST_CASE("nnls_gram with a shared Gram matrix equals nnls per right-hand side") {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  Eigen::Matrix<double, 9, 3> a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = g(rng);
  const Eigen::Matrix3d gram = a.transpose() * a;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 9, 1> b;
    for (int i = 0; i < 9; ++i) b[i] = g(rng);
    const auto direct = coart::nnls<3>(a, b);
    const Eigen::Vector3d c = a.transpose() * b;
    const auto viag = coart::nnls_gram<3>(gram, c, b.squaredNorm());
    CHECK((direct.x - viag.x).cwiseAbs().maxCoeff() < 1e-10);
    CHECK(viag.residual == doctest::Approx(direct.residual).epsilon(1e-8));
  }
}

TEST_CASE("NNLS in float") {
  Eigen::Matrix<float, 3, 2> a;
  a << 1, 0, 0, 1, 1, 1;
  const auto r = coart::nnls<2>(a, Eigen::Vector3f(1, 2, 3));
  CHECK(r.x[0] == doctest::Approx(1).epsilon(1e-5));
  CHECK(r.x[1] == doctest::Approx(2).epsilon(1e-5));
}
