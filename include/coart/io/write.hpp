#pragma once
/// \file write.hpp
/// Writers: motion tracks and curves to CSV and JSON, and write_file_atomically(), which every
/// coart output goes through: the bytes go to a temporary file beside the target, which is
/// renamed over the target only when complete, so a failure never leaves a partial file.
///
/// CSV: a header `time,<channel>,...` then one row per frame (the same layout
/// read_blendshape_csv reads back). JSON: `{"rate": r, "channels": [...], "times": [...],
/// "frames": [[...], ...]}`. Missing values (NaN) are written as empty CSV cells and JSON null.

#include <coart/core/error.hpp>
#include <coart/prep/motion_track.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

namespace coart {

/// Write `bytes` to `path` through a temporary file and a rename. Throws IoError naming the file.
inline void write_file_atomically(const std::string& path, std::string_view bytes) {
  std::random_device rd;
  const std::string tmp = path + ".tmp" + std::to_string(rd() % 1000000);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(Location{path}, "cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw IoError(Location{path}, "write failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError(Location{path}, "cannot rename the finished temporary file onto it");
  }
}

namespace detail {
inline void append_number(std::string& s, double v) {
  if (!std::isfinite(v)) return;  // empty cell
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}
}  // namespace detail

/// A track as CSV text.
template <class = void>
std::string motion_to_csv(const MotionTrack& t) {
  std::string s = "time";
  for (const auto& c : t.channels) s += "," + c;
  s += "\n";
  for (Eigen::Index i = 0; i < t.frames(); ++i) {
    detail::append_number(s, t.times[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < t.channel_count(); ++j) {
      s += ',';
      detail::append_number(s, t.values(i, j));
    }
    s += '\n';
  }
  return s;
}

/// A track as JSON.
template <class = void>
nlohmann::json motion_to_json(const MotionTrack& t) {
  nlohmann::json frames = nlohmann::json::array();
  for (Eigen::Index i = 0; i < t.frames(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < t.channel_count(); ++j) {
      const double v = t.values(i, j);
      row.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
    }
    frames.push_back(std::move(row));
  }
  return {{"rate", t.rate},
          {"channels", t.channels},
          {"times", t.times},
          {"frames", std::move(frames)}};
}

/// Write a track as CSV or JSON, chosen by the extension (.csv, .json); atomically.
template <class = void>
void write_motion(const std::string& path, const MotionTrack& t) {
  std::string ext(path.size() >= 5 ? path.substr(path.size() - 5) : path);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".json")
    write_file_atomically(path, motion_to_json(t).dump() + "\n");
  else if (ext.size() >= 4 && ext.substr(ext.size() - 4) == ".csv")
    write_file_atomically(path, motion_to_csv(t));
  else
    throw IoError(Location{path}, "unknown output format: use .csv or .json");
}

}  // namespace coart
