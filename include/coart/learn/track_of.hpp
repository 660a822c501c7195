#pragma once
/// \file track_of.hpp
/// track_of(frames, times): a user's frames of any key-shape type K as the MotionTrack that
/// learning takes (learn/dataset.hpp's TakeInput), one channel per coefficient of K.
///
/// K is any KeyShape (core/concepts.hpp): a Hana-adapted struct of ARKit weights, Eigen vectors,
/// std::array, #V by 3 vertex matrices. The channels are named by K when it names its
/// coefficients (channel_names()), else by TrackOfOptions::channels, else `c0`, `c1`, ...
///
///     struct Mouth { BOOST_HANA_DEFINE_STRUCT(Mouth, (float, jawOpen), (float, mouthClose)); };
///     std::vector<Mouth> frames = ...;   // one per capture frame
///     std::vector<double> times = ...;   // seconds, increasing
///     coart::TakeInput take{coart::track_of<Mouth>(frames, times), phones};
///     auto ds = coart::build_dataset({take}, {.channels = ""});   // every channel
///
/// An animation (synth/synthesize.hpp) goes the same way: track_of(animation).

#include <coart/core/concepts.hpp>
#include <coart/core/error.hpp>
#include <coart/core/motion_track.hpp>
#include <coart/core/text.hpp>
#include <coart/synth/synthesize.hpp>

#include <Eigen/Core>

#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace coart {

/// What a track made by track_of() says about its frames beside their values.
struct TrackOfOptions {
  /// The channel names when K does not name its coefficients (#C); empty: `c0`, `c1`, ... Must
  /// be empty or agree with K's names when K has them.
  std::vector<std::string> channels{};
  /// Nominal frames per second; 0: from the times ((#frames - 1) / their span).
  double rate = 0;
  std::string source = "frames";      ///< where the frames came from, for messages
  std::string format = "key shapes";  ///< MotionTrack::format
  std::vector<std::string> units{};   ///< MotionTrack::units (empty: one unit)
  bool per_recording_origin = false;  ///< MotionTrack::per_recording_origin (markers)
  bool rest_origin = false;           ///< MotionTrack::rest_origin (landmarks)
};

/// The frames (#frames key shapes of one size) at `times` (#frames seconds, strictly
/// increasing, finite) as a MotionTrack: row f holds frame f's coefficients (in double), one
/// channel each. Throws DimensionError when the counts or the frames' sizes disagree, and
/// OptionError for times out of order or channel names that do not fit, naming the frame.
template <KeyShape K>
MotionTrack track_of(std::span<const K> frames, std::span<const double> times,
                     const TrackOfOptions& o = {}) {
  using T = KeyShapeTraits<K>;
  const std::string& where = o.source;
  if (frames.size() != times.size())
    throw DimensionError(where + ": " + std::to_string(frames.size()) + " frames at " +
                         std::to_string(times.size()) + " times");
  for (std::size_t f = 0; f < times.size(); ++f) {
    if (!std::isfinite(times[f]))
      throw OptionError(where + ": frame " + std::to_string(f) + ": the time is not finite");
    if (f > 0 && !(times[f] > times[f - 1]))
      throw OptionError(where + ": frame " + std::to_string(f) + " at " + format_number(times[f]) +
                        " s is not after frame " + std::to_string(f - 1) + " at " +
                        format_number(times[f - 1]) + " s");
  }
  const Eigen::Index n = frames.empty() ? static_cast<Eigen::Index>(o.channels.size())
                                        : coefficient_count(frames.front());
  MotionTrack t;
  const auto names = channel_names<K>();
  if (!names.empty()) {
    t.channels.assign(names.begin(), names.end());
    if (!o.channels.empty() && o.channels != t.channels)
      throw OptionError(where + ": channel names given for a key-shape type that names its own");
  } else if (!o.channels.empty()) {
    t.channels = o.channels;
  } else {
    for (Eigen::Index c = 0; c < n; ++c) t.channels.push_back("c" + std::to_string(c));
  }
  if (static_cast<Eigen::Index>(t.channels.size()) != n)
    throw DimensionError(where + ": " + std::to_string(t.channels.size()) +
                         " channel names for frames of " + std::to_string(n) + " coefficients");
  t.values.resize(static_cast<Eigen::Index>(frames.size()), n);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto v = T::coeffs(frames[f]);
    if (v.size() != n)
      throw DimensionError(where + ": frame " + std::to_string(f) + " has " +
                           std::to_string(v.size()) + " coefficients, frame 0 " +
                           std::to_string(n));
    t.values.row(static_cast<Eigen::Index>(f)) = v.template cast<double>().transpose();
  }
  t.times.assign(times.begin(), times.end());
  t.rate = o.rate > 0 ? o.rate
           : times.size() > 1
               ? static_cast<double>(times.size() - 1) / (times.back() - times.front())
               : 0.0;
  t.source = o.source;
  t.format = o.format;
  t.units = o.units;
  t.per_recording_origin = o.per_recording_origin;
  t.rest_origin = o.rest_origin;
  return t;
}

/// The same with the frames at `rate` frames per second from `start` seconds.
template <KeyShape K>
MotionTrack track_of(std::span<const K> frames, double rate, double start = 0,
                     TrackOfOptions o = {}) {
  if (!(rate > 0) || !std::isfinite(rate) || !std::isfinite(start))
    throw OptionError(o.source + ": the frame rate must be > 0 and the start finite");
  std::vector<double> times;
  times.reserve(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f)
    times.push_back(start + static_cast<double>(f) / rate);
  o.rate = rate;
  return track_of<K>(frames, std::span<const double>(times), o);
}

/// A synthesized animation (synthesize(): frames of K, or the channel Animation) as a track over
/// its channels, e.g. to learn from it or to compare it with a capture.
template <KeyShape K>
MotionTrack track_of(const AnimationOf<K>& a, std::string source = "coart synth") {
  if constexpr (KeyStorage<K>::rows) {
    return a.track(std::move(source));
  } else {
    TrackOfOptions o;
    if (channel_names<K>().empty()) o.channels = a.channels;
    o.rate = a.fps;
    o.source = std::move(source);
    o.format = "coart animation";
    return track_of<K>(std::span<const K>(a.frames), std::span<const double>(a.times), o);
  }
}

}  // namespace coart
