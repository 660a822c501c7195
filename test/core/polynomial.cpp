#include <coart/core/polynomial.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

namespace {
template <int D>
using Deg = std::integral_constant<int, D>;

template <int D>
coart::Polynomial<D> random_poly(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2, 2);
  typename coart::Polynomial<D>::Coeffs c;
  for (int k = 0; k <= D; ++k) c[k] = u(rng);
  return coart::Polynomial<D>(c);
}
}  // namespace

TEST_CASE("Horner evaluation and derivative") {
  coart::Polynomial<3> p(Eigen::Vector4d(1, -2, 3, 0.5));
  for (double t : {0.0, 0.3, 1.0, -1.5}) {
    CHECK(p(t) == doctest::Approx(1 - 2 * t + 3 * t * t + 0.5 * t * t * t));
    CHECK(p.derivative()(t) == doctest::Approx(-2 + 6 * t + 1.5 * t * t));
  }
  CHECK(coart::Polynomial<0>(Eigen::Matrix<double, 1, 1>(4)).derivative()(0.7) == 0);
}

TEST_CASE("shifted Legendre: the monomial conversion matches the recurrence") {
  using P = coart::Polynomial<8>;
  const auto& l = P::legendre_to_monomial();
  for (double t : {0.0, 0.1, 0.5, 0.77, 1.0}) {
    const P::Coeffs direct = P::legendre(t);
    for (int k = 0; k <= 8; ++k) {
      P::Coeffs c = l.col(k);
      CHECK(P(c)(t) == doctest::Approx(direct[k]).epsilon(1e-12));
    }
  }
  CHECK(P::legendre(1.0).isOnes(1e-14));  // P_k(1) = 1
}

TEST_CASE_TEMPLATE("fit recovers a polynomial of its own degree, up to degree 8", D, Deg<1>, Deg<2>,
                   Deg<3>, Deg<4>, Deg<5>, Deg<6>, Deg<7>, Deg<8>) {
  constexpr int d = D::value;
  std::mt19937 rng(42 + d);
  std::uniform_real_distribution<double> ut(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const auto truth = random_poly<d>(rng);
    std::vector<double> t(40), y(40);
    for (std::size_t i = 0; i < t.size(); ++i) {
      t[i] = ut(rng);
      y[i] = truth(t[i]);
    }
    const auto fit = coart::Polynomial<d>::fit(t, y);
    CHECK(fit.rank == d + 1);
    CHECK(fit.mean_squared_error < 1e-24);
    CHECK((fit.curve.coeffs() - truth.coeffs()).cwiseAbs().maxCoeff() < 1e-7);
  }
}

TEST_CASE_TEMPLATE("fit through exactly D + 1 knots interpolates them", D, Deg<1>, Deg<3>, Deg<5>,
                   Deg<8>) {
  constexpr int d = D::value;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> t, y;
  for (int k = 0; k <= d; ++k) {
    t.push_back((k + 0.5) / (d + 1));
    y.push_back(u(rng));
  }
  const auto fit = coart::Polynomial<d>::fit(t, y);
  for (int k = 0; k <= d; ++k) CHECK(fit.curve(t[k]) == doctest::Approx(y[k]).epsilon(1e-9));
}

TEST_CASE("fit is the least-squares line for a known case") {
  // y = t + noise symmetric about the line -> the line itself; MSE = the noise energy / n
  std::vector<double> t{0, 0, 1, 1}, y{0.1, -0.1, 1.1, 0.9};
  const auto fit = coart::Polynomial<1>::fit(t, y);
  CHECK(fit.curve.coeffs()[0] == doctest::Approx(0).scale(1));
  CHECK(fit.curve.coeffs()[1] == doctest::Approx(1));
  CHECK(fit.mean_squared_error == doctest::Approx(0.01));
}

TEST_CASE("point weights: a zero weight ignores a point, weights scale the error") {
  std::vector<double> t{0, 0.5, 1, 0.25}, y{0, 0.5, 1, 9};
  std::vector<double> w{1, 1, 1, 0};
  coart::Polynomial<1>::FitOptions opt;
  opt.weights = w;
  const auto fit = coart::Polynomial<1>::fit(t, y, opt);
  CHECK(fit.curve(0.25) == doctest::Approx(0.25));
  CHECK(fit.mean_squared_error == doctest::Approx(0).scale(1));
}

