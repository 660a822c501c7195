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
///
/// remove_head_motion() is the step learning uses (DatasetOptions::head_motion, `coart learn
/// --rigid`): the head's rigid motion taken out of every marker of a 3-D track (TRC, C3D:
/// channels `<name>.x/.y/.z`) or a 2-D one (MOCHA EMA coils: `<name>.x/.y`, wherever their
/// columns are), from rigid markers named in HeadMotionOptions or found by
/// reference_markers(): the MOCHA reference coils (`bn`, the bridge of the nose, and `ui`, the
/// upper incisor), or markers whose names say they sit on the skull (head, forehead, temple,
/// nasion, ear, ...). Every frame is moved onto the first frame whose rigid markers are all
/// present by the least-squares rigid motion of those markers (Kabsch, Eigen::umeyama without
/// scaling); the other channels are left as they are.
///
///     auto r = coart::remove_head_motion(track, coart::parse_head_motion("auto"));
///     // r.markers: the rigid markers used (none: r.track is the track, unchanged)

#include <coart/core/motion_track.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/core/text.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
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

/// Move every frame of `t` with all `rigid` columns finite onto frame `reference` by the
/// least-squares rigid motion (Kabsch: Eigen::umeyama without scaling) of those points, applied
/// to the points at `moved` (D columns each); frames missing a rigid point are left for gap
/// filling. Returns the largest RMS residual of the fitted rigid points over frames.
template <int D>
double fit_rigid_motion(MotionTrack& t, const std::vector<std::array<Eigen::Index, 3>>& rigid,
                        const std::vector<std::array<Eigen::Index, 3>>& moved,
                        Eigen::Index reference) {
  using Points = Eigen::Matrix<double, D, Eigen::Dynamic>;
  using Point = Eigen::Matrix<double, D, 1>;
  const auto k = static_cast<Eigen::Index>(rigid.size());
  auto point = [&](Eigen::Index f, const std::array<Eigen::Index, 3>& c) {
    Point p;
    for (int d = 0; d < D; ++d) p[d] = t.values(f, c[static_cast<std::size_t>(d)]);
    return p;
  };
  auto points = [&](Eigen::Index f) {
    Points p(D, k);
    for (Eigen::Index j = 0; j < k; ++j) p.col(j) = point(f, rigid[static_cast<std::size_t>(j)]);
    return p;
  };
  const Points ref = points(reference);
  double max_residual = 0;
  for (Eigen::Index f = 0; f < t.frames(); ++f) {
    const Points cur = points(f);
    if (!cur.allFinite()) continue;
    const Eigen::Matrix<double, D + 1, D + 1> tr = Eigen::umeyama(cur, ref, false);
    const Eigen::Matrix<double, D, D> r = tr.template topLeftCorner<D, D>();
    const Point s = tr.template topRightCorner<D, 1>();
    for (const auto& m : moved) {
      const Point p = r * point(f, m) + s;
      for (int d = 0; d < D; ++d) t.values(f, m[static_cast<std::size_t>(d)]) = p[d];
    }
    double res = 0;
    for (Eigen::Index j = 0; j < k; ++j) res += (r * cur.col(j) + s - ref.col(j)).squaredNorm();
    max_residual = std::max(max_residual, std::sqrt(res / static_cast<double>(k)));
  }
  return max_residual;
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
  std::vector<std::array<Eigen::Index, 3>> rigid_points, all_points;
  for (Eigen::Index c : rigid) rigid_points.push_back({c, c + 1, c + 2});
  for (Eigen::Index k = 0; k < m; ++k) all_points.push_back({3 * k, 3 * k + 1, 3 * k + 2});
  out.max_residual = detail::fit_rigid_motion<3>(t, rigid_points, all_points, out.reference);
  return out;
}

/// Which markers carry the head's rigid motion, for remove_head_motion().
struct HeadMotionOptions {
  enum class Mode : std::uint8_t {
    keep,       ///< leave the head's motion in (the default)
    automatic,  ///< the markers reference_markers() finds; none found: keep
    markers     ///< the markers named in `markers`
  };
  Mode mode = Mode::keep;
  /// Mode::markers: the rigid markers (at least 3 of a 3-D track, 2 of a 2-D one).
  std::vector<std::string> markers;
};

/// "none", "auto", or a comma list of marker names ("LFHD,RFHD,LBHD,RBHD"); OptionError
/// otherwise (an empty name, a list of one).
inline HeadMotionOptions parse_head_motion(std::string_view s) {
  HeadMotionOptions o;
  if (s == "none") return o;
  if (s == "auto") {
    o.mode = HeadMotionOptions::Mode::automatic;
    return o;
  }
  o.mode = HeadMotionOptions::Mode::markers;
  for (auto name : split(s, ",", true)) {
    if (trim(name).empty())
      throw OptionError("rigid markers '" + std::string(s) +
                        "': expected none, auto or a comma list of marker names");
    o.markers.emplace_back(trim(name));
  }
  if (o.markers.size() < 2)
    throw OptionError("rigid markers '" + std::string(s) +
                      "': name at least 2 markers (3 for 3-D markers), or auto");
  return o;
}

