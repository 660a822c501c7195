#pragma once
/// \file landmarks_csv.hpp
/// Facial landmark tracks in the iBUG-300W 68-point layout -> MotionTrack, from CSV as two
/// trackers write it, columns found by name:
///  - OpenFace 2.0 (`FeatureExtraction`): `frame, face_id, timestamp, confidence, success,
///    ..., x_0..x_67, y_0..y_67, ..., X_0..X_67, Y_0..Y_67, Z_0..Z_67, ...` (names may carry a
///    leading space). Rows with `success` 0 or `confidence` below
///    LandmarkCsvOptions::min_confidence are missing frames (NaN), never zeros. The 2-D points
///    (pixels) by default, the 3-D ones (millimetres, camera space) with `dims = 3` or when the
///    file has only those.
///  - a plain layout (the GRID corpus's tracks): `time` (or `timestamp`) and `x0,y0,...,x67,y67`
///    (optionally `z0..z67`); other columns are ignored. Empty cells are missing values.
///
/// The channels are named by point and region, `<region><index>.<axis>`, index 0-67 as in the
/// iBUG layout: `jaw0..jaw16` (8 = chin), `brow17..brow26`, `nose27..nose35` (30 = tip),
/// `eye36..eye47` (36/39, 42/45 corners), `lip48..lip67` (48/54 corners, 51/57 outer
/// midpoints, 60-67 inner lip, 62/66 inner midpoints); e.g. `lip62.y`. landmark_point_name()
/// gives the name of a point. Only the points the file has are read.
///
/// The points come as the tracker wrote them (image coordinates, head motion included);
/// prep/landmark_normalize.hpp takes the head's motion out, which learning needs.
///
/// Example:
///     auto track = coart::read_landmarks_csv("landmarks/bbaf3s.csv");   // 136 channels
///     auto mouth = coart::select_channels(track, "lip*");

#include <coart/core/motion_track.hpp>
#include <coart/io/csv_frames.hpp>
#include <coart/prep/landmark_normalize.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

struct LandmarkCsvOptions {
  int dims = 0;                 ///< 2 or 3; 0 = 2-D when the file has 2-D points, else 3-D
  double min_confidence = 0.5;  ///< OpenFace rows less confident than this are missing frames
};

namespace detail {
/// The columns of one landmark layout: [point][axis] -> column (or -1), plus time and flags.
struct LandmarkColumns {
  std::array<std::array<int, 3>, landmark_count> at{};
  int time = -1, success = -1, confidence = -1, dims = 0, points = 0;
};

/// Find the point columns of `header` spelled prefix + index (`x_12`, `X_12`, `x12`).
inline LandmarkColumns find_landmark_columns(const std::vector<std::string_view>& header,
                                             const std::array<const char*, 3>& prefix) {
  LandmarkColumns c;
  for (auto& p : c.at) p = {-1, -1, -1};
  for (std::size_t k = 0; k < header.size(); ++k) {
    const std::string_view h = trim(header[k]);
    for (int a = 0; a < 3; ++a) {
      const std::string_view pre = prefix[static_cast<std::size_t>(a)];
      if (pre.empty() || h.size() <= pre.size() || h.substr(0, pre.size()) != pre) continue;
      const std::string_view num = h.substr(pre.size());
      int i = 0;
      bool digits = num.size() <= 2;
      for (char ch : num) digits = digits && ch >= '0' && ch <= '9', i = i * 10 + (ch - '0');
      if (digits && i < landmark_count)
        c.at[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] = static_cast<int>(k);
    }
  }
  bool z = false;
  for (const auto& p : c.at) {
    c.points += p[0] >= 0 && p[1] >= 0;
    z = z || p[2] >= 0;
  }
  c.dims = c.points == 0 ? 0 : z ? 3 : 2;
  return c;
}

/// The landmark layout of a CSV header, or dims = 0 when it is not a landmark file.
inline LandmarkColumns landmark_columns(const std::vector<std::string_view>& header, int dims) {
  const LandmarkColumns two = find_landmark_columns(header, {"x_", "y_", ""}),
                        three = find_landmark_columns(header, {"X_", "Y_", "Z_"}),
                        plain = find_landmark_columns(header, {"x", "y", "z"});
  LandmarkColumns c = plain;
  if (two.points > 0 || three.points > 0) {  // OpenFace
    c = (dims == 3 && three.points > 0) || two.points == 0 ? three : two;
    if (c.dims == 3 && dims == 2) c.dims = 2;
  } else if (dims == 2 && c.dims == 3) {
    c.dims = 2;
  }
  for (std::size_t k = 0; k < header.size(); ++k) {
    const std::string_view h = trim(header[k]);
    if (equals_ci(h, "timestamp") || (c.time < 0 && equals_ci(h, "time")))
      c.time = static_cast<int>(k);
    if (equals_ci(h, "success")) c.success = static_cast<int>(k);
    if (equals_ci(h, "confidence")) c.confidence = static_cast<int>(k);
  }
  return c;
}
}  // namespace detail

