// The bodies of coart/prep/fill_gaps.hpp (core/precompiled.hpp).
#include <coart/prep/fill_gaps.hpp>

#include <cmath>

namespace coart {

COART_FUNCTION_BODY
FilledTrack fill_gaps(const MotionTrack& in, double max_gap) {
  FilledTrack out{in, {}, 0};
  MotionTrack& t = out.track;
  const Eigen::Index n = t.frames();
  std::vector<bool> bad(static_cast<std::size_t>(n), false);  // frames left with a NaN
  for (Eigen::Index c = 0; c < t.channel_count(); ++c) {
    Eigen::Index i = 0;
    while (i < n) {
      if (!std::isnan(t.values(i, c))) {
        ++i;
        continue;
      }
      Eigen::Index j = i;
      while (j < n && std::isnan(t.values(j, c))) ++j;  // gap [i, j)
      const bool inner = i > 0 && j < n;
      const double span =
          inner ? t.times[static_cast<std::size_t>(j)] - t.times[static_cast<std::size_t>(i - 1)]
                : INFINITY;
      if (inner && span <= max_gap + 1e-9) {
        const double t0 = t.times[static_cast<std::size_t>(i - 1)], v0 = t.values(i - 1, c),
                     v1 = t.values(j, c);
        for (Eigen::Index k = i; k < j; ++k) {
          const double a = (t.times[static_cast<std::size_t>(k)] - t0) / span;
          t.values(k, c) = (1 - a) * v0 + a * v1;
          ++out.filled_values;
        }
      } else {
        for (Eigen::Index k = i; k < j; ++k) bad[static_cast<std::size_t>(k)] = true;
      }
      i = j;
    }
  }
  Eigen::Index a = 0;
  while (a < n) {
    while (a < n && bad[static_cast<std::size_t>(a)]) ++a;
    Eigen::Index b = a;
    while (b < n && !bad[static_cast<std::size_t>(b)]) ++b;
    if (b > a) out.pieces.emplace_back(a, b);
    a = b;
  }
  return out;
}
}  // namespace coart
