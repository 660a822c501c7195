#pragma once
/// \file head_rotations.hpp
/// Head and eye rotations as Live Link Face keeps them (HeadYaw, HeadPitch, HeadRoll,
/// LeftEyeYaw, ..., RightEyeRoll: radians), from an SMPL-X body pose such as BEAT2's `poses`
/// (55 joints x 3, axis-angle, each joint relative to its parent): the head is the neck and head
/// joints (12, 15) composed, the head's turn on the shoulders; the eyes are joints 23 and 24,
/// relative to the head. Yaw turns about the up axis (y), pitch about the side axis (x), roll
/// about the forward axis (z), applied in that order (R = Ry(yaw) Rx(pitch) Rz(roll)).
/// io/live_link_csv.hpp writes them beside a synthesized animation.
///
///     const coart::NpzArchive z = coart::read_npz("2_scott_0_1_1_head.npz");   // io/npz.hpp
///     const coart::MotionTrack head =
///         coart::smplx_head_rotations(*z.find("poses"), 30, "2_scott_0_1_1_head.npz");

#include <coart/core/error.hpp>
#include <coart/core/motion_track.hpp>
#include <coart/io/npy.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace coart {

/// Yaw, pitch and roll of a rotation R = Ry(yaw) Rx(pitch) Rz(roll) (radians; pitch in
/// [-pi/2, pi/2]).
inline Eigen::Vector3d yaw_pitch_roll(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(1, 2), -1.0, 1.0));
  return {std::atan2(r(0, 2), r(2, 2)), pitch, std::atan2(r(1, 0), r(1, 1))};
}

/// The rotation of an axis-angle vector (its direction the axis, its length the angle).
inline Eigen::Matrix3d axis_angle_rotation(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (!(angle > 0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

/// The 9 Live Link Face rotations (the file comment) of SMPL-X poses (frames x at least 75
/// columns: joints 0-24, 3 axis-angle numbers each) at `fps`. ParseError naming `source` for an
/// array of another shape or a value that is not finite.
inline MotionTrack smplx_head_rotations(const NpyArray& poses, double fps,
                                        const std::string& source) {
  if (poses.is_string() || poses.shape.size() != 2 || poses.shape[1] < 75)
    throw ParseError(Location{source},
                     "expected SMPL-X poses (frames, 3 x 55 joints) with the head at columns "
                     "45-47 and the eyes at 69-74, found " +
                         poses.describe());
  if (!(fps > 0) || !std::isfinite(fps))
    throw ParseError(Location{source}, "the poses need a positive frame rate");
  const std::size_t n = poses.shape[0];
  MotionTrack t;
  t.source = source;
  t.format = "SMPL-X head and eye rotations";
  t.rate = fps;
  t.channels = {"HeadYaw",     "HeadPitch",   "HeadRoll",      "LeftEyeYaw",  "LeftEyePitch",
                "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};
  t.units.assign(9, "rad");
  t.values.resize(static_cast<Eigen::Index>(n), 9);
  auto joint = [&](std::size_t f, std::size_t j) {
    const Eigen::Vector3d v(poses.at(f, 3 * j), poses.at(f, 3 * j + 1), poses.at(f, 3 * j + 2));
    if (!v.allFinite())
      throw ParseError(Location{source}, "frame " + std::to_string(f) + ": joint " +
                                             std::to_string(j) + " is not a finite rotation");
    return axis_angle_rotation(v);
  };
  for (std::size_t f = 0; f < n; ++f) {
    t.times.push_back(static_cast<double>(f) / fps);
    const std::array<Eigen::Vector3d, 3> ypr = {yaw_pitch_roll(joint(f, 12) * joint(f, 15)),
                                                yaw_pitch_roll(joint(f, 23)),
                                                yaw_pitch_roll(joint(f, 24))};
    for (std::size_t k = 0; k < 3; ++k)
      t.values.row(static_cast<Eigen::Index>(f)).segment(static_cast<Eigen::Index>(3 * k), 3) =
          ypr[k].transpose();
  }
  return t;
}

}  // namespace coart
