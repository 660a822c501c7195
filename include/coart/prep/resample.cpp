// The bodies of coart/prep/resample.hpp (core/precompiled.hpp).
#include <coart/prep/resample.hpp>

#include <cmath>

namespace coart {

COART_FUNCTION_BODY
MotionTrack resample(const MotionTrack& in, double rate) {
  if (!(rate > 0) || !std::isfinite(rate)) throw OptionError("resample: the rate must be positive");
  MotionTrack out = in.without_frames();
  out.rate = rate;
  if (in.frames() == 0) {
    out.values.resize(0, in.channel_count());
    return out;
  }
  const double t0 = in.times.front(), t1 = in.times.back();
  const auto n = static_cast<Eigen::Index>(std::floor((t1 - t0) * rate + 1e-9)) + 1;
  out.times.resize(static_cast<std::size_t>(n));
  out.values.resize(n, in.channel_count());
  std::size_t j = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = t0 + static_cast<double>(i) / rate;
    out.times[static_cast<std::size_t>(i)] = t;
    while (j + 1 < in.times.size() && in.times[j + 1] <= t) ++j;
    if (j + 1 >= in.times.size()) {
      out.values.row(i) = in.values.row(static_cast<Eigen::Index>(j));
      continue;
    }
    const double a = (t - in.times[j]) / (in.times[j + 1] - in.times[j]);
    out.values.row(i) = (1 - a) * in.values.row(static_cast<Eigen::Index>(j)) +
                        a * in.values.row(static_cast<Eigen::Index>(j + 1));
  }
  return out;
}
}  // namespace coart
