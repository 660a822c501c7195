#pragma once
/// \file motion_track.hpp
/// MotionTrack: a take of facial motion as frames x channels with timestamps and channel names.
///
/// Channels are blendshape weights (`jawOpen`), marker coordinates (`<marker>.x`, `.y`, `.z`) or
/// EMA coil coordinates (`ul.x`, `ul.y`). Missing values (a TRC empty cell, an invalid C3D point)
/// are NaN. Times are seconds, strictly increasing. The readers (io/) make them, preparation
/// (prep/) works on them, synthesis makes them (Animation::track).
///
///     values: #frames by #channels;  times: #frames;  channels: #channels names

#include <coart/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

struct MotionTrack {
  std::vector<double> times;          ///< seconds, strictly increasing
  Eigen::MatrixXd values;             ///< #frames by #channels; NaN = missing
  std::vector<std::string> channels;  ///< one name per column
  double rate = 0;                    ///< nominal frames per second
  std::string source;                 ///< the file it came from
  std::string format;                 ///< "BEAT JSON", "MOCHA EST (binary, little-endian)", ...
  /// The unit of each channel ("rad" for FLAME's jaw beside its unitless expression
  /// coefficients), or empty when every channel shares one. Learning weighs channel groups of
  /// different units equally when it chooses the PCA subspace (channel_weights).
  std::vector<std::string> units;
  /// Sensor or marker positions (TRC, C3D, EMA), whose origin differs from one recording to the
  /// next (prep/normalize.hpp centres them per recording); false for blendshape weights and face
  /// parameters, whose 0 is the neutral face in every recording.
  bool per_recording_origin = false;
  /// With per_recording_origin: centre each recording on its rest pose (the mean over its
  /// silences) rather than its mean by default. True for tracked face landmarks, whose
  /// recordings start and end at rest and whose mean depends on what is said.
  bool rest_origin = false;

  /// The description of this track (channels, units, rate, source, format, origin kind) with
  /// no frames: where a function that makes new frames from it starts, so none is forgotten.
  MotionTrack without_frames() const {
    MotionTrack t;
    t.channels = channels;
    t.units = units;
    t.rate = rate;
    t.source = source;
    t.format = format;
    t.per_recording_origin = per_recording_origin;
    t.rest_origin = rest_origin;
    t.values.resize(0, values.cols());
    return t;
  }

  Eigen::Index frames() const { return values.rows(); }
  Eigen::Index channel_count() const { return values.cols(); }
  double duration() const { return times.empty() ? 0 : times.back() - times.front(); }

  /// The column of a channel by exact name, or -1.
  Eigen::Index channel_index(std::string_view name) const {
    for (std::size_t i = 0; i < channels.size(); ++i)
      if (channels[i] == name) return static_cast<Eigen::Index>(i);
    return -1;
  }

  /// Count of NaN values.
  Eigen::Index missing_count() const { return values.array().isNaN().count(); }

  /// The largest magnitude a value may have: beyond it sums of squares (PCA, least squares)
  /// overflow. No capture's pixels, millimetres or weights come near.
  static constexpr double max_value = 1e15;

  /// Throws DimensionError / ParseError when sizes disagree, names repeat, times do not increase,
  /// or a value is infinite or beyond max_value (a missing value is NaN).
  void validate() const {
    if (static_cast<Eigen::Index>(times.size()) != values.rows())
      throw DimensionError(source + ": " + std::to_string(times.size()) + " times for " +
                           std::to_string(values.rows()) + " frames");
    if (static_cast<Eigen::Index>(channels.size()) != values.cols())
      throw DimensionError(source + ": " + std::to_string(channels.size()) + " channel names for " +
                           std::to_string(values.cols()) + " channels");
    std::vector<std::string_view> names(channels.begin(), channels.end());
    std::sort(names.begin(), names.end());
    if (const auto d = std::adjacent_find(names.begin(), names.end()); d != names.end())
      throw ParseError(Location{source}, "channel '" + std::string(*d) + "' appears twice");
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (!std::isfinite(times[i]))
        throw ParseError(Location{source}, "frame " + std::to_string(i) + " has a non-finite time");
      if (i > 0 && !(times[i] > times[i - 1]))
        throw ParseError(Location{source},
                         "frame " + std::to_string(i) + " time " + std::to_string(times[i]) +
                             " s does not come after " + std::to_string(times[i - 1]) + " s");
    }
    for (Eigen::Index c = 0; c < values.cols(); ++c)
      for (Eigen::Index f = 0; f < values.rows(); ++f)
        if (const double v = values(f, c); std::abs(v) > max_value) {
          char m[64];
          std::snprintf(m, sizeof m, "%g is beyond the %g a value may have", v, max_value);
          throw ParseError(Location{source}, "frame " + std::to_string(f) + ", channel '" +
                                                 channels[static_cast<std::size_t>(c)] + "': " + m +
                                                 " (a missing value is NaN)");
        }
  }

  /// The frame rate of timestamps, for files that do not state one: the mean interval, unless
  /// dropped frames make it disagree with the median by more than 1% (then the median).
  static double estimate_rate(const std::vector<double>& t) {
    if (t.size() < 2) return 0;
    std::vector<double> d(t.size() - 1);
    for (std::size_t i = 1; i < t.size(); ++i) d[i - 1] = t[i] - t[i - 1];
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    const double med = d[d.size() / 2];
    const double mean = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    const double step = std::abs(mean - med) <= 0.01 * std::abs(med) ? mean : med;
    if (!(step > 0)) return 0;
    const double r = 1.0 / step;
    const double rounded = std::round(r * 1000.0) / 1000.0;  // 59.99999 -> 60
    return std::abs(rounded - r) < 1e-6 * r ? rounded : r;
  }
};

}  // namespace coart
