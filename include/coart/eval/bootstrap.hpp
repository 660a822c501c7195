#pragma once
/// \file bootstrap.hpp
/// A paired moving-block bootstrap for comparing methods scored on the same frames: for each
/// method and metric (eval/channel_metrics.hpp) a point estimate with a percentile interval, and
/// for each pair of methods the difference with an interval from the same resamples.
///
///     truth, predictions[m]: #F by #C (same frames at `fps`), bilabial_rows: frames in [0, F)
///
///     const auto b = coart::bootstrap(truth, {learned, linear, cm}, 60, bilabial_rows, ap);
///     b.at(0, coart::Metric::rmse)           // {estimate, lo, hi, valid}
///     b.diff(0, 1, coart::Metric::rmse)      // learned - linear; hi < 0: learned clearly lower
///
/// Resampling (Kuensch's moving-block bootstrap): a block is a run of L = round(block_seconds *
/// fps) contiguous frames (default 1 s) starting at any frame 0 .. F - L (blocks overlap); a
/// resample draws ceil(F / L) block starts uniformly with replacement and concatenates the
/// blocks, the last one cut short, to exactly F frames. Blocks keep the frame-to-frame
/// dependence of speech motion inside them, which iid frame resampling would ignore (and make
/// the intervals far too narrow); L should exceed the dependence, about a syllable or two. Every
/// method is scored on the same resampled frames, so a difference's interval reflects only how
/// the methods differ, not how hard the frames are (a paired comparison).
///
/// Per resample each metric is computed on the concatenated frames exactly as on the original
/// ones: RMSE over all cells; per channel the Pearson correlation and std ratio of the pooled
/// frames (channels whose resampled truth is constant are left out); closure hit rate and
/// aperture error over the bilabial rows inside the drawn blocks (a row drawn twice counts
/// twice), with the closure level fixed at the capture's level over all F frames; jerk ratio
/// over the jerk windows (4 frames) lying inside one block, so block joins add no jerk. The
/// interval is the percentile interval: the (1 - level) / 2 and (1 + level) / 2 quantiles of the
/// resampled values (linear interpolation); resamples where a metric is undefined (no bilabial
/// row drawn, every channel constant) are left out and `valid` says how many remain. The point
/// estimate is the metric on the original frames (compute_metrics), the difference's estimate
/// the difference of the two estimates. A metric that is undefined on the original frames (no
/// bilabial rows, for the closure metrics) is NaN throughout.
///
/// Cost: per-frame sums (of error squares, per channel values, their squares and cross
/// products, bilabial hits, squared jerk) are turned into prefix sums once, so a block adds in
/// O(#C) and a resample costs O(#blocks * #C * #methods), independent of the block length.
/// Deterministic: a std::mt19937_64 seeded with `seed`, uniform draws by rejection (the same
/// numbers on every standard library).
///
/// With BootstrapOptions::segments the unit of resampling is a segment (a recording): a cluster
/// bootstrap, right when the recordings are independent and each is short, as a corpus of
/// sentences is.
///
/// Throws what compute_metrics throws, DimensionError when the predictions differ in shape from
/// the truth, and OptionError for no predictions, block_seconds <= 0, fewer than 2 whole blocks
/// in the frames (F < 2 L), no resamples, or a level outside (0, 1).

#include <coart/core/precompiled.hpp>
#include <coart/eval/channel_metrics.hpp>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace coart {

/// The bootstrapped metrics, in the order of BootstrapResult's arrays.
enum class Metric { rmse, corr, range_ratio, closure_hit_rate, aperture_error, jerk_ratio };
inline constexpr std::size_t metric_count = 6;

/// "rmse", "corr", "range_ratio", "closure_hit_rate", "aperture_error", "jerk_ratio".
inline const char* metric_name(Metric m) {
  constexpr const char* names[metric_count] = {
      "rmse", "corr", "range_ratio", "closure_hit_rate", "aperture_error", "jerk_ratio"};
  return names[static_cast<std::size_t>(m)];
}

struct BootstrapOptions {
  double block_seconds = 1.0;  ///< block length (rounded to whole frames, at least 1)
  std::size_t resamples = 2000;
  std::uint64_t seed = 1;
  double level = 0.95;      ///< confidence level of the percentile intervals
  MetricOptions metrics{};  ///< closure level and tolerance
  /// Resample whole segments instead of moving blocks: the first frame of each segment (the
  /// recordings of a held-out set laid end to end), ascending, the first 0. A resample draws as
  /// many segments as there are, uniformly with replacement, and concatenates them (its length
  /// varies); block_seconds is then unused. Needs 2 segments or more.
  std::vector<Eigen::Index> segments;
};

/// A point estimate and its percentile interval [lo, hi].
struct Interval {
  double estimate = std::numeric_limits<double>::quiet_NaN();
  double lo = std::numeric_limits<double>::quiet_NaN();
  double hi = std::numeric_limits<double>::quiet_NaN();
  std::size_t valid = 0;  ///< resamples where the metric was defined
};

struct BootstrapResult {
  using Row = std::array<Interval, metric_count>;  ///< indexed by Metric
  std::size_t frames = 0, block_frames = 0;
  std::size_t blocks = 0;  ///< blocks per resample: ceil(frames / block_frames)
  std::size_t resamples = 0;
  double level = 0;              ///< confidence level
  double closure_level = 0;      ///< the capture's closure level (ClosureMetrics::level)
  std::vector<Row> method;       ///< [m]: method m's metrics
  std::vector<Row> difference;   ///< [a * #methods + b]: method a minus method b (a == b: 0)
  std::vector<Metrics> metrics;  ///< [m]: compute_metrics on the original frames

  std::size_t methods() const { return method.size(); }
  const Interval& at(std::size_t m, Metric k) const {
    return method.at(m)[static_cast<std::size_t>(k)];
  }
  const Interval& diff(std::size_t a, std::size_t b, Metric k) const {
    COART_ASSERT(a < methods() && b < methods());
    return difference.at(a * methods() + b)[static_cast<std::size_t>(k)];
  }
};

namespace detail {
/// Uniform in [0, n) by rejection: the same on every standard library.
inline std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = max - max % n;
  for (;;) {
    const std::uint64_t u = rng();
    if (u < limit) return u % n;
  }
}
}  // namespace detail

/// The paired block bootstrap of every prediction against `truth` (see the file comment).
COART_FUNCTION BootstrapResult bootstrap(const Eigen::MatrixXd& truth,
                                         const std::vector<Eigen::MatrixXd>& predictions,
                                         double fps, const std::vector<Eigen::Index>& bilabial_rows,
                                         const Aperture& aperture, const BootstrapOptions& o = {});
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/eval/bootstrap.cpp>
#endif
