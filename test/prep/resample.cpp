// prep/resample.hpp: linear resampling to a uniform rate.
#include <coart/prep/resample.hpp>

#include <doctest/doctest.h>

#include <cmath>

namespace {
// a ramp y = 2 t + 1 (and y = -t) at uneven times
coart::MotionTrack resample_ramp() {
  coart::MotionTrack m;
  m.times = {0, 0.1, 0.35, 0.5, 1.0};
  m.channels = {"a", "b"};
  m.values.resize(5, 2);
  for (Eigen::Index i = 0; i < 5; ++i) {
    const double t = m.times[static_cast<std::size_t>(i)];
    m.values(i, 0) = 2 * t + 1;
    m.values(i, 1) = -t;
  }
  m.rate = 7;
  m.source = "ramp";
  return m;
}
}  // namespace

TEST_CASE("resample: a linear signal is reproduced exactly at the new rate") {
  const auto out = coart::resample(resample_ramp(), 20);
  REQUIRE(out.times.size() == 21);  // 0, 0.05, ..., 1.0
  CHECK(out.rate == 20);
  CHECK(out.channels == resample_ramp().channels);
  CHECK(out.source == "ramp");
  for (std::size_t i = 0; i < out.times.size(); ++i) {
    const double t = out.times[i];
    CHECK(t == doctest::Approx(0.05 * static_cast<double>(i)));
    CHECK(out.values(static_cast<Eigen::Index>(i), 0) == doctest::Approx(2 * t + 1));
    CHECK(out.values(static_cast<Eigen::Index>(i), 1) == doctest::Approx(-t));
  }
}

TEST_CASE("resample: frames stay inside the input span; NaN neighbours give NaN") {
  auto m = resample_ramp();
  m.values(2, 0) = std::nan("");             // t = 0.35 missing in channel a
  const auto out = coart::resample(m, 2.5);  // 0, 0.4, 0.8: the next, 1.2, is past the end
  REQUIRE(out.times.size() == 3);
  CHECK(out.times.back() == doctest::Approx(0.8));
  CHECK(out.values(0, 0) == doctest::Approx(1));
  CHECK(std::isnan(out.values(1, 0)));  // 0.4 lies between 0.35 (missing) and 0.5
  CHECK(out.values(1, 1) == doctest::Approx(-0.4));
  CHECK(out.values(2, 0) == doctest::Approx(2 * 0.8 + 1));  // between 0.5 and 1.0
}

TEST_CASE("resample: bad rates are refused; an empty track stays empty") {
  CHECK_THROWS_AS(coart::resample(resample_ramp(), 0), coart::OptionError);
  CHECK_THROWS_AS(coart::resample(resample_ramp(), std::nan("")), coart::OptionError);
  CHECK_THROWS_AS(coart::resample(resample_ramp(), INFINITY), coart::OptionError);
  auto empty = resample_ramp().without_frames();
  empty.times.clear();
  const auto out = coart::resample(empty, 10);
  CHECK(out.frames() == 0);
  CHECK(out.values.cols() == 2);
}