/// Whether a CSV header row names landmark columns (x0/y0 or OpenFace's x_0/y_0, X_0/Y_0/Z_0).
inline bool is_landmark_csv_header(std::string_view header_row) {
  return detail::landmark_columns(detail::split(detail::trim(header_row), ",", true), 0).dims > 0;
}

inline MotionTrack parse_landmarks_csv(std::string_view text, const std::string& source,
                                       const LandmarkCsvOptions& options = {}) {
  if (options.dims != 0 && options.dims != 2 && options.dims != 3)
    throw OptionError("landmarks: dims must be 2 or 3, not " + std::to_string(options.dims));
  detail::CsvFrames csv(text, source);
  const auto& header = csv.header();
  const detail::LandmarkColumns c = detail::landmark_columns(header, options.dims);
  if (c.dims == 0)
    throw ParseError(Location::at_line(source, 1),
                     "no landmark columns (x0,y0,... or OpenFace's x_0,y_0,...)");
  if (c.time < 0) throw ParseError(Location::at_line(source, 1), "no 'time' or 'timestamp' column");
  if (options.dims == 3 && c.dims != 3)
    throw ParseError(Location::at_line(source, 1), "3-D landmarks asked for; the file has 2-D");
  MotionTrack t;
  t.source = source;
  t.format = std::string(c.success >= 0 ? "OpenFace" : "landmark") + " CSV (" +
             std::to_string(c.dims) + "-D, iBUG 68 points)";
  t.per_recording_origin = true;
  t.rest_origin = true;
  std::vector<int> cols;
  static constexpr const char* axis[] = {".x", ".y", ".z"};
  for (int i = 0; i < landmark_count; ++i) {
    const auto& p = c.at[static_cast<std::size_t>(i)];
    if (p[0] < 0 || p[1] < 0 || (c.dims == 3 && p[2] < 0)) continue;
    for (int a = 0; a < c.dims; ++a) {
      t.channels.push_back(landmark_point_name(i) + axis[a]);
      cols.push_back(p[static_cast<std::size_t>(a)]);
    }
  }
  csv.read(t, 0, [&](const auto& f, const Location& where, auto& values) {
    auto field = [&](int k) { return detail::trim(f[static_cast<std::size_t>(k)]); };
    const double time = detail::parse_double(field(c.time), where, "a time in seconds");
    bool ok = true;
    if (c.success >= 0) ok = detail::parse_double(field(c.success), where, "success 0 or 1") > 0;
    if (c.confidence >= 0)
      ok = ok && detail::parse_double(field(c.confidence), where, "a confidence") >=
                     options.min_confidence;
    for (std::size_t j = 0; j < cols.size(); ++j) {
      const auto cell = field(cols[j]);
      const std::string_view name = detail::trim(header[static_cast<std::size_t>(cols[j])]);
      values.push_back(!ok || cell.empty() ? std::nan("")
                                           : detail::parse_double(cell, where,
                                                                  "a coordinate in column '" +
                                                                      std::string(name) + "'"));
    }
    return time;
  });
  return t;
}

inline MotionTrack read_landmarks_csv(const std::string& path,
                                      const LandmarkCsvOptions& options = {}) {
  return parse_landmarks_csv(detail::read_file(path), path, options);
}

}  // namespace coart
