#pragma once
/// \file motion_track.hpp
/// Functions on a MotionTrack's channels (the type itself is core/motion_track.hpp, included
/// here): select_channels("jaw*,mouth*,cheekPuff*") picks channels by comma-separated glob
/// patterns (`*`, `?`; case-insensitive), in track order; channel_weights() weighs channel groups
/// of different units equally.
///
///     coart::MotionTrack mouth = coart::select_channels(track, "jaw*,mouth*");

#include <coart/core/error.hpp>
#include <coart/core/motion_track.hpp>
#include <coart/core/precompiled.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

namespace detail {
inline bool glob_match_ci(std::string_view pat, std::string_view s) {
  std::size_t p = 0, i = 0, star = std::string_view::npos, mark = 0;
  auto eq = [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) ==
           std::tolower(static_cast<unsigned char>(b));
  };
  while (i < s.size()) {
    if (p < pat.size() && (pat[p] == '?' || (pat[p] != '*' && eq(pat[p], s[i])))) {
      ++p, ++i;
    } else if (p < pat.size() && pat[p] == '*') {
      star = p++;
      mark = i;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      i = ++mark;
    } else {
      return false;
    }
  }
  while (p < pat.size() && pat[p] == '*') ++p;
  return p == pat.size();
}
}  // namespace detail

/// Indices of the channels matching comma-separated glob patterns, in track order. Throws
/// OptionError naming a pattern that matches nothing.
inline std::vector<Eigen::Index> match_channels(const std::vector<std::string>& channels,
                                                std::string_view patterns) {
  std::vector<std::string> pats;
  std::size_t b = 0;
  while (b <= patterns.size()) {
    auto e = patterns.find(',', b);
    if (e == std::string_view::npos) e = patterns.size();
    std::string_view p = patterns.substr(b, e - b);
    while (!p.empty() && std::isspace(static_cast<unsigned char>(p.front()))) p.remove_prefix(1);
    while (!p.empty() && std::isspace(static_cast<unsigned char>(p.back()))) p.remove_suffix(1);
    if (!p.empty()) pats.emplace_back(p);
    b = e + 1;
  }
  std::vector<Eigen::Index> out;
  std::vector<bool> used(pats.size(), false);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    bool hit = false;
    for (std::size_t k = 0; k < pats.size(); ++k)
      if (detail::glob_match_ci(pats[k], channels[c])) hit = used[k] = true;
    if (hit) out.push_back(static_cast<Eigen::Index>(c));
  }
  for (std::size_t k = 0; k < pats.size(); ++k)
    if (!used[k]) throw OptionError("channel pattern '" + pats[k] + "' matches no channel");
  return out;
}

/// A track with only the given columns.
template <class = void>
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

template <class = void>
MotionTrack select_channels(const MotionTrack& track, std::string_view patterns) {
  return select_channels(track, match_channels(track.channels, patterns));
}

/// Channel weights that give every unit group (MotionTrack::units) the same mean variance per
/// channel in `data` (#frames by #C): 1 / sqrt(the group's mean channel variance). All ones when
/// the channels share one unit (units empty or all equal), or a group does not move.
template <class = void>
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

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_PREP template MotionTrack select_channels<>(const MotionTrack&,
                                                              const std::vector<Eigen::Index>&);
COART_PRECOMPILED_PREP template MotionTrack select_channels<>(const MotionTrack&, std::string_view);
COART_PRECOMPILED_PREP template Eigen::VectorXd channel_weights<>(const Eigen::MatrixXd&,
                                                                  const std::vector<std::string>&);
#endif
}  // namespace coart
