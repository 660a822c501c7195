#pragma once
/// \file blendshape_csv.hpp
/// Blendshape CSV -> MotionTrack: a header row naming a time column and the channels, then one
/// row per frame. Two layouts:
///  - plain: `time,<name>,<name>,...` (the time column may be called time, Time, timestamp or
///    t; seconds);
///  - Live Link Face (ARKit on iPhone): `Timecode,BlendShapeCount,EyeBlinkLeft,...` where
///    Timecode is `HH:MM:SS:FF.fff` at `fps` (LLF records at 60); the capitalised ARKit names are
///    mapped to ARKit's own spelling (`EyeBlinkLeft` -> `eyeBlinkLeft`), BlendShapeCount dropped.
/// Empty cells are missing values (NaN). Times are made relative to the first frame for LLF.
///
/// Example:
///     auto track = coart::read_blendshape_csv("26_reamey_0_103_103_head.csv");

#include <coart/core/motion_track.hpp>
#include <coart/io/csv_frames.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <string>
#include <unordered_set>
#include <vector>

namespace coart {

struct BlendshapeCsvOptions {
  double fps = 60;  ///< Live Link Face timecode frame rate
};

namespace detail {
/// `HH:MM:SS:FF(.fff)` at fps -> seconds.
inline bool parse_timecode(std::string_view tc, double fps, double& seconds) {
  const auto parts = split(trim(tc), ":", true);
  if (parts.size() != 4) return false;
  double v[4];
  for (int k = 0; k < 4; ++k)
    if (!try_parse_double(parts[static_cast<std::size_t>(k)], v[k]) || v[k] < 0) return false;
  seconds = v[0] * 3600 + v[1] * 60 + v[2] + v[3] / fps;
  return true;
}
}  // namespace detail

inline MotionTrack parse_blendshape_csv(std::string_view text, const std::string& source,
                                        const BlendshapeCsvOptions& options = {}) {
  detail::CsvFrames csv(text, source);
  const auto& header = csv.header();
  const std::string_view first = detail::trim(header[0]);
  const bool llf = detail::equals_ci(first, "Timecode");
  if (!llf && !detail::equals_ci(first, "time") && !detail::equals_ci(first, "timestamp") &&
      !detail::equals_ci(first, "t"))
    throw ParseError(Location::at_line(source, 1),
                     "expected a time column first ('time' or Live Link Face 'Timecode'), found " +
                         detail::quoted(first));
  std::vector<std::size_t> cols;
  MotionTrack t;
  t.source = source;
  t.format = llf ? "Live Link Face CSV" : "blendshape CSV";
  std::unordered_set<std::string> seen;  // a header of 100k columns stays linear
  for (std::size_t k = 1; k < header.size(); ++k) {
    std::string name(detail::trim(header[k]));
    if (llf && detail::equals_ci(name, "BlendShapeCount")) continue;
    if (name.empty())
      throw ParseError(Location::at_line(source, 1),
                       "column " + std::to_string(k + 1) + " has no name");
    if (llf) name[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
    if (!seen.insert(name).second)
      throw ParseError(Location::at_line(source, 1), "channel '" + name + "' appears twice");
    t.channels.push_back(name);
    cols.push_back(k);
  }
  double t0 = 0;  // LLF times count from the first frame
  csv.read(t, llf ? options.fps : 0, [&](const auto& f, const Location& where, auto& values) {
    double time;
    if (llf) {
      if (!detail::parse_timecode(f[0], options.fps, time))
        throw ParseError(where,
                         "expected a timecode HH:MM:SS:FF.fff, found " + detail::quoted(f[0]));
      if (t.times.empty()) t0 = time;
      time -= t0;
    } else {
      time = detail::parse_double(f[0], where, "a time in seconds");
    }
    for (std::size_t j = 0; j < cols.size(); ++j) {
      const auto cell = detail::trim(f[cols[j]]);
      values.push_back(
          cell.empty()
              ? std::nan("")
              : detail::parse_double(cell, where, "a number in column '" + t.channels[j] + "'"));
    }
    return time;
  });
  return t;
}

inline MotionTrack read_blendshape_csv(const std::string& path,
                                       const BlendshapeCsvOptions& options = {}) {
  return parse_blendshape_csv(detail::read_file(path), path, options);
}

}  // namespace coart
