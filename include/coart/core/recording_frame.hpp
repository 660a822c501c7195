#pragma once
/// \file recording_frame.hpp
/// RecordingFrame: where one recording sits (per channel, its centre and scale), and Centre, how
/// a recording is centred. A model keeps the frame of its training recordings (Model::info.frame);
/// prep/normalize.hpp computes frames and moves tracks between them.
///
///     offset: #C;  scale: #C  (both empty: not normalized)

#include <coart/core/error.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <string_view>

namespace coart {

/// The values are the model file's (version 6).
enum class Centre : std::uint8_t { automatic = 0, none = 1, mean = 2, rest = 3 };

inline std::string_view centre_name(Centre c) {
  switch (c) {
    case Centre::automatic: return "auto";
    case Centre::none: return "none";
    case Centre::mean: return "mean";
    case Centre::rest: return "rest";
  }
  return "?";
}

/// "auto", "none", "mean" or "rest"; throws OptionError otherwise.
inline Centre parse_centre(std::string_view s) {
  for (Centre c : {Centre::automatic, Centre::none, Centre::mean, Centre::rest})
    if (s == centre_name(c)) return c;
  throw OptionError("normalization: expected auto, none, mean or rest, not '" + std::string(s) +
                    "'");
}

/// Where one recording sits: per channel, its centre and scale (ones without scaling). An
/// empty frame (Centre::none) leaves values alone.
struct RecordingFrame {
  Centre centre = Centre::none;
  Eigen::VectorXd offset;  ///< #C, or empty for none
  Eigen::VectorXd scale;   ///< #C, or empty for none

  bool empty() const { return offset.size() == 0; }
};

}  // namespace coart
