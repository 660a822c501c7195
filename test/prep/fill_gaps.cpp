#include <coart/prep/fill_gaps.hpp>
#include <coart/prep/resample.hpp>

#include <doctest/doctest.h>

#include <cmath>

TEST_CASE("short gaps are interpolated, long ones split the take") {
  coart::MotionTrack t;
  t.channels = {"a", "b"};
  for (int i = 0; i < 20; ++i) t.times.push_back(i * 0.01);
  t.values = Eigen::MatrixXd::Zero(20, 2);
  for (int i = 0; i < 20; ++i) t.values(i, 0) = i, t.values(i, 1) = 2 * i;
  t.values(3, 0) = t.values(4, 0) = std::nan("");               // 0.03 s gap: filled
  for (int i = 10; i < 16; ++i) t.values(i, 1) = std::nan("");  // 0.07 s: too long
  const auto f = coart::fill_gaps(t, 0.05);
  CHECK(f.track.values(3, 0) == doctest::Approx(3));
  CHECK(f.track.values(4, 0) == doctest::Approx(4));
  CHECK(f.filled_values == 2);
  REQUIRE(f.pieces.size() == 2);
  CHECK(f.pieces[0] == std::pair<Eigen::Index, Eigen::Index>{0, 10});
  CHECK(f.pieces[1] == std::pair<Eigen::Index, Eigen::Index>{16, 20});
}

TEST_CASE("resampling to a uniform rate interpolates linearly") {
  coart::MotionTrack t;
  t.channels = {"a"};
  t.times = {0, 0.1, 0.3};
  t.values.resize(3, 1);
  t.values << 0, 1, 3;
  const auto r = coart::resample(t, 20);
  REQUIRE(r.frames() == 7);
  CHECK(r.values(1, 0) == doctest::Approx(0.5));
  CHECK(r.values(4, 0) == doctest::Approx(2));
  CHECK(r.rate == 20);
  CHECK_THROWS_AS(coart::resample(t, 0), coart::OptionError);
}
