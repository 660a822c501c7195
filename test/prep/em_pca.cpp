#include <coart/prep/em_pca.hpp>
#include <coart/prep/motion_track.hpp>

#include <doctest/doctest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <random>

namespace {
// #frames by d data with a known, well-separated spectrum in a random subspace
Eigen::MatrixXd spectral_data(int n, int d, const std::vector<double>& sd, double noise,
                              unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd q(d, d);
  for (int i = 0; i < q.size(); ++i) q.data()[i] = g(rng);
  q = Eigen::HouseholderQR<Eigen::MatrixXd>(q).householderQ();
  Eigen::MatrixXd z(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j)
      z(i, j) =
          g(rng) * (j < static_cast<int>(sd.size()) ? sd[static_cast<std::size_t>(j)] : noise);
  return (z * q.transpose()).rowwise() + Eigen::RowVectorXd::LinSpaced(d, 1, 2);
}

// doctest has no generators: each test runs for both routes through a subcase
coart::PcaOptions::Method method_of(int i) {
  return i == 0 ? coart::PcaOptions::Method::em : coart::PcaOptions::Method::covariance;
}
#define GENERATE_METHOD()                                        \
  [] {                                                           \
    coart::PcaOptions::Method m = coart::PcaOptions::Method::em; \
    SUBCASE("EM") { m = method_of(0); }                          \
    SUBCASE("covariance") { m = method_of(1); }                  \
    return m;                                                    \
  }()

double max_principal_angle(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(a.transpose() * b).singularValues();
  return std::acos(std::min(1.0, s.minCoeff()));
}
}  // namespace

TEST_CASE(
    "EM and covariance PCA find the dense eigen-solver's subspace (principal angles < 1e-6)") {
  const auto method = GENERATE_METHOD();
  const Eigen::MatrixXd x = spectral_data(2000, 30, {10, 7, 5, 3, 2}, 0.05, 1);
  coart::PcaOptions o;
  o.method = method;
  o.dims = 5;
  const auto pca = coart::em_pca(x, o);
  const Eigen::MatrixXd c = x.rowwise() - x.colwise().mean();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c.transpose() * c / (x.rows() - 1));
  const Eigen::MatrixXd dense = es.eigenvectors().rightCols(5);
  CHECK(max_principal_angle(pca.basis, dense) < 1e-6);
  for (int i = 0; i < 5; ++i)
    CHECK(pca.variances[i] == doctest::Approx(es.eigenvalues()[29 - i]).epsilon(1e-9));
  CHECK((pca.basis.transpose() * pca.basis - Eigen::MatrixXd::Identity(5, 5)).norm() < 1e-10);
  // projection and reconstruction
  const Eigen::MatrixXd back = pca.reconstruct(pca.project(x));
  CHECK((back - x).squaredNorm() / static_cast<double>(x.rows() - 1) ==
        doctest::Approx(pca.total_variance - pca.variances.sum()).epsilon(1e-6));
}

TEST_CASE("PCA: the least K covering a variance fraction") {
  const auto method = GENERATE_METHOD();
  const Eigen::MatrixXd x = spectral_data(1500, 20, {10, 5, 2, 1}, 0.01, 2);
  coart::PcaOptions o;
  o.method = method;
  o.variance = 0.975;
  const auto pca = coart::em_pca(x, o);
  CHECK(pca.dims() == 3);  // 100 + 25 + 4 = 129 of about 130.0: 3 components reach 97.5%
  CHECK(pca.covered() >= 0.975);
  o.variance = 1.0;
  CHECK(coart::em_pca(x, o).dims() == 20);
}

TEST_CASE("PCA with more channels than frames") {
  const auto method = GENERATE_METHOD();
  const Eigen::MatrixXd x = spectral_data(50, 200, {8, 4, 2}, 0.001, 3);
  coart::PcaOptions o;
  o.method = method;
  o.dims = 3;
  const auto pca = coart::em_pca(x, o);
  CHECK(pca.dims() == 3);
  const Eigen::MatrixXd c = x.rowwise() - x.colwise().mean();
  const Eigen::MatrixXd dense =
      Eigen::JacobiSVD<Eigen::MatrixXd>(c, Eigen::ComputeThinV).matrixV().leftCols(3);
  CHECK(max_principal_angle(pca.basis, dense) < 1e-6);
  o.variance = 0.99;
  o.dims = 0;
  CHECK(coart::em_pca(x, o).dims() <= 49);
}

