#pragma once
/// \file landmark_normalize.hpp
/// Head motion out of tracked facial landmarks (iBUG-300W 68 points, io/landmarks_csv.hpp), the
/// paper's first step done for points tracked in video: every frame is mapped onto the
/// recording's reference head by the least-squares similarity (rotation, translation, scale;
/// Umeyama) of the points that move with the skull (by default the nose bridge and tip 27-30
/// and the eye corners 36, 39, 42, 45), then into one documented frame that every recording
/// shares:
///
///  - origin at the reference's nose tip (point 30),
///  - x along the line from its right outer eye corner (36) to its left (45), y up (image
///    rows point down; they are flipped), z toward the viewer for 3-D points,
///  - scale: the outer eye corners 100 units apart (so 1 unit is 1% of the inter-ocular
///    distance, about 0.9-1 mm on an adult).
///
/// The reference head is the Procrustes mean of the recording's skull points (frames with all of
/// them). A frame missing a skull point loses every point (NaN: a gap that gap filling or the
/// sampler handles, never a zero). What the mapping removed is reported: the largest rotation,
/// the range of scale, and how far the skull points moved on average.
///
///     track channels `<region><i>.x/.y(/.z)` as read_landmarks_csv names them
///
/// Example:
///     auto r = coart::normalize_landmarks(coart::read_landmarks_csv("bbaf3s.csv"));
///     // r.track: the same channels, head motion removed; r.rotation_max_deg, ...

#include <coart/core/error.hpp>
#include <coart/core/motion_track.hpp>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace coart {

inline constexpr int landmark_count = 68;  ///< points of the iBUG-300W layout

/// The name of point i (0..67) of the iBUG layout: "jaw8", "nose30", "lip62".
inline std::string landmark_point_name(int i) {
  const char* region = i <= 16   ? "jaw"
                       : i <= 26 ? "brow"
                       : i <= 35 ? "nose"
                       : i <= 47 ? "eye"
                                 : "lip";
  return region + std::to_string(i);
}

/// Whether a track holds 68-point landmarks (channels `nose30.x`, `eye36.x`, `eye45.x`, ...).
inline bool is_landmark_track(const MotionTrack& t) {
  return t.channel_index("nose30.x") >= 0 && t.channel_index("eye36.x") >= 0 &&
         t.channel_index("eye45.x") >= 0;
}

struct LandmarkNormalizeOptions {
  std::vector<int> skull = {27, 28, 29, 30, 36, 39, 42, 45};  ///< points that move with the head
  int origin = 30;                                            ///< the point that becomes the origin
  int eye_right = 36;  ///< the eye corners that set the x axis and the scale
  int eye_left = 45;
  double eye_distance = 100;  ///< their distance in the result
};

struct LandmarkNormalizeResult {
  MotionTrack track;
  Eigen::Index frames_fitted = 0;       ///< frames with every skull point
  double rotation_max_deg = 0;          ///< largest rotation of a frame from the reference head
  double scale_min = 1, scale_max = 1;  ///< the range of the frames' scale to the reference
  double skull_motion_rms = 0;          ///< RMS movement of the skull points removed, result units
  double residual_rms = 0;              ///< RMS of the skull points about the fit, result units
};