namespace detail {
/// The columns of marker `name`: x, y and z (-1 for a 2-D marker); x = -1 when there is none.
inline std::array<Eigen::Index, 3> marker_columns(const MotionTrack& t, const std::string& name) {
  return {t.channel_index(name + ".x"), t.channel_index(name + ".y"), t.channel_index(name + ".z")};
}

/// The markers of a track: names with `.x` and `.y` channels (and `.z` for 3-D), in order.
inline std::vector<std::string> marker_names(const MotionTrack& t, bool three_d) {
  std::vector<std::string> out;
  for (const auto& c : t.channels) {
    if (c.size() < 3 || c.compare(c.size() - 2, 2, ".x") != 0) continue;
    const std::string name = c.substr(0, c.size() - 2);
    const auto cols = marker_columns(t, name);
    if (cols[1] >= 0 && (cols[2] >= 0) == three_d) out.push_back(name);
  }
  return out;
}

template <int D>
RigidResult remove_rigid_motion(const MotionTrack& in, const std::vector<std::string>& rigid) {
  std::vector<std::array<Eigen::Index, 3>> moved;  // every marker of D axes
  for (const auto& m : marker_names(in, D == 3)) moved.push_back(marker_columns(in, m));
  std::vector<std::array<Eigen::Index, 3>> cols;
  for (const auto& r : rigid) cols.push_back(marker_columns(in, r));
  RigidResult out{in, -1, 0};
  for (Eigen::Index f = 0; f < in.frames() && out.reference < 0; ++f) {
    bool present = true;
    for (const auto& c : cols)
      for (int d = 0; d < D; ++d)
        present = present && std::isfinite(in.values(f, c[static_cast<std::size_t>(d)]));
    if (present) out.reference = f;
  }
  if (out.reference < 0) throw InputError(Location{in.source}, "no frame has every rigid marker");
  out.max_residual = fit_rigid_motion<D>(out.track, cols, moved, out.reference);
  return out;
}
}  // namespace detail

/// The rigid markers of a marker track, found by name (case ignored): the MOCHA reference coils
/// `bn` and `ui` of a 2-D track, else markers whose names say they sit on the skull (containing
/// head, forehead, temple, nasion, glabella, bridge, ear or tragus, or Vicon's head markers
/// LFHD, RFHD, LBHD, RBHD). Empty when fewer than the fit needs (2 for 2-D markers, 3 for 3-D) are
/// found, or the track is no marker track (MotionTrack::per_recording_origin false).
inline std::vector<std::string> reference_markers(const MotionTrack& t) {
  if (!t.per_recording_origin) return {};
  static constexpr std::string_view skull[] = {"head",   "forehead", "temple", "nasion", "glabella",
                                               "bridge", "ear",      "tragus", "fhd",    "bhd"};
  auto lower = [](std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  for (const bool three_d : {true, false}) {
    const auto names = detail::marker_names(t, three_d);
    std::vector<std::string> found;
    if (!three_d)
      for (const auto& n : names)
        if (lower(n) == "bn" || lower(n) == "ui") found.push_back(n);
    if (found.size() < 2) {
      found.clear();
      for (const auto& n : names) {
        const std::string l = lower(n);
        if (std::any_of(std::begin(skull), std::end(skull),
                        [&](std::string_view k) { return l.find(k) != std::string::npos; }))
          found.push_back(n);
      }
    }
    if (found.size() >= (three_d ? 3u : 2u)) return found;
  }
  return {};
}

/// What remove_head_motion() did: the track, the rigid markers it used (empty: none, the track
/// is unchanged), the reference frame every frame was moved onto, and how rigid the markers were
/// (the largest RMS distance of the fitted rigid markers from the reference, over frames: 0 for
/// a truly rigid set).
struct HeadMotionResult {
  MotionTrack track;
  std::vector<std::string> markers;
  Eigen::Index reference = -1;
  double max_residual = 0;
};

/// `t` with the head's rigid motion removed (the file comment) as `o` says. OptionError naming
/// the track's source when a named marker is missing, the markers mix 2-D and 3-D, or too few
/// are named; InputError when no frame has every rigid marker.
template <class = void>
HeadMotionResult remove_head_motion(const MotionTrack& t, const HeadMotionOptions& o) {
  HeadMotionResult out{t, {}, -1, 0};
  if (o.mode == HeadMotionOptions::Mode::keep) return out;
  out.markers = o.mode == HeadMotionOptions::Mode::automatic ? reference_markers(t) : o.markers;
  if (out.markers.empty()) return out;
  const std::string where = t.source.empty() ? "the motion" : t.source;
  int dims = 0;
  for (const auto& m : out.markers) {
    const auto cols = detail::marker_columns(t, m);
    if (cols[0] < 0 || cols[1] < 0)
      throw OptionError("rigid markers: no marker '" + m + "' (channels " + m + ".x, " + m +
                        ".y) in " + where);
    const int d = cols[2] >= 0 ? 3 : 2;
    if (dims != 0 && d != dims)
      throw OptionError("rigid markers: '" + m + "' in " + where +
                        " does not have the axes of the first marker");
    dims = d;
  }
  if (out.markers.size() < static_cast<std::size_t>(dims))
    throw OptionError("rigid markers: " + std::to_string(dims) + "-D markers need at least " +
                      std::to_string(dims) + " rigid ones, " + std::to_string(out.markers.size()) +
                      " named for " + where);
  if (t.frames() == 0) return out;
  RigidResult r = dims == 3 ? detail::remove_rigid_motion<3>(t, out.markers)
                            : detail::remove_rigid_motion<2>(t, out.markers);
  out.track = std::move(r.track);
  out.reference = r.reference;
  out.max_residual = r.max_residual;
  return out;
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_PREP template RigidResult rigid_normalize<>(const MotionTrack&,
                                                              const RigidOptions&);
COART_PRECOMPILED_PREP template HeadMotionResult remove_head_motion<>(const MotionTrack&,
                                                                      const HeadMotionOptions&);
#endif
}  // namespace coart
