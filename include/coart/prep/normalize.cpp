// The bodies of coart/prep/normalize.hpp (core/precompiled.hpp).
#include <coart/prep/normalize.hpp>

#include <coart/core/error.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace coart {

COART_FUNCTION_BODY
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

COART_FUNCTION_BODY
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

COART_FUNCTION_BODY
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
}  // namespace coart
