#pragma once
/// \file write.hpp
/// Writers: motion tracks and curves to CSV and JSON, written atomically through OutputSet /
/// write_file_atomically() (core/output_set.hpp, included).
///
/// CSV: a header `time,<channel>,...` then one row per frame (the same layout
/// read_blendshape_csv reads back). JSON: `{"rate": r, "channels": [...], "times": [...],
/// "frames": [[...], ...]}`. Missing values (NaN) are written as empty CSV cells and JSON null.

#include <coart/core/error.hpp>
#include <coart/core/motion_track.hpp>
#include <coart/core/output_set.hpp>
#include <coart/core/precompiled.hpp>

#include <nlohmann/json.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace coart {

namespace detail {
inline void append_number(std::string& s, double v) {
  if (!std::isfinite(v)) return;  // empty cell
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

/// CSV rows (time + channels) appended to a chunk that `flush(chunk)` takes whenever it holds
/// about 1 MB, and at the end; stops with false when flush does.
template <class Flush>
bool write_csv(const std::vector<std::string>& channels, const std::vector<double>& times,
               const Eigen::MatrixXd& values, Flush&& flush) {
  std::string s = "time";
  for (const auto& c : channels) s += "," + c;
  s += "\n";
  for (Eigen::Index i = 0; i < values.rows(); ++i) {
    append_number(s, times[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < values.cols(); ++j) {
      s += ',';
      append_number(s, values(i, j));
    }
    s += '\n';
    if (s.size() >= (1u << 20) && !flush(s)) return false;
  }
  return flush(s);
}
}  // namespace detail

/// A track as CSV text.
COART_FUNCTION std::string motion_to_csv(const MotionTrack& t);

/// The CSV of motion_to_csv() written to `f` a piece at a time (what OutputSet::add_written
/// takes): memory stays small however long the track. False when a write failed.
inline bool write_motion_csv(std::FILE* f, const std::vector<std::string>& channels,
                             const std::vector<double>& times, const Eigen::MatrixXd& values) {
  return detail::write_csv(channels, times, values, [&](std::string& chunk) {
    const bool ok = std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size();
    chunk.clear();
    return ok;
  });
}

/// A track as JSON.
COART_FUNCTION nlohmann::json motion_to_json(const MotionTrack& t);

/// A track as CSV or JSON text, chosen by the extension of `path` (.csv, .json).
COART_FUNCTION std::string motion_text(const std::string& path, const MotionTrack& t);

/// Write a track as CSV or JSON, chosen by the extension (.csv, .json); atomically.
COART_FUNCTION void write_motion(const std::string& path, const MotionTrack& t);

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/write.cpp>
#endif
