#pragma once
/// \file normalize.hpp
/// Per-recording normalization. Marker and EMA recordings (TRC, C3D, MOCHA EST) do not share an
/// origin: sensors sit a few millimetres elsewhere and the head rests elsewhere from one session
/// to the next, so a model learned on one recording would score the offset, not the speech, on
/// another. Each recording is centred on its own mean (or its rest pose: the mean over its
/// silence) and, optionally, scaled per channel to its own standard deviation, then put in the
/// frame of the training recordings (their average centre and scale), where the model lives:
///
///     x' = (x - centre_r) / scale_r * scale + centre        per channel, recording r
///
/// Blendshape weights and FLAME parameters share an origin (0 = the neutral face) and are left
/// as they are by default (Centre::automatic: mean for MotionTrack::per_recording_origin tracks,
/// rest for those with MotionTrack::rest_origin: tracked face landmarks).
///
///     coart::RecordingFrame f = coart::recording_frame(track, phones, {coart::Centre::mean});
///     coart::MotionTrack moved = coart::normalize(track, f, model_frame);

#include <coart/core/error.hpp>
#include <coart/core/motion_track.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/core/recording_frame.hpp>
#include <coart/phone/alignment.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace coart {

struct NormalizeOptions {
  Centre centre = Centre::automatic;
  bool scale = false;  ///< also divide each channel by the recording's standard deviation
};

/// The frame of a recording: its mean over every complete frame (Centre::mean), or over the
/// frames inside its silences (Centre::rest; the mean when it has none). `phones` are in the
/// track's time (only Centre::rest reads them). Throws NumericError when a channel has no
/// value, OptionError when scaling a channel that does not move.
template <class = void>
RecordingFrame recording_frame(const MotionTrack& t, const PhoneSequence& phones,
                               const NormalizeOptions& o) {
  RecordingFrame f;
  f.centre = o.centre != Centre::automatic ? o.centre
             : !t.per_recording_origin     ? Centre::none
             : t.rest_origin               ? Centre::rest
                                           : Centre::mean;
  if (f.centre == Centre::none) return f;
  const Eigen::Index C = t.channel_count();
  // per channel: the count, sum and sum of squares of the finite values of the frames `keep` takes
  struct Sums {
    Eigen::ArrayXd n, sum, sq;
  };
  auto sums = [&](auto&& keep) {
    Sums s{Eigen::ArrayXd::Zero(C), Eigen::ArrayXd::Zero(C), Eigen::ArrayXd::Zero(C)};
    for (Eigen::Index r = 0; r < t.frames(); ++r) {
      if (!keep(t.times[static_cast<std::size_t>(r)])) continue;
      for (Eigen::Index c = 0; c < C; ++c)
        if (const double v = t.values(r, c); std::isfinite(v))
          ++s.n[c], s.sum[c] += v, s.sq[c] += v * v;
    }
    return s;
  };
  const Sums all = sums([](double) { return true; });
  for (Eigen::Index c = 0; c < C; ++c)
    if (all.n[c] < 1)
      throw NumericError(t.source + ": channel '" + t.channels[static_cast<std::size_t>(c)] +
                         "' has no value to normalize by");
  f.offset = (all.sum / all.n).matrix();
  if (f.centre == Centre::rest) {
    // frame times and phones both increase: one walk over the two
    const auto& ph = phones.phones;
    std::size_t k = 0;
    double last = -std::numeric_limits<double>::infinity();
    const Sums rest = sums([&](double time) {
      if (time < last) k = 0;  // out of order: start again
      last = time;
      while (k < ph.size() && ph[k].end <= time) ++k;
      for (auto j = k; j < ph.size() && ph[j].start <= time; ++j)
        if (ph[j].id == 0 && time < ph[j].end) return true;
      return false;
    });
    if ((rest.n >= 2).all())
      f.offset = (rest.sum / rest.n).matrix();
    else
      f.centre = Centre::mean;  // no rest to speak of
  }
  f.scale = Eigen::VectorXd::Ones(C);
  if (o.scale) {  // the spread of the whole recording, whatever the centre
    const Eigen::ArrayXd var = (all.sq / all.n - (all.sum / all.n).square()).max(0.0);
    for (Eigen::Index c = 0; c < C; ++c) {
      if (!(var[c] > 1e-24))
        throw OptionError(t.source + ": channel '" + t.channels[static_cast<std::size_t>(c)] +
                          "' does not move: it cannot be scaled (normalize without scaling)");
      f.scale[c] = std::sqrt(var[c]);
    }
  }
  return f;
}

/// The average of the training recordings' frames: where a model learned on them lives.
template <class = void>
RecordingFrame average_frame(const std::vector<RecordingFrame>& frames) {
  RecordingFrame a;
  if (frames.empty() || frames.front().empty()) return a;
  a.centre = frames.front().centre;
  a.offset = Eigen::VectorXd::Zero(frames.front().offset.size());
  a.scale = a.offset;
  for (const auto& f : frames) {
    if (f.offset.size() != a.offset.size())
      throw DimensionError("normalization: recordings with different channel counts");
    a.offset += f.offset;
    a.scale += f.scale;
  }
  a.offset /= static_cast<double>(frames.size());
  a.scale /= static_cast<double>(frames.size());
  return a;
}

/// The track moved from its own frame `from` into `to`: (x - from.offset) / from.scale *
/// to.scale + to.offset per channel. An empty `from` or `to` returns the track unchanged.
template <class = void>
MotionTrack normalize(MotionTrack t, const RecordingFrame& from, const RecordingFrame& to) {
  if (from.empty() || to.empty()) return t;
  if (from.offset.size() != t.channel_count() || to.offset.size() != t.channel_count())
    throw DimensionError(t.source + ": normalization for " + std::to_string(to.offset.size()) +
                         " channels, the track has " + std::to_string(t.channel_count()));
  const Eigen::ArrayXd a = to.scale.array() / from.scale.array();
  const Eigen::ArrayXd b = to.offset.array() - from.offset.array() * a;
  for (Eigen::Index r = 0; r < t.frames(); ++r)
    t.values.row(r) = (t.values.row(r).array() * a.transpose() + b.transpose()).matrix();
  return t;
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_PREP template RecordingFrame recording_frame<>(const MotionTrack&,
                                                                 const PhoneSequence&,
                                                                 const NormalizeOptions&);
COART_PRECOMPILED_PREP template RecordingFrame average_frame<>(const std::vector<RecordingFrame>&);
COART_PRECOMPILED_PREP template MotionTrack normalize<>(MotionTrack, const RecordingFrame&,
                                                        const RecordingFrame&);
#endif
}  // namespace coart
