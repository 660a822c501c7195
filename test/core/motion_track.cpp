// core/motion_track.hpp: the checks of a track and the rate from its timestamps.
#include <coart/core/motion_track.hpp>

#include <doctest/doctest.h>

#include <cmath>

TEST_CASE("validate catches disagreeing sizes, repeated names, times that do not increase") {
  coart::MotionTrack t;
  t.times = {0, 0.5, 1};
  t.channels = {"a", "b", "c"};
  t.values = Eigen::MatrixXd::Zero(3, 3);
  t.validate();
  t.times.pop_back();
  CHECK_THROWS_AS(t.validate(), coart::DimensionError);
  t.times = {0, 1, 1};
  CHECK_THROWS_AS(t.validate(), coart::ParseError);
  t.times = {0, 0.5, 1};
  t.channels = {"a", "b", "a"};
  CHECK_THROWS_WITH_AS(t.validate(), doctest::Contains("channel 'a' appears twice"),
                       coart::ParseError);
  t.channels = {"a", "b", "c"};
  // missing (NaN) is a value; infinity and magnitudes whose squares overflow are not
  t.source = "take.npy";
  t.values(1, 2) = NAN;
  t.validate();
  t.values(2, 1) = -INFINITY;
  CHECK_THROWS_WITH_AS(t.validate(),
                       "coart: take.npy: frame 2, channel 'b': -inf is beyond the 1e+15 a value "
                       "may have (a missing value is NaN)",
                       coart::ParseError);
  t.values(2, 1) = 1e200;
  CHECK_THROWS_WITH_AS(t.validate(), doctest::Contains("channel 'b': 1e+200 is beyond"),
                       coart::ParseError);
}

TEST_CASE("without_frames keeps the description, no frames; the sizes and channel lookup") {
  coart::MotionTrack t;
  t.times = {0, 0.5, 1};
  t.channels = {"jawOpen", "mouthClose"};
  t.units = {"", ""};
  t.values = Eigen::MatrixXd::Ones(3, 2);
  t.values(1, 0) = NAN;
  t.rate = 2;
  t.format = "blendshape CSV";
  t.per_recording_origin = true;
  t.rest_origin = true;
  CHECK(t.frames() == 3);
  CHECK(t.channel_count() == 2);
  CHECK(t.duration() == 1.0);
  CHECK(t.channel_index("mouthClose") == 1);
  CHECK(t.channel_index("mouthclose") == -1);
  CHECK(t.missing_count() == 1);
  const coart::MotionTrack e = t.without_frames();
  CHECK(e.frames() == 0);
  CHECK(e.channel_count() == 2);
  CHECK(e.times.empty());
  CHECK(e.channels == t.channels);
  CHECK(e.units == t.units);
  CHECK(e.rate == 2);
  CHECK(e.format == "blendshape CSV");
  CHECK(e.per_recording_origin);
  CHECK(e.rest_origin);
}

TEST_CASE("rate from timestamps: rounded timestamps and dropped frames") {
  std::vector<double> t;
  for (int k = 1; k <= 600; ++k) t.push_back(std::round(k / 60.0 * 1e6) / 1e6);
  CHECK(coart::MotionTrack::estimate_rate(t) == 60.0);
  std::vector<double> dropped{0, 0.01, 0.02, 0.03, 0.5, 0.51};
  CHECK(coart::MotionTrack::estimate_rate(dropped) == doctest::Approx(100));
}
