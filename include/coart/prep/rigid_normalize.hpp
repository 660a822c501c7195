#pragma once
/// \file rigid_normalize.hpp
/// Rigid normalization of marker tracks (paper, sec. 4): translate every frame so the nose marker
/// is the origin, then rotate it onto a reference frame by a least-squares rigid fit of the rigid
/// markers (nose, eye corners, ...) with Eigen::umeyama (no scaling). The reference is a given
/// frame, or by default the most neutral closed-mouth frame: the one whose mouth markers are
/// nearest their mean shape among the frames with the smallest lip opening.
///
///     markers are channels `<name>.x`, `<name>.y`, `<name>.z`
///
/// Example:
///     auto norm = coart::rigid_normalize(track, {.nose = "Nose", .rigid = {"Nose", "LEye",
///     "REye"}});

#include <coart/prep/motion_track.hpp>

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace coart {

struct RigidOptions {
  std::string nose;                  ///< marker that becomes the origin
  std::vector<std::string> rigid;    ///< markers that move with the skull (at least 3)
  Eigen::Index reference = -1;       ///< frame index; -1 = choose (see the file comment)
  std::string upper_lip, lower_lip;  ///< for choosing a closed-mouth reference (optional)
};

struct RigidResult {
  MotionTrack track;
  Eigen::Index reference = 0;
  double max_residual = 0;  ///< largest RMS fit residual of the rigid markers over frames
};

namespace detail {
inline Eigen::Index marker_column(const MotionTrack& t, const std::string& name) {
  const Eigen::Index c = t.channel_index(name + ".x");
  if (c < 0 || t.channel_index(name + ".y") != c + 1 || t.channel_index(name + ".z") != c + 2)
    throw OptionError("rigid normalization: no marker '" + name + "' (channels " + name +
                      ".x/.y/.z) in " + t.source);
  return c;
}
}  // namespace detail

template <class = void>
RigidResult rigid_normalize(const MotionTrack& in, const RigidOptions& o) {
  if (in.channel_count() % 3 != 0)
    throw DimensionError("rigid normalization: the channels are not x/y/z triples");
  if (o.rigid.size() < 3) throw OptionError("rigid normalization needs at least 3 rigid markers");
  const Eigen::Index nose = detail::marker_column(in, o.nose);
  std::vector<Eigen::Index> rigid;
  for (const auto& r : o.rigid) rigid.push_back(detail::marker_column(in, r));
  const Eigen::Index n = in.frames(), m = in.channel_count() / 3;
  if (n == 0) return {in, 0, 0};

  RigidResult out{in, o.reference, 0};
  MotionTrack& t = out.track;
  // translate: nose to the origin
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d origin = in.values.row(i).segment<3>(nose).transpose();
    for (Eigen::Index k = 0; k < m; ++k) t.values.row(i).segment<3>(3 * k) -= origin.transpose();
  }
  if (out.reference < 0) {
    out.reference = 0;
    if (!o.upper_lip.empty() && !o.lower_lip.empty()) {
      const Eigen::Index ul = detail::marker_column(in, o.upper_lip),
                         ll = detail::marker_column(in, o.lower_lip);
      Eigen::VectorXd opening(n);
      for (Eigen::Index i = 0; i < n; ++i)
        opening[i] = (t.values.row(i).segment<3>(ul) - t.values.row(i).segment<3>(ll)).norm();
      std::vector<double> sorted(opening.data(), opening.data() + n);
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 10),
                       sorted.end());
      const double closed = sorted[static_cast<std::size_t>(n / 10)];
      const Eigen::RowVectorXd mean = t.values.colwise().mean();
      double best = INFINITY;
      for (Eigen::Index i = 0; i < n; ++i)
        if (opening[i] <= closed) {
          const double dist = (t.values.row(i) - mean).squaredNorm();
          if (dist < best) best = dist, out.reference = i;
        }
    }
  }
  if (out.reference >= n)
    throw OptionError("rigid normalization: reference frame " + std::to_string(out.reference) +
                      " of " + std::to_string(n));
  const auto rk = static_cast<Eigen::Index>(rigid.size());
  Eigen::Matrix3Xd ref(3, rk);
  for (Eigen::Index k = 0; k < rk; ++k)
    ref.col(k) =
        t.values.row(out.reference).segment<3>(rigid[static_cast<std::size_t>(k)]).transpose();
  Eigen::Matrix3Xd cur(3, rk);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < rk; ++k)
      cur.col(k) = t.values.row(i).segment<3>(rigid[static_cast<std::size_t>(k)]).transpose();
    if (!cur.allFinite()) continue;  // leave frames with missing rigid markers for gap filling
    const Eigen::Matrix4d tr = Eigen::umeyama(cur, ref, false);
    const Eigen::Matrix3d r = tr.topLeftCorner<3, 3>();
    const Eigen::Vector3d s = tr.topRightCorner<3, 1>();
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Vector3d p = t.values.row(i).segment<3>(3 * k).transpose();
      t.values.row(i).segment<3>(3 * k) = (r * p + s).transpose();
    }
    double res = 0;
    for (Eigen::Index k = 0; k < rk; ++k) res += (r * cur.col(k) + s - ref.col(k)).squaredNorm();
    out.max_residual = std::max(out.max_residual, std::sqrt(res / static_cast<double>(rk)));
  }
  return out;
}

}  // namespace coart
