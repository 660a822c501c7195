#pragma once
/// \file dataset.hpp
/// From motion + alignment files to Utterances in PCA space: channel selection, an optional time
/// range, gap filling (long gaps split the take), one PCA (EM-PCA) over every frame of every take,
/// and the lag between alignment and motion.
///
/// Lag sign: a positive lag means the motion is late: the motion frame at time t belongs to the
/// alignment at t - lag, so phones are moved by +lag into motion time.
///
/// Example:
///     coart::Dataset ds = coart::build_dataset({{motion, phones}}, {.channels =
///     "jaw*,mouth*,cheekPuff*"}); auto utterances = ds.utterances(0.15);

#include <coart/core/precompiled.hpp>
#include <coart/learn/relations.hpp>
#include <coart/prep/em_pca.hpp>
#include <coart/prep/motion_track.hpp>
#include <coart/prep/normalize.hpp>

#include <limits>
#include <string>
#include <vector>

namespace coart {

/// The ARKit mouth channels: the default selection for blendshape data.
inline constexpr const char* arkit_mouth_channels = "jaw*,mouth*,cheekPuff*";
/// FLAME face parameters (BEAT2 .npz): every expression coefficient and the jaw rotation.
inline constexpr const char* flame_channels = "expr*,jaw.*";

/// The mouth points of 68-point face landmarks (io/landmarks_csv.hpp): outer and inner lip.
inline constexpr const char* landmark_mouth_channels = "lip*";

/// The default selection for a track: the mouth points of face landmarks; FLAME's when it has
/// `jaw.x` and `expr*` channels and no ARKit mouth channel; else the ARKit mouth channels.
inline std::string default_channels(const MotionTrack& t) {
  if (t.channel_index("lip48.x") >= 0) return landmark_mouth_channels;
  bool arkit = false, expr = false;
  for (const auto& c : t.channels) {
    arkit = arkit || detail::glob_match_ci("mouth*", c) || c == "jawOpen";
    expr = expr || detail::glob_match_ci("expr*", c);
  }
  return !arkit && expr && t.channel_index("jaw.x") >= 0 ? flame_channels : arkit_mouth_channels;
}

struct TakeInput {
  MotionTrack motion;
  PhoneSequence phones;
  double range_start = -std::numeric_limits<double>::infinity();  ///< alignment time, s
  double range_end = std::numeric_limits<double>::infinity();
};

struct DatasetOptions {
  std::string channels = arkit_mouth_channels;  ///< glob patterns; empty = all channels
  double max_gap = 0.1;                         ///< s of missing data filled by interpolation
  PcaOptions pca{};
  /// Choose the PCA subspace with every unit group (MotionTrack::units, e.g. FLAME's jaw
  /// radians and expression coefficients) weighted to the same mean variance (weighted_pca);
  /// false: on the raw channels. No effect when the channels share one unit.
  bool balance_units = true;
  /// Per-recording normalization (prep/normalize.hpp): automatic centres marker and EMA
  /// recordings on their own mean and leaves blendshape weights and face parameters alone.
  NormalizeOptions normalize{};
};

/// One complete piece of a take: its frames in PCA space and its phones (alignment time).
struct DatasetPiece {
  Eigen::MatrixXd channels;   ///< #frames by #C, the selected channels
  Eigen::MatrixXd coeffs;     ///< #frames by K
  std::vector<double> times;  ///< #frames
  PhoneSequence phones;       ///< the take's phones within the range, alignment time
};

struct Dataset {
  std::vector<DatasetPiece> pieces;
  std::vector<std::string> channels;
  Pca pca;
  /// Where the takes were moved to: the average of their own frames (empty: not normalized).
  RecordingFrame frame;

  /// Utterances with phones moved by +lag into motion time (phones outside a piece are dropped
  /// by the sampler).
  std::vector<Utterance> utterances(double lag) const {
    std::vector<Utterance> us;
    for (const auto& p : pieces) {
      Utterance u;
      u.coeffs = p.coeffs;
      u.times = p.times;
      u.phones = p.phones;
      for (auto& ph : u.phones.phones) ph.start += lag, ph.end += lag;
      us.push_back(std::move(u));
    }
    return us;
  }
  Eigen::Index frames() const {
    Eigen::Index n = 0;
    for (const auto& p : pieces) n += p.coeffs.rows();
    return n;
  }
};

/// The dataset of `takes` (the file comment): OptionError for no takes or no complete motion
/// inside the ranges, DimensionError when a take's selected channels differ from the first's.
COART_FUNCTION Dataset build_dataset(const std::vector<TakeInput>& takes,
                                     const DatasetOptions& o = {});
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/dataset.cpp>
#endif
