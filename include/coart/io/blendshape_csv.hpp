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

#include <coart/prep/motion_track.hpp>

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
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  detail::LineCursor lines(text);
  std::string_view line;
  if (!lines.next(line) || detail::trim(line).empty())
    throw ParseError(Location::at_line(source, 1), "empty file: expected a CSV header row");
  const auto header = detail::split(detail::trim(line), ",", true);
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
  std::vector<double> values;
  while (lines.next(line)) {
    const auto trimmed = detail::trim(line);
    if (trimmed.empty()) continue;
    const Location where = Location::at_line(source, lines.line());
    const auto f = detail::split(trimmed, ",", true);
    if (f.size() != header.size())
      throw ParseError(where, "expected " + std::to_string(header.size()) + " fields, found " +
                                  std::to_string(f.size()));
    double time;
    if (llf) {
      if (!detail::parse_timecode(f[0], options.fps, time))
        throw ParseError(where,
                         "expected a timecode HH:MM:SS:FF.fff, found " + detail::quoted(f[0]));
    } else {
      time = detail::parse_double(f[0], where, "a time in seconds");
    }
    if (!t.times.empty() && !(time > t.times.back()))
      throw ParseError(where, "time " + std::to_string(time) + " does not come after " +
                                  std::to_string(t.times.back()));
    t.times.push_back(time);
    for (std::size_t j = 0; j < cols.size(); ++j) {
      const auto cell = detail::trim(f[cols[j]]);
      values.push_back(
          cell.empty()
              ? std::nan("")
              : detail::parse_double(cell, where, "a number in column '" + t.channels[j] + "'"));
    }
  }
  if (llf && !t.times.empty()) {
    const double t0 = t.times.front();
    for (auto& x : t.times) x -= t0;
  }
  const auto n = static_cast<Eigen::Index>(t.times.size()),
             c = static_cast<Eigen::Index>(t.channels.size());
  t.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values.data(), n, c);
  t.rate = llf ? options.fps : MotionTrack::estimate_rate(t.times);
  t.validate();
  return t;
}

inline MotionTrack read_blendshape_csv(const std::string& path,
                                       const BlendshapeCsvOptions& options = {}) {
  return parse_blendshape_csv(detail::read_file(path), path, options);
}

}  // namespace coart
