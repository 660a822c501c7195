#pragma once
/// \file fill_gaps.hpp
/// Gap filling: runs of missing values (NaN) no longer than `max_gap` seconds are filled by
/// linear interpolation per channel; a longer gap (or one at either end of the take) splits the
/// take. The result is the list of complete pieces, as frame ranges [first, last) of the filled
/// track, so an utterance never learns from invented motion.
///
/// Example:
///     auto filled = coart::fill_gaps(track, 0.1);
///     for (auto [a, b] : filled.pieces) { ... frames a .. b-1 have no NaN ... }

#include <coart/core/motion_track.hpp>
#include <coart/core/precompiled.hpp>

#include <utility>
#include <vector>

namespace coart {

struct FilledTrack {
  MotionTrack track;                                          ///< gaps up to max_gap filled
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pieces;  ///< complete frame ranges [a, b)
  Eigen::Index filled_values = 0;                             ///< how many values were interpolated
};

/// `in` with its gaps up to `max_gap` seconds filled and its complete pieces (the file comment).
COART_FUNCTION FilledTrack fill_gaps(const MotionTrack& in, double max_gap);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/prep/fill_gaps.cpp>
#endif
