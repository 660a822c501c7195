// The bodies of coart/io/write.hpp (core/precompiled.hpp).
#include <coart/io/write.hpp>

namespace coart {

COART_FUNCTION_BODY
std::string motion_to_csv(const MotionTrack& t) {
  std::string s;
  detail::write_csv(t.channels, t.times, t.values, [&](std::string& chunk) {
    s += chunk;
    chunk.clear();
    return true;
  });
  return s;
}

COART_FUNCTION_BODY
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

COART_FUNCTION_BODY
std::string motion_text(const std::string& path, const MotionTrack& t) {
  std::string ext(path.size() >= 5 ? path.substr(path.size() - 5) : path);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".json")  // a channel name read from a file may not be UTF-8
    return motion_to_json(t).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  if (ext.size() >= 4 && ext.substr(ext.size() - 4) == ".csv") return motion_to_csv(t);
  throw IoError(Location{path}, "unknown output format: use .csv or .json");
}

COART_FUNCTION_BODY
void write_motion(const std::string& path, const MotionTrack& t) {
  write_file_atomically(path, motion_text(path, t));
}
}  // namespace coart