namespace detail {
template <int D>
using LandmarkPoints = Eigen::Matrix<double, D, Eigen::Dynamic>;
template <int D>
using LandmarkTransform = Eigen::Matrix<double, D + 1, D + 1>;

/// Where a landmark track's points are: the columns of the skull points (o.skull, in order) and
/// of every point it has, and the places among the skull points of the origin and eye corners.
template <int D>
struct LandmarkFitColumns {
  std::vector<std::array<Eigen::Index, D>> skull, all;
  Eigen::Index origin = 0, eye_right = 0, eye_left = 0;
};

template <int D>
LandmarkFitColumns<D> landmark_fit_columns(const MotionTrack& in,
                                           const LandmarkNormalizeOptions& o) {
  static constexpr const char* axis[] = {".x", ".y", ".z"};
  auto columns = [&](int i) {
    std::array<Eigen::Index, D> c{};
    for (int d = 0; d < D; ++d) {
      c[static_cast<std::size_t>(d)] = in.channel_index(landmark_point_name(i) + axis[d]);
      if (c[static_cast<std::size_t>(d)] < 0)
        throw OptionError("landmark normalization: " + in.source + " has no point " +
                          std::to_string(i) + " (" + landmark_point_name(i) + axis[d] + ")");
    }
    return c;
  };
  LandmarkFitColumns<D> c;
  for (int i : o.skull) c.skull.push_back(columns(i));
  if (c.skull.size() < 3) throw OptionError("landmark normalization needs 3 skull points or more");
  for (int i = 0; i < landmark_count; ++i)
    if (in.channel_index(landmark_point_name(i) + ".x") >= 0) c.all.push_back(columns(i));
  const auto index_of = [&](int point) {
    const auto it = std::find(o.skull.begin(), o.skull.end(), point);
    if (it == o.skull.end())
      throw OptionError("landmark normalization: point " + std::to_string(point) +
                        " must be one of the skull points");
    return static_cast<Eigen::Index>(it - o.skull.begin());
  };
  c.origin = index_of(o.origin);
  c.eye_right = index_of(o.eye_right);
  c.eye_left = index_of(o.eye_left);
  return c;
}

/// The points at the columns `cols` of frame f, D by #points.
template <int D>
LandmarkPoints<D> landmark_points(const MotionTrack& in, Eigen::Index f,
                                  const std::vector<std::array<Eigen::Index, D>>& cols) {
  LandmarkPoints<D> p(D, static_cast<Eigen::Index>(cols.size()));
  for (std::size_t j = 0; j < cols.size(); ++j)
    for (int d = 0; d < D; ++d)
      p(d, static_cast<Eigen::Index>(j)) = in.values(f, cols[j][static_cast<std::size_t>(d)]);
  return p;
}

/// The points moved by the similarity t.
template <int D>
LandmarkPoints<D> apply_similarity(const LandmarkTransform<D>& t, const LandmarkPoints<D>& p) {
  return (t.template topLeftCorner<D, D>() * p).colwise() + t.template topRightCorner<D, 1>();
}

/// The reference head: the Procrustes mean of the skull points of the `complete` frames.
template <int D>
LandmarkPoints<D> reference_head(const MotionTrack& in, const std::vector<Eigen::Index>& complete,
                                 const std::vector<std::array<Eigen::Index, D>>& skull) {
  using Points = LandmarkPoints<D>;
  const auto k = static_cast<Eigen::Index>(skull.size());
  Points ref = landmark_points<D>(in, complete.front(), skull);
  for (int iteration = 0; iteration < 3; ++iteration) {
    Points sum = Points::Zero(D, k);
    Eigen::Matrix<double, D, D> rotations = Eigen::Matrix<double, D, D>::Zero();
    for (Eigen::Index f : complete) {
      const Points p = landmark_points<D>(in, f, skull);
      const LandmarkTransform<D> t = Eigen::umeyama(p, ref, true);
      sum += apply_similarity<D>(t, p);
      rotations += t.template topLeftCorner<D, D>();
    }
    ref = sum / static_cast<double>(complete.size());
    // the mean's orientation is the first frame's: turn it to the frames' average orientation
    // (the rotation nearest the mean of their rotations), so rotations are measured from it
    Eigen::JacobiSVD<Eigen::Matrix<double, D, D>> svd(rotations,
                                                      Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix<double, D, D> mean = svd.matrixU() * svd.matrixV().transpose();
    if (mean.determinant() < 0) {
      Eigen::Matrix<double, D, D> fix = Eigen::Matrix<double, D, D>::Identity();
      fix(D - 1, D - 1) = -1;
      mean = svd.matrixU() * fix * svd.matrixV().transpose();
    }
    ref = mean.transpose() * ref;
  }
  return ref;
}

/// The shared frame (the file comment) of the reference head: origin, eye line along x, y up (z
/// toward the viewer), eye distance. NumericError naming `in` when the eye corners coincide.
template <int D>
LandmarkTransform<D> shared_landmark_frame(const MotionTrack& in, const LandmarkPoints<D>& ref,
                                           const LandmarkFitColumns<D>& c,
                                           const LandmarkNormalizeOptions& o) {
  const Eigen::Matrix<double, D, 1> eye = ref.col(c.eye_left) - ref.col(c.eye_right);
  if (!(eye.norm() > 0))
    throw NumericError("landmark normalization: " + in.source + ": the eye corners coincide");
  Eigen::Matrix<double, D, D> rot;
  if constexpr (D == 2) {
    const double a = std::atan2(eye.y(), eye.x());
    rot << std::cos(a), std::sin(a), -std::sin(a), std::cos(a);
  } else {
    rot = Eigen::Quaterniond::FromTwoVectors(eye, Eigen::Vector3d::UnitX()).toRotationMatrix();
  }
  Eigen::Matrix<double, D, D> flip = Eigen::Matrix<double, D, D>::Identity();
  for (int d = 1; d < D; ++d) flip(d, d) = -1;
  LandmarkTransform<D> shared = LandmarkTransform<D>::Identity();
  shared.template topLeftCorner<D, D>() = (o.eye_distance / eye.norm()) * flip * rot;
  shared.template topRightCorner<D, 1>() =
      -shared.template topLeftCorner<D, D>() * ref.col(c.origin);
  return shared;
}

template <int D>
LandmarkNormalizeResult normalize_landmarks_d(const MotionTrack& in,
                                              const LandmarkNormalizeOptions& o) {
  using Points = LandmarkPoints<D>;
  using Transform = LandmarkTransform<D>;
  const LandmarkFitColumns<D> c = landmark_fit_columns<D>(in, o);
  const auto k = static_cast<Eigen::Index>(c.skull.size());
  std::vector<Eigen::Index> complete;
  for (Eigen::Index f = 0; f < in.frames(); ++f)
    if (landmark_points<D>(in, f, c.skull).allFinite()) complete.push_back(f);
  LandmarkNormalizeResult r{in};
  r.frames_fitted = static_cast<Eigen::Index>(complete.size());
  for (const auto& cols : c.all)  // frames without a fit keep no point
    for (Eigen::Index col : cols) r.track.values.col(col).setConstant(std::nan(""));
  if (complete.empty()) return r;
  const Points ref = reference_head<D>(in, complete, c.skull);
  const Transform shared = shared_landmark_frame<D>(in, ref, c, o);
  double moved = 0, residual = 0;
  r.scale_min = INFINITY, r.scale_max = 0;
  for (Eigen::Index f : complete) {
    const Points p = landmark_points<D>(in, f, c.skull);
    const Transform fit = Eigen::umeyama(p, ref, true);
    const Transform t = shared * fit;
    const Points out = apply_similarity<D>(t, landmark_points<D>(in, f, c.all));
    for (std::size_t j = 0; j < c.all.size(); ++j)
      for (int d = 0; d < D; ++d)
        r.track.values(f, c.all[j][static_cast<std::size_t>(d)]) =
            out(d, static_cast<Eigen::Index>(j));
    const Eigen::Matrix<double, D, D> lin = fit.template topLeftCorner<D, D>();
    const double s = std::pow(std::abs(lin.determinant()), 1.0 / D);
    const Eigen::Matrix<double, D, D> rf = lin / s;
    const double angle = std::acos(std::clamp((rf.trace() - (D - 2)) / 2, -1.0, 1.0));
    r.rotation_max_deg = std::max(r.rotation_max_deg, angle * 180 / std::numbers::pi);
    r.scale_min = std::min(r.scale_min, s), r.scale_max = std::max(r.scale_max, s);
    moved +=
        (apply_similarity<D>(shared, p) - apply_similarity<D>(t, p)).colwise().squaredNorm().sum();
    residual += (apply_similarity<D>(t, p) - apply_similarity<D>(shared, ref))
                    .colwise()
                    .squaredNorm()
                    .sum();
  }
  const double n = static_cast<double>(complete.size() * static_cast<std::size_t>(k));
  r.skull_motion_rms = std::sqrt(moved / n);
  r.residual_rms = std::sqrt(residual / n);
  return r;
}
}  // namespace detail

/// The track with the head's motion removed (see the file comment). Throws OptionError when a
/// skull point is missing from the channels, NumericError when the reference's eye corners
/// coincide.
template <class = void>
LandmarkNormalizeResult normalize_landmarks(const MotionTrack& track,
                                            const LandmarkNormalizeOptions& o = {}) {
  return track.channel_index("nose30.z") >= 0 ? detail::normalize_landmarks_d<3>(track, o)
                                              : detail::normalize_landmarks_d<2>(track, o);
}

}  // namespace coart
