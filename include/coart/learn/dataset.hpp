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
#include <coart/prep/fill_gaps.hpp>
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

template <class = void>
Dataset build_dataset(const std::vector<TakeInput>& takes, const DatasetOptions& o = {}) {
  if (takes.empty()) throw OptionError("learn: no input takes");
  Dataset ds;
  std::vector<std::string> units;  // the first take's
  std::vector<MotionTrack> selected;
  std::vector<RecordingFrame> frames;
  for (const auto& take : takes) {
    selected.push_back(o.channels.empty() ? take.motion : select_channels(take.motion, o.channels));
    const MotionTrack& m = selected.back();
    if (ds.channels.empty()) {
      ds.channels = m.channels;
      units = m.units;
    } else if (m.channels != ds.channels) {
      throw DimensionError(take.motion.source +
                           ": its selected channels differ from the first take's");
    }
    frames.push_back(recording_frame(m, take.phones, o.normalize));
  }
  ds.frame = average_frame(frames);
  for (std::size_t k = 0; k < takes.size(); ++k) {
    const TakeInput& take = takes[k];
    const MotionTrack m = normalize(std::move(selected[k]), frames[k], ds.frame);
    const FilledTrack filled = fill_gaps(m, o.max_gap);
    for (auto [a, b] : filled.pieces) {
      DatasetPiece piece;
      std::vector<Eigen::Index> keep;
      for (Eigen::Index f = a; f < b; ++f) {
        const double t = filled.track.times[static_cast<std::size_t>(f)];
        // frames within the range, with a margin for the lag (the sampler uses what it needs)
        if (t >= take.range_start - 0.3 && t <= take.range_end + 0.3) keep.push_back(f);
      }
      if (keep.size() < 2) continue;
      piece.channels.resize(static_cast<Eigen::Index>(keep.size()), m.channel_count());
      for (std::size_t i = 0; i < keep.size(); ++i) {
        piece.channels.row(static_cast<Eigen::Index>(i)) = filled.track.values.row(keep[i]);
        piece.times.push_back(filled.track.times[static_cast<std::size_t>(keep[i])]);
      }
      piece.phones.source = take.phones.source;
      piece.phones.format = take.phones.format;
      for (const auto& ph : take.phones.phones)
        if (ph.start >= take.range_start - 1e-9 && ph.end <= take.range_end + 1e-9)
          piece.phones.phones.push_back(ph);
      ds.pieces.push_back(std::move(piece));
    }
  }
  if (ds.pieces.empty()) throw OptionError("learn: no complete motion inside the given ranges");
  Eigen::Index n = 0;
  for (const auto& p : ds.pieces) n += p.channels.rows();
  Eigen::MatrixXd all(n, static_cast<Eigen::Index>(ds.channels.size()));
  n = 0;
  for (const auto& p : ds.pieces) {
    all.middleRows(n, p.channels.rows()) = p.channels;
    n += p.channels.rows();
  }
  const Eigen::VectorXd w =
      o.balance_units ? channel_weights(all, units) : Eigen::VectorXd::Ones(all.cols());
  ds.pca = (w.array() == 1).all() ? em_pca(all, o.pca) : weighted_pca(all, w, o.pca);
  for (auto& p : ds.pieces) p.coeffs = ds.pca.project(p.channels);
  return ds;
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_LEARN template Dataset build_dataset<>(const std::vector<TakeInput>&,
                                                         const DatasetOptions&);
#endif
}  // namespace coart
