#include <coart/io/landmarks_csv.hpp>
#include <coart/prep/landmark_normalize.hpp>

#include "../io/malformed.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

namespace {
/// A 68-point face in image coordinates (y down): eyes level, the outer corners 60 px apart, the
/// nose tip at (100, 120); frame f opens the lower lip by f px and moves the head by a
/// similarity (angle, scale, shift) of its own.
coart::MotionTrack moving_face() {
  const double angle[] = {-0.15, 0, 0.1, 0.15, -0.1}, scale[] = {0.9, 1, 1.1, 1.05, 0.95};
  coart::MotionTrack t;
  for (int i = 0; i < 68; ++i)
    for (const char* a : {".x", ".y"}) t.channels.push_back(coart::landmark_point_name(i) + a);
  t.values.resize(5, 136);
  for (int f = 0; f < 5; ++f) {
    t.times.push_back(0.04 * f);
    for (int i = 0; i < 68; ++i) {
      Eigen::Vector2d p(100 + 7 * std::cos(i), 120 + 9 * std::sin(1.7 * i));  // a rigid shape
      if (i == 36) p = {70, 90};
      if (i == 45) p = {130, 90};
      if (i == 30) p = {100, 120};
      if (i >= 56 && i <= 58) p.y() += f;  // the lower lip moves down
      const Eigen::Rotation2Dd r(angle[f]);
      const Eigen::Vector2d q = scale[f] * (r * p) + Eigen::Vector2d(3.0 * f, -2.0 * f);
      t.values(f, 2 * i) = q.x();
      t.values(f, 2 * i + 1) = q.y();
    }
  }
  t.rate = 25;
  return t;
}
}  // namespace

TEST_CASE("landmark normalization: head motion out, the shared frame, the lips' motion kept") {
  const auto r = coart::normalize_landmarks(moving_face());
  const auto& t = r.track;
  auto at = [&](int f, int point, int axis) {
    return t.values(f, t.channel_index(coart::landmark_point_name(point) + (axis ? ".y" : ".x")));
  };
  CHECK(r.frames_fitted == 5);
  for (int f = 0; f < 5; ++f) {
    CAPTURE(f);
    CHECK(at(f, 30, 0) == doctest::Approx(0).epsilon(1e-9).scale(1));  // origin: the nose tip
    CHECK(at(f, 30, 1) == doctest::Approx(0).scale(1));
    CHECK(at(f, 45, 0) - at(f, 36, 0) == doctest::Approx(100));  // 100 units eye to eye
    CHECK(at(f, 45, 1) == doctest::Approx(at(f, 36, 1)));        // level
    CHECK(at(f, 36, 1) == doctest::Approx(30 * 100.0 / 60));     // eyes above the nose: y up
    // the lower lip went down f px in the head's own frame: -f * 100 / 60 units
    CHECK(at(f, 57, 1) - at(0, 57, 1) == doctest::Approx(-f * 100.0 / 60));
    CHECK(at(f, 57, 0) == doctest::Approx(at(0, 57, 0)));
    CHECK(at(f, 48, 1) == doctest::Approx(at(0, 48, 1)));  // a rigid mouth corner stays put
  }
  CHECK(r.residual_rms < 1e-9);
  CHECK(r.rotation_max_deg == doctest::Approx(0.15 * 180 / std::numbers::pi).epsilon(0.05));
  CHECK(r.scale_max / r.scale_min == doctest::Approx(1.1 / 0.9).epsilon(0.01));
  CHECK(r.skull_motion_rms > 1);
}

TEST_CASE("landmark normalization: frames without a face stay missing; a GRID take") {
  const auto raw = coart::read_landmarks_csv(coart_test::data_path("grid-s1/bbizzn.csv"));
  const auto r = coart::normalize_landmarks(raw);
  CHECK(r.frames_fitted == 75 - 12);
  CHECK(std::isnan(r.track.values(0, 0)));
  // the speaker's head hardly moves in a studio: a few degrees, a few units
  CHECK(r.rotation_max_deg < 5);
  CHECK(r.skull_motion_rms < 5);
  CHECK(r.residual_rms < 2);
  const auto e36 = r.track.channel_index("eye36.x"), e45 = r.track.channel_index("eye45.x");
  CHECK(r.track.values(40, e45) - r.track.values(40, e36) == doctest::Approx(100).epsilon(0.03));
  auto missing = raw;
  missing.channels[60] = "nosetip.x";
  CHECK_THROWS_WITH_AS(coart::normalize_landmarks(missing),
                       doctest::Contains("has no point 30 (nose30.x)"), coart::OptionError);
}
