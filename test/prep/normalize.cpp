#include <coart/io/est.hpp>
#include <coart/io/label_file.hpp>
#include <coart/prep/motion_track.hpp>
#include <coart/prep/normalize.hpp>
#include <coart/prep/resample.hpp>

#include "../io/malformed.hpp"

#include <doctest/doctest.h>

namespace {
// Two channels over 1 s at 10 Hz: a = t, b = 2 + (t < 0.3 ? 0 : 1); silence over [0, 0.3).
coart::MotionTrack ramp() {
  coart::MotionTrack t;
  t.channels = {"a", "b"};
  t.values.resize(10, 2);
  for (int i = 0; i < 10; ++i) {
    t.times.push_back(0.1 * i);
    t.values(i, 0) = 0.1 * i;
    t.values(i, 1) = i < 3 ? 2 : 3;
  }
  t.rate = 10;
  t.source = "ramp";
  t.per_recording_origin = true;
  return t;
}
coart::PhoneSequence silence_then_speech() {
  coart::PhoneSequence p;
  p.phones = {{0, 0.0, 0.25, "sil"}, {1, 0.25, 1.0, "AA"}};
  return p;
}
}  // namespace

TEST_CASE("recording frames: the mean, the rest pose, the spread; auto by the kind of motion") {
  const auto t = ramp();
  const auto ph = silence_then_speech();
  coart::RecordingFrame m = coart::recording_frame(t, ph, {coart::Centre::mean});
  CHECK(m.centre == coart::Centre::mean);
  CHECK(m.offset[0] == doctest::Approx(0.45));
  CHECK(m.offset[1] == doctest::Approx(2.7));
  CHECK(m.scale.isOnes());
  const auto r = coart::recording_frame(t, ph, {coart::Centre::rest});  // frames 0, 0.1, 0.2
  CHECK(r.centre == coart::Centre::rest);
  CHECK(r.offset[0] == doctest::Approx(0.1));
  CHECK(r.offset[1] == doctest::Approx(2));
  const auto s = coart::recording_frame(t, ph, {coart::Centre::mean, true});
  CHECK(s.scale[1] == doctest::Approx(std::sqrt(0.21)));  // 3 of 10 at 2, 7 at 3
  // auto: markers and EMA centre on the mean, blendshape weights stay
  CHECK(coart::recording_frame(t, ph, {}).centre == coart::Centre::mean);
  auto w = t;
  w.per_recording_origin = false;
  CHECK(coart::recording_frame(w, ph, {}).empty());
  // no silence: the rest pose falls back to the mean
  coart::PhoneSequence speech;
  speech.phones = {{1, 0.0, 1.0, "AA"}};
  const auto fallback = coart::recording_frame(t, speech, {coart::Centre::rest});
  CHECK(fallback.centre == coart::Centre::mean);
  CHECK(fallback.offset[0] == doctest::Approx(0.45));
  // a channel that does not move cannot be scaled; one with no value cannot be centred
  auto flat = t;
  flat.values.col(1).setConstant(1);
  CHECK_THROWS_WITH_AS(coart::recording_frame(flat, ph, {coart::Centre::mean, true}),
                       doctest::Contains("channel 'b' does not move"), coart::OptionError);
  auto empty = t;
  empty.values.col(0).setConstant(std::nan(""));
  CHECK_THROWS_WITH_AS(coart::recording_frame(empty, ph, {coart::Centre::mean}),
                       doctest::Contains("ramp: channel 'a' has no value"), coart::NumericError);
  // what normalization reads survives channel selection and resampling
  auto u = t;
  u.units = {"mm", "rad"};
  const auto sel = coart::select_channels(u, std::vector<Eigen::Index>{1});
  CHECK(sel.units == std::vector<std::string>{"rad"});
  CHECK(sel.per_recording_origin);
  CHECK(sel.channels == std::vector<std::string>{"b"});
  const auto rs = coart::resample(u, 20);
  CHECK(rs.units == u.units);
  CHECK(rs.per_recording_origin);
  CHECK(rs.source == "ramp");
  CHECK(rs.frames() == 19);
  CHECK(coart::parse_centre("rest") == coart::Centre::rest);
  CHECK_THROWS_AS(coart::parse_centre("median"), coart::OptionError);
}

TEST_CASE("two sessions of the same speech, moved and scaled, meet in one frame (real EMA)") {
  const std::string b = coart_test::data_path("mocha-fsew0-001/fsew0_001");
  const coart::MotionTrack a = coart::read_est(b + ".ema");
  const coart::PhoneSequence ph = coart::read_label_file(b + ".lab");
  REQUIRE(a.per_recording_origin);
  // the second session: every sensor 3 mm off and the head 10% larger, per channel
  coart::MotionTrack other = a;
  for (Eigen::Index c = 0; c < other.channel_count(); ++c)
    other.values.col(c) = other.values.col(c) * (1 + 0.1 * static_cast<double>(c % 2)) +
                          Eigen::VectorXd::Constant(other.frames(), 3.0 + static_cast<double>(c));
  for (bool scale : {false, true}) {
    CAPTURE(scale);
    const coart::NormalizeOptions o{coart::Centre::mean, scale};
    const auto fa = coart::recording_frame(a, ph, o), fo = coart::recording_frame(other, ph, o);
    const auto avg = coart::average_frame({fa, fo});
    const auto na = coart::normalize(a, fa, avg), no = coart::normalize(other, fo, avg);
    const double err = (na.values - no.values).cwiseAbs().maxCoeff();
    if (scale) {
      CHECK(err < 1e-9 * a.values.cwiseAbs().maxCoeff());  // offset and scale both undone
    } else {
      CHECK(err > 0.1);  // the 10% scale remains (a channel's motion is 10% larger)
      // the odd (unscaled) channels meet exactly
      for (Eigen::Index c = 0; c < a.channel_count(); c += 2)
        CHECK((na.values.col(c) - no.values.col(c)).cwiseAbs().maxCoeff() <
              1e-9 * a.values.cwiseAbs().maxCoeff());
    }
    // the average frame lies between the two sessions
    CHECK(avg.offset[0] == doctest::Approx(fa.offset[0] + 1.5));
  }
  // without normalization the even channels are 3 + c apart everywhere
  for (Eigen::Index c = 0; c < a.channel_count(); c += 2)
    CHECK((other.values.col(c) - a.values.col(c)).minCoeff() ==
          doctest::Approx(3.0 + static_cast<double>(c)));
  CHECK_THROWS_AS(
      coart::normalize(a, coart::recording_frame(a, ph, {coart::Centre::mean}),
                       coart::RecordingFrame{coart::Centre::mean, Eigen::VectorXd::Zero(2),
                                             Eigen::VectorXd::Ones(2)}),
      coart::DimensionError);
}
