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
