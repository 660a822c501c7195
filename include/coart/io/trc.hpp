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

inline MotionTrack parse_trc(std::string_view text, const std::string& source) {
  detail::LineCursor lines(text);
  std::string_view line;
  auto need = [&](const char* what) {
    if (!lines.next(line))
      throw ParseError(Location::at_line(source, lines.line() + 1),
                       std::string("file ends before ") + what);
  };
  need("the PathFileType line");
  if (!detail::starts_with_ci(detail::trim(line), "PathFileType"))
    throw ParseError(Location::at_line(source, 1),
                     "expected 'PathFileType', found " + detail::quoted(detail::trim(line)));
  need("the DataRate header line");
  const auto keys = detail::split(detail::trim(line), "\t", false);
  need("the DataRate values line");
  const std::size_t values_line = lines.line();
  const auto vals = detail::split(detail::trim(line), "\t", false);
  auto field = [&](std::string_view key) -> std::string_view {
    for (std::size_t k = 0; k < keys.size() && k < vals.size(); ++k)
      if (detail::equals_ci(detail::trim(keys[k]), key)) return detail::trim(vals[k]);
    throw ParseError(Location::at_line(source, values_line),
                     "no " + std::string(key) + " in the header");
  };
  const Location at_values = Location::at_line(source, values_line);
  const double rate = detail::parse_double(field("DataRate"), at_values, "DataRate");
  if (!(rate > 0))
    throw ParseError(at_values, "DataRate must be positive, not " + format_number(rate));
  const std::size_t max_rows = text.size() / 2 + 1;  // a frame needs at least a few bytes
  const auto frames = detail::parse_count(field("NumFrames"), at_values, "NumFrames", max_rows);
  const auto markers =
      detail::parse_count(field("NumMarkers"), at_values, "NumMarkers", text.size() / 2 + 1);
  need("the marker-name line");
  const std::size_t names_line = lines.line();
  const auto name_fields = detail::split(line, "\t", true);
  std::vector<std::string> names;
  for (std::size_t k = 2; k < name_fields.size(); ++k)
    if (!detail::trim(name_fields[k]).empty()) names.emplace_back(detail::trim(name_fields[k]));
  if (names.size() != markers)
    throw ParseError(Location::at_line(source, names_line),
                     "NumMarkers says " + std::to_string(markers) + ", the name line has " +
                         std::to_string(names.size()) + " markers");
  need("the X1 Y1 Z1 line");

  MotionTrack t;
  t.source = source;
  t.format = "TRC";
  t.per_recording_origin = true;
  t.rate = rate;
  for (const auto& n : names)
    for (const char* axis : {".x", ".y", ".z"}) t.channels.push_back(n + axis);
  const std::size_t width = 2 + 3 * markers;
  std::vector<double> values;
  while (lines.next(line)) {
    if (detail::trim(line).empty()) continue;
    const Location where = Location::at_line(source, lines.line());
    auto f = detail::split(line, "\t", true);
    while (f.size() > width && detail::trim(f.back()).empty()) f.pop_back();
    if (f.size() > width || f.size() < 2)
      throw ParseError(where, "expected " + std::to_string(width) +
                                  " tab-separated fields, found " + std::to_string(f.size()));
    if (t.times.size() >= frames)
      throw ParseError(where, "more data rows than NumFrames (" + std::to_string(frames) + ")");
    const double time = detail::parse_double(f[1], where, "a time");
    if (!t.times.empty() && !(time > t.times.back()))
      throw ParseError(where, "time " + std::to_string(time) + " does not come after " +
                                  std::to_string(t.times.back()));
    t.times.push_back(time);
    for (std::size_t k = 2; k < width; ++k) {
      const auto cell = k < f.size() ? detail::trim(f[k]) : std::string_view();
      values.push_back(cell.empty() ? std::nan("")
                                    : detail::parse_double(cell, where, "a coordinate"));
    }
  }
  if (t.times.size() != frames)
    throw ParseError(Location::at_line(source, lines.line()),
                     "NumFrames says " + std::to_string(frames) + ", the file has " +
                         std::to_string(t.times.size()) + " data rows");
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
