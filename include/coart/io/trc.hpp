#pragma once
/// \file trc.hpp
/// TRC (the OpenSim / Motion Analysis marker text format) -> MotionTrack with channels
/// `<marker>.x`, `<marker>.y`, `<marker>.z`. Empty cells are missing markers (NaN).
///
///     PathFileType  4  (X/Y/Z)  take.trc
///     DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame
///     OrigNumFrames 120  120  2  3  mm  120  1  2 Frame#  Time  Nose  <tab><tab>  ULip ...
///             X1  Y1  Z1  X2 ...
///     1  0.000  x y z ...
///
/// The data rows must agree with NumFrames and NumMarkers (a header claiming more than the file
/// holds is an error, found before anything is allocated for it).

#include <coart/core/motion_track.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <string>
#include <vector>

namespace coart {

namespace detail {
// the next line into `line`, or an error: the file ends before `what`
inline void trc_need(LineCursor& lines, std::string_view& line, const std::string& source,
                     const char* what) {
  if (!lines.next(line))
    throw ParseError(Location::at_line(source, lines.line() + 1),
                     std::string("file ends before ") + what);
}

/// The header of a TRC file, its lines up to and including the X1 Y1 Z1 line.
struct TrcHeader {
  double rate = 0;
  std::uint64_t frames = 0, markers = 0;
  std::vector<std::string> names;
};

inline TrcHeader read_trc_header(LineCursor& lines, std::string_view text,
                                 const std::string& source) {
  std::string_view line;
  trc_need(lines, line, source, "the PathFileType line");
  if (!starts_with_ci(trim(line), "PathFileType"))
    throw ParseError(Location::at_line(source, 1),
                     "expected 'PathFileType', found " + quoted(trim(line)));
  trc_need(lines, line, source, "the DataRate header line");
  const auto keys = split(trim(line), "\t", false);
  trc_need(lines, line, source, "the DataRate values line");
  const std::size_t values_line = lines.line();
  const auto vals = split(trim(line), "\t", false);
  auto field = [&](std::string_view key) -> std::string_view {
    for (std::size_t k = 0; k < keys.size() && k < vals.size(); ++k)
      if (equals_ci(trim(keys[k]), key)) return trim(vals[k]);
    throw ParseError(Location::at_line(source, values_line),
                     "no " + std::string(key) + " in the header");
  };
  const Location at_values = Location::at_line(source, values_line);
  TrcHeader h;
  h.rate = parse_double(field("DataRate"), at_values, "DataRate");
  if (!(h.rate > 0))
    throw ParseError(at_values, "DataRate must be positive, not " + format_number(h.rate));
  const std::size_t max_rows = text.size() / 2 + 1;  // a frame needs at least a few bytes
  h.frames = parse_count(field("NumFrames"), at_values, "NumFrames", max_rows);
  h.markers = parse_count(field("NumMarkers"), at_values, "NumMarkers", text.size() / 2 + 1);
  trc_need(lines, line, source, "the marker-name line");
  const std::size_t names_line = lines.line();
  const auto name_fields = split(line, "\t", true);
  for (std::size_t k = 2; k < name_fields.size(); ++k)
    if (!trim(name_fields[k]).empty()) h.names.emplace_back(trim(name_fields[k]));
  if (h.names.size() != h.markers)
    throw ParseError(Location::at_line(source, names_line),
                     "NumMarkers says " + std::to_string(h.markers) + ", the name line has " +
                         std::to_string(h.names.size()) + " markers");
  trc_need(lines, line, source, "the X1 Y1 Z1 line");
  return h;
}

// the data rows: their times into t.times, their `width` - 2 coordinates into values
inline void read_trc_rows(LineCursor& lines, const std::string& source, std::uint64_t frames,
                          std::size_t width, MotionTrack& t, std::vector<double>& values) {
  std::string_view line;
  while (lines.next(line)) {
    if (trim(line).empty()) continue;
    const Location where = Location::at_line(source, lines.line());
    auto f = split(line, "\t", true);
    while (f.size() > width && trim(f.back()).empty()) f.pop_back();
    if (f.size() > width || f.size() < 2)
      throw ParseError(where, "expected " + std::to_string(width) +
                                  " tab-separated fields, found " + std::to_string(f.size()));
    if (t.times.size() >= frames)
      throw ParseError(where, "more data rows than NumFrames (" + std::to_string(frames) + ")");
    const double time = parse_double(f[1], where, "a time");
    if (!t.times.empty() && !(time > t.times.back()))
      throw ParseError(where, "time " + std::to_string(time) + " does not come after " +
                                  std::to_string(t.times.back()));
    t.times.push_back(time);
    for (std::size_t k = 2; k < width; ++k) {
      const auto cell = k < f.size() ? trim(f[k]) : std::string_view();
      values.push_back(cell.empty() ? std::nan("") : parse_double(cell, where, "a coordinate"));
    }
  }
  if (t.times.size() != frames)
    throw ParseError(Location::at_line(source, lines.line()),
                     "NumFrames says " + std::to_string(frames) + ", the file has " +
                         std::to_string(t.times.size()) + " data rows");
}
}  // namespace detail

inline MotionTrack parse_trc(std::string_view text, const std::string& source) {
  detail::LineCursor lines(text);
  const detail::TrcHeader h = detail::read_trc_header(lines, text, source);
  MotionTrack t;
  t.source = source;
  t.format = "TRC";
  t.per_recording_origin = true;
  t.rate = h.rate;
  for (const auto& n : h.names)
    for (const char* axis : {".x", ".y", ".z"}) t.channels.push_back(n + axis);
  const std::size_t width = 2 + 3 * h.markers;
  std::vector<double> values;
  detail::read_trc_rows(lines, source, h.frames, width, t, values);
  t.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values.data(), static_cast<Eigen::Index>(t.times.size()),
          static_cast<Eigen::Index>(t.channels.size()));
  t.validate();
  return t;
}

inline MotionTrack read_trc(const std::string& path) {
  return parse_trc(detail::read_file(path), path);
}

}  // namespace coart
