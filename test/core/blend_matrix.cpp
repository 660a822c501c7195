#include <coart/core/blend_matrix.hpp>

#include <doctest/doctest.h>

#include <vector>

TEST_CASE("linear_blend interpolates between consecutive samples and holds the ends") {
  const std::vector<double> st = {0.0, 1.0, 3.0};
  const std::vector<double> times = {-1.0, 0.0, 0.25, 1.0, 2.0, 3.0, 4.0};
  const coart::BlendMatrix w = coart::linear_blend(st, times);
  REQUIRE(w.rows() == times.size());
  Eigen::MatrixXd keys(3, 1);
  keys << 10, 20, 40;
  const Eigen::MatrixXd f = w.apply(keys, Eigen::VectorXd::Constant(1, 7.0));
  const std::vector<double> expect = {10, 10, 12.5, 20, 30, 40, 40};
  for (std::size_t i = 0; i < expect.size(); ++i) {
    CAPTURE(i);
    CHECK(f(static_cast<Eigen::Index>(i), 0) == doctest::Approx(expect[i]));
  }
}

TEST_CASE("a blend whose weights do not sum to 1 moves toward the origin, not toward zero") {
  coart::BlendMatrix w;
  w.add(0, 0.5);
  w.end_row();
  w.end_row();  // no weights: the origin itself
  Eigen::MatrixXd keys(1, 2);
  keys << 3, 5;
  const Eigen::VectorXd origin = Eigen::Vector2d(1, 1);
  const Eigen::MatrixXd f = w.apply(keys, origin);
  CHECK(f(0, 0) == doctest::Approx(2));
  CHECK(f(0, 1) == doctest::Approx(3));
  CHECK(f(1, 0) == doctest::Approx(1));
  CHECK_THROWS_AS(w.apply(keys, Eigen::VectorXd::Zero(3)), coart::DimensionError);
  coart::BlendMatrix bad;
  bad.add(4, 1.0);
  bad.end_row();
  CHECK_THROWS_AS(bad.apply(keys, origin), coart::DimensionError);
}

TEST_CASE("scale_about scales about the origin per column; clamp_rows bounds each column") {
  Eigen::MatrixXd m(2, 2);
  m << 3, 5, -1, 1;
  const Eigen::VectorXd origin = Eigen::Vector2d(1, 1);
  const Eigen::MatrixXd s = coart::scale_about(m, origin, Eigen::Vector2d(2, 0.5));
  CHECK(s(0, 0) == doctest::Approx(5));   // 1 + 2 (3 - 1)
  CHECK(s(0, 1) == doctest::Approx(3));   // 1 + 0.5 (5 - 1)
  CHECK(s(1, 0) == doctest::Approx(-3));  // 1 + 2 (-1 - 1)
  CHECK(s(1, 1) == doctest::Approx(1));
  CHECK_THROWS_AS(coart::scale_about(m, origin, Eigen::VectorXd::Ones(3)), coart::DimensionError);
  Eigen::MatrixXd c = s;
  coart::clamp_rows(c, Eigen::Vector2d(-2, 0), Eigen::Vector2d(4, 2));
  CHECK(c(0, 0) == 4);
  CHECK(c(0, 1) == 2);
  CHECK(c(1, 0) == -2);
  CHECK(c(1, 1) == 1);
  coart::clamp_rows(c, Eigen::VectorXd(), Eigen::VectorXd());  // no range: unchanged
  CHECK(c(0, 0) == 4);
  CHECK_THROWS_AS(coart::clamp_rows(c, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)),
                  coart::DimensionError);
}