TEST_CASE("EM-PCA refuses NaN and impossible K") {
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(10, 4);
  coart::PcaOptions o;
  o.dims = 5;
  CHECK_THROWS_AS(coart::em_pca(x, o), coart::OptionError);
  x(3, 2) = std::nan("");
  CHECK_THROWS_AS(coart::em_pca(x), coart::NumericError);
}

TEST_CASE("weighted PCA keeps a channel group in small units that raw PCA drops") {
  // 20 channels near 1 and 3 in radians (std 0.01), independent: by variance, 97.5% is reached
  // without the small ones; weighting each group to the same mean variance keeps them.
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd x(3000, 23);
  for (Eigen::Index f = 0; f < x.rows(); ++f)
    for (Eigen::Index c = 0; c < 23; ++c)
      x(f, c) = g(rng) * (c < 20 ? 1.0 / (1 + 0.1 * static_cast<double>(c)) : 0.01);
  std::vector<std::string> units(20, "");
  units.insert(units.end(), 3, "rad");
  const Eigen::VectorXd w = coart::channel_weights(x, units);
  CHECK(w[0] == doctest::Approx(w[19]));
  CHECK(w[20] / w[0] > 50);
  coart::PcaOptions o;
  o.variance = 0.975;
  auto kept = [&](const coart::Pca& p) {  // the small group's variance the subspace keeps
    const Eigen::MatrixXd c = x.rowwise() - x.colwise().mean();
    const Eigen::MatrixXd r = c * p.basis * p.basis.transpose();
    return r.rightCols(3).squaredNorm() / c.rightCols(3).squaredNorm();
  };
  const coart::Pca raw = coart::em_pca(x, o), balanced = coart::weighted_pca(x, w, o);
  CHECK(kept(raw) < 0.1);
  CHECK(kept(balanced) > 0.95);
  CHECK((balanced.basis.transpose() * balanced.basis -
         Eigen::MatrixXd::Identity(balanced.dims(), balanced.dims()))
            .norm() < 1e-10);
  CHECK(balanced.covered() <= 1);
  // one unit for all: the weights are ones and change nothing
  CHECK(coart::channel_weights(x, std::vector<std::string>(23, "mm")).isOnes());
  CHECK(coart::channel_weights(x, {}).isOnes());
  CHECK_THROWS_AS(coart::weighted_pca(x, Eigen::VectorXd::Ones(3), o), coart::DimensionError);
}

TEST_CASE("em_pca picks the route by size: covariance up to covariance_max_channels, EM above") {
  // Pca::iterations is EM's count, 0 on the covariance route
  const Eigen::MatrixXd x = spectral_data(60, 40, {8, 4, 2}, 0.01, 6);
  coart::PcaOptions o;
  o.dims = 3;
  o.covariance_max_channels = 40;
  const coart::Pca at = coart::em_pca(x, o);
  CHECK(at.iterations == 0);
  o.covariance_max_channels = 39;
  const coart::Pca above = coart::em_pca(x, o);
  CHECK(above.iterations > 0);
  CHECK(max_principal_angle(at.basis, above.basis) < 1e-6);  // the same subspace either way
  // a forced method ignores the size
  o.method = coart::PcaOptions::Method::covariance;
  CHECK(coart::em_pca(x, o).iterations == 0);
  o.method = coart::PcaOptions::Method::em;
  o.covariance_max_channels = 40;
  CHECK(coart::em_pca(x, o).iterations > 0);

  // the default threshold (bench/README.md, "pick the route by size"): one channel past it is EM
  // (the side at the threshold, a 1000 x 1000 eigen-problem, is slow for a unit test; the
  // comparison itself is checked above)
  const int limit = coart::PcaOptions{}.covariance_max_channels;
  CHECK(limit == 1000);
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  const Eigen::MatrixXd y = Eigen::MatrixXd::NullaryExpr(12, limit + 1, [&] { return g(rng); });
  coart::PcaOptions def;
  def.dims = 2;
  CHECK(coart::em_pca(y, def).iterations > 0);
}