TEST_CASE("ridge toward a prior: closed form for degree 0, and the limits") {
  // minimize sum (y - c)^2 + lambda (c - p)^2  ->  c = (sum y + lambda p) / (m + lambda)
  std::vector<double> t{0.1, 0.4, 0.9}, y{1, 2, 6};
  coart::Polynomial<0>::FitOptions opt;
  opt.ridge = 2;
  opt.prior = coart::Polynomial<0>(Eigen::Matrix<double, 1, 1>(0.5));
  const auto fit = coart::Polynomial<0>::fit(t, y, opt);
  CHECK(fit.curve(0.3) == doctest::Approx((9 + 2 * 0.5) / 5));

  coart::Polynomial<3>::FitOptions strong;
  strong.ridge = 1e12;
  strong.prior = coart::Polynomial<3>(Eigen::Vector4d(0.2, 0.1, 0, -0.3));
  const auto pulled = coart::Polynomial<3>::fit(t, y, strong);
  CHECK((pulled.curve.coeffs() - strong.prior.coeffs()).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("fewer points than D + 1 is handled: best fit closest to the prior") {
  std::vector<double> t{0.5}, y{0.8};
  const auto fit = coart::Polynomial<3>::fit(t, y);
  CHECK(fit.rank == 1);
  CHECK(fit.curve(0.5) == doctest::Approx(0.8));
  CHECK(fit.curve.coeffs().allFinite());
  // the curve through the point with the least integral of p^2: no more than the constant's 0.64,
  // and the same as a strong ridge toward zero with the point weighted up to match
  double energy = 0;
  for (int i = 0; i < 1000; ++i) energy += std::pow(fit.curve((i + 0.5) / 1000), 2) / 1000;
  CHECK(energy <= 0.64);
  CHECK(energy > 0.0);
  std::vector<double> heavy{1e9};
  coart::Polynomial<3>::FitOptions ridge;
  ridge.weights = heavy;
  ridge.ridge = 1;
  const auto by_ridge = coart::Polynomial<3>::fit(t, y, ridge);
  CHECK((by_ridge.curve.coeffs() - fit.curve.coeffs()).cwiseAbs().maxCoeff() < 1e-6);

  // repeated t: rank 1 again
  std::vector<double> t2{0.3, 0.3, 0.3}, y2{1, 2, 3};
  const auto fit2 = coart::Polynomial<5>::fit(t2, y2);
  CHECK(fit2.rank == 1);
  CHECK(fit2.curve(0.3) == doctest::Approx(2));

  // no points: the prior
  coart::Polynomial<2>::FitOptions opt;
  opt.prior = coart::Polynomial<2>(Eigen::Vector3d(1, 2, 3));
  const auto none = coart::Polynomial<2>::fit({}, {}, opt);
  CHECK(none.rank == 0);
  CHECK(none.curve == opt.prior);
}

TEST_CASE("bad input to fit is an error, not an answer") {
  std::vector<double> t{0, 0.5, 1}, y{0, NAN, 1}, y2{0, 1};
  CHECK_THROWS_AS(coart::Polynomial<1>::fit(t, y), coart::NumericError);
  CHECK_THROWS_AS(coart::Polynomial<1>::fit(t, y2), coart::DimensionError);
  std::vector<double> good{0, 0.5, 1}, neg{1, -1, 1};
  coart::Polynomial<1>::FitOptions opt;
  opt.weights = neg;
  CHECK_THROWS_AS(coart::Polynomial<1>::fit(t, good, opt), coart::NumericError);
  coart::Polynomial<1>::FitOptions r;
  r.ridge = -1;
  CHECK_THROWS_AS(coart::Polynomial<1>::fit(t, good, r), coart::NumericError);
}

TEST_CASE("float scalars fit too") {
  std::vector<float> t{0, 0.5f, 1}, y{1, 0.5f, 0};
  const auto fit = coart::Polynomial<1, float>::fit(t, y);
  CHECK(fit.curve(0.25f) == doctest::Approx(0.75f));
}
