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

#include <algorithm>
#include <array>
#include <cctype>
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

/// `in` with the nose marker at the origin of every frame and every frame rotated onto the
/// reference frame (the file comment). DimensionError when the channels are not x/y/z triples,
/// OptionError for a missing marker, fewer than 3 rigid markers or a reference frame past the end.
COART_FUNCTION RigidResult rigid_normalize(const MotionTrack& in, const RigidOptions& o);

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
COART_FUNCTION HeadMotionResult remove_head_motion(const MotionTrack& t,
                                                   const HeadMotionOptions& o);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/prep/rigid_normalize.cpp>
#endif
