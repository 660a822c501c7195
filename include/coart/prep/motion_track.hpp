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

#include <cctype>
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
COART_FUNCTION MotionTrack select_channels(const MotionTrack& track,
                                           const std::vector<Eigen::Index>& columns);

/// A track with only the channels matching comma-separated glob patterns (match_channels).
COART_FUNCTION MotionTrack select_channels(const MotionTrack& track, std::string_view patterns);

/// Channel weights that give every unit group (MotionTrack::units) the same mean variance per
/// channel in `data` (#frames by #C): 1 / sqrt(the group's mean channel variance). All ones when
/// the channels share one unit (units empty or all equal), or a group does not move.
COART_FUNCTION Eigen::VectorXd channel_weights(const Eigen::MatrixXd& data,
                                               const std::vector<std::string>& units);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/prep/motion_track.cpp>
#endif
