// eval/cohen_massaro.hpp: the Cohen-Massaro baseline's frames, against hand-computed dominance
// weights.
#include <coart/eval/cohen_massaro.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

TEST_CASE("CohenMassaro::render: dominance-weighted means of the keys") {
  coart::CohenMassaro cm;
  cm.theta = 10;
  cm.c = 1;
  const std::vector<double> st{0.0, 0.2};
  Eigen::MatrixXd keys(2, 2);
  keys << 0, 1, 1, -1;
  const std::vector<double> times{0.0, 0.05, 0.1, 0.2};
  const Eigen::MatrixXd f = cm.render(st, keys, times);
  REQUIRE(f.rows() == 4);
  // at a sample: exp(0) = 1 against exp(-10 * 0.2); halfway: equal weights
  const double far = std::exp(-2.0);
  CHECK(f(0, 0) == doctest::Approx(far / (1 + far)));
  CHECK(f(2, 0) == doctest::Approx(0.5));
  CHECK(f(2, 1) == doctest::Approx(0));
  const double a = std::exp(-0.5), b = std::exp(-1.5);  // t = 0.05: distances 0.05 and 0.15
  CHECK(f(1, 0) == doctest::Approx(b / (a + b)));
  CHECK(f(3, 1) == doctest::Approx((1 * far - 1) / (1 + far)));
}

TEST_CASE("CohenMassaro::render: the exponent and the window") {
  coart::CohenMassaro cm;
  cm.theta = 100;
  cm.c = 2;  // exp(-100 d^2)
  cm.window = 0.15;
  const std::vector<double> st{0.0, 0.1, 1.0};
  Eigen::MatrixXd keys(3, 1);
  keys << 0, 1, 5;
  const std::vector<double> times{0.05, 0.5};
  const Eigen::MatrixXd f = cm.render(st, keys, times);
  CHECK(f(0, 0) == doctest::Approx(0.5));  // the third sample is outside the window
  CHECK(f(1, 0) == 0);                     // nothing within 0.15 s: zero
  cm.window = 10;
  CHECK(cm.render(st, keys, times)(0, 0) ==
        doctest::Approx((1 * std::exp(-0.25) + 5 * std::exp(-100 * 0.95 * 0.95)) /
                        (2 * std::exp(-0.25) + std::exp(-100 * 0.95 * 0.95))));
}
