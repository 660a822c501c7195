#include <coart/io/head_rotations.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <tuple>

namespace {
Eigen::Matrix3d ypr_rotation(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

// SMPL-X poses of `frames` frames, 55 joints, all zero
coart::NpyArray poses(std::size_t frames) {
  coart::NpyArray a;
  a.descr = "<f8";
  a.shape = {frames, 165};
  a.values.assign(frames * 165, 0.0);
  return a;
}

void set_joint(coart::NpyArray& a, std::size_t f, std::size_t j, const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  const Eigen::Vector3d v = aa.angle() * aa.axis();
  for (std::size_t k = 0; k < 3; ++k) a.values[f * 165 + 3 * j + k] = v(static_cast<int>(k));
}
}  // namespace

TEST_CASE("yaw, pitch, roll: R = Ry(yaw) Rx(pitch) Rz(roll) read back") {
  for (const auto& [y, p, r] :
       {std::tuple(0.3, -0.2, 0.1), std::tuple(-1.2, 0.7, -0.4), std::tuple(2.5, 0.0, 3.0)}) {
    const Eigen::Vector3d got = coart::yaw_pitch_roll(ypr_rotation(y, p, r));
    CHECK(got(0) == doctest::Approx(y));
    CHECK(got(1) == doctest::Approx(p));
    CHECK(got(2) == doctest::Approx(r));
  }
  CHECK(coart::axis_angle_rotation(Eigen::Vector3d::Zero()).isIdentity());
  const Eigen::Matrix3d quarter = coart::axis_angle_rotation({0, std::numbers::pi / 2, 0});
  CHECK(quarter.isApprox(ypr_rotation(std::numbers::pi / 2, 0, 0), 1e-12));
}

TEST_CASE("smplx_head_rotations: neck and head composed, eyes relative to the head") {
  coart::NpyArray a = poses(2);
  set_joint(a, 1, 12, ypr_rotation(0.2, 0, 0));   // neck turns 0.2 rad
  set_joint(a, 1, 15, ypr_rotation(0.1, 0, 0));   // head turns 0.1 more about the same axis
  set_joint(a, 1, 23, ypr_rotation(0, -0.3, 0));  // left eye looks up/down
  set_joint(a, 1, 24, ypr_rotation(0, 0, 0.25));  // right eye rolls
  const coart::MotionTrack t = coart::smplx_head_rotations(a, 30, "poses.npy");
  REQUIRE(t.channels.size() == 9);
  CHECK(t.channels[0] == "HeadYaw");
  CHECK(t.units[0] == "rad");
  CHECK(t.times == std::vector<double>{0, 1.0 / 30});
  CHECK(t.values.row(0).isZero());
  CHECK(t.values(1, 0) == doctest::Approx(0.3));
  CHECK(t.values(1, 4) == doctest::Approx(-0.3));  // LeftEyePitch
  CHECK(t.values(1, 8) == doctest::Approx(0.25));  // RightEyeRoll
  CHECK(t.values(1, 1) == doctest::Approx(0).epsilon(1e-12));
}

TEST_CASE("smplx_head_rotations: arrays of another shape and values that are not finite") {
  coart::NpyArray narrow = poses(1);
  narrow.shape = {1, 60};
  narrow.values.resize(60);
  CHECK_THROWS_WITH_AS(coart::smplx_head_rotations(narrow, 30, "poses.npy"),
                       doctest::Contains("poses.npy: expected SMPL-X poses"), coart::ParseError);
  coart::NpyArray bad = poses(3);
  bad.values[2 * 165 + 3 * 23] = NAN;
  CHECK_THROWS_WITH_AS(coart::smplx_head_rotations(bad, 30, "poses.npy"),
                       doctest::Contains("frame 2: joint 23 is not a finite rotation"),
                       coart::ParseError);
  CHECK_THROWS_AS(coart::smplx_head_rotations(poses(1), 0, "poses.npy"), coart::ParseError);
}
