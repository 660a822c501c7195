// The bodies of coart/prep/motion_track.hpp (core/precompiled.hpp).
#include <coart/prep/motion_track.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace coart {

COART_FUNCTION_BODY
MotionTrack select_channels(const MotionTrack& track, const std::vector<Eigen::Index>& columns) {
  MotionTrack out = track.without_frames();
  out.channels.clear();
  out.units.clear();
  out.times = track.times;
  out.values.resize(track.frames(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k) {
    out.values.col(static_cast<Eigen::Index>(k)) = track.values.col(columns[k]);
    out.channels.push_back(track.channels[static_cast<std::size_t>(columns[k])]);
    if (track.units.size() == track.channels.size())
      out.units.push_back(track.units[static_cast<std::size_t>(columns[k])]);
  }
  return out;
}

COART_FUNCTION_BODY
MotionTrack select_channels(const MotionTrack& track, std::string_view patterns) {
  return select_channels(track, match_channels(track.channels, patterns));
}

COART_FUNCTION_BODY
Eigen::VectorXd channel_weights(const Eigen::MatrixXd& data,
                                const std::vector<std::string>& units) {
  const Eigen::Index C = data.cols();
  Eigen::VectorXd w = Eigen::VectorXd::Ones(C);
  if (static_cast<Eigen::Index>(units.size()) != C || data.rows() < 2 ||
      std::all_of(units.begin(), units.end(), [&](const std::string& u) { return u == units[0]; }))
    return w;
  const Eigen::RowVectorXd mean = data.colwise().mean();
  const Eigen::VectorXd var = (data.rowwise() - mean).colwise().squaredNorm().transpose() /
                              static_cast<double>(data.rows() - 1);
  std::map<std::string_view, std::pair<double, int>> groups;  // unit -> variance sum, channels
  for (Eigen::Index c = 0; c < C; ++c) {
    auto& g = groups[units[static_cast<std::size_t>(c)]];
    g.first += var[c];
    ++g.second;
  }
  for (const auto& [unit, g] : groups)
    if (!(g.first > 0)) return w;
  for (Eigen::Index c = 0; c < C; ++c) {
    const auto& g = groups[units[static_cast<std::size_t>(c)]];
    w[c] = 1 / std::sqrt(g.first / g.second);
  }
  return w;
}
}  // namespace coart
