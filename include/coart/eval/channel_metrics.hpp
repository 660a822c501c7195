#pragma once
/// \file channel_metrics.hpp
/// Per-channel and overall metrics of a predicted track against the truth over the same frames
/// (uniform rate `fps`): RMSE, Pearson correlation, range ratio, smoothness (mean squared jerk),
/// and at the bilabial (P, B, M) rows the closure hit rate and the lip-aperture error.
///
///     predicted, truth: #F by #C (same frames, F >= 1), bilabial_rows: frame indices in [0, F)
///
///     const auto ap = coart::Aperture::for_channels(channels);
///     const coart::Metrics m = coart::compute_metrics(pred, truth, 60, bilabial_rows, ap);
///     m.overall.rmse, m.overall.corr, m.overall.range_ratio, m.overall.jerk_ratio,
///     m.closure.hit_rate, m.per_channel[c].corr, m.scores()   // m.scores(): the older Scores
///
/// Definitions (p = prediction, t = truth, one channel = one column):
/// - RMSE: per channel sqrt(mean_f (p - t)^2); overall sqrt of the mean over all F * C cells.
/// - Correlation: per channel Pearson's r of p and t (0 when p is constant); a channel whose truth
///   is constant (centred norm < 1e-12) has no correlation (NaN) and is left out of the overall,
///   the mean over the other channels (0 when there are none). Same as score().
/// - Range ratio: per channel std(p) / std(t), how much of the truth's motion range the prediction
///   has (1 = same spread, 0.5 = half; an over-smoothed prediction is below 1); NaN for a channel
///   whose truth is constant; overall = the mean over the channels with non-constant truth (NaN
///   when there are none).
/// - Smoothness: jerk = the third finite difference times fps^3, j_f = (x_{f+3} - 3 x_{f+2} +
///   3 x_{f+1} - x_f) fps^3 for f = 0 .. F-4; the mean squared jerk is the mean of j_f^2 over
///   those frames (and over the channels, for the overall), of the prediction (`jerk`) and of the
///   truth (`jerk_truth`); `jerk_ratio` = jerk / jerk_truth (> 1: the prediction is rougher than
///   the capture). Overall ratio = ratio of the overall means. Fewer than 4 frames: both 0, ratio
///   NaN; ratio NaN whenever jerk_truth is 0. x = t^3 (t = f / fps) has j = 6, mean square 36.
/// - Closure at P/B/M: the capture's own closure level L = the `closure_quantile` (default 0.10)
///   quantile of the truth's aperture over all F frames (linear interpolation between order
///   statistics), so no absolute threshold is needed: it works for ARKit's jawOpen - mouthClose
///   (about 0 when the lips touch) and for a lip-marker distance (the lips' thickness when
///   closed) alike. At a bilabial row r the prediction hits when its aperture is closed by the
///   capture's standard or at least as closed as the capture at that frame:
///       aperture(p_r) <= max(L, aperture(t_r)) + closure_tolerance      (tolerance default 0)
///   so the truth scores hit rate 1 by construction, and a prediction that never closes (e.g. the
///   mean face) scores about the share of rows where the capture itself is open wider than the
///   mean. `truth_closed` counts the rows where the truth is at or below L (how often the capture
///   reaches its closure level at the labelled rows; low counts point at alignment or lag).
///   Every listed row counts (a row listed twice counts twice). No rows: hit rate NaN.
/// - Aperture error: sqrt(mean over the bilabial rows of (aperture(p_r) - aperture(t_r))^2), as
///   Scores::bilabial (0 when there are no rows).
///
/// Throws DimensionError for shapes that differ, no frames, or a row outside [0, F); OptionError
/// for fps <= 0, a quantile outside [0, 1] or a negative tolerance; NumericError for NaN or
/// infinite values.

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/eval/metrics.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace coart {

struct MetricOptions {
  double closure_quantile = 0.10;  ///< the capture's closure level: this quantile of its aperture
  double closure_tolerance = 0;    ///< added to the level (aperture units), >= 0
};

/// The metrics of one channel, or over all channels (Metrics::overall).
struct ChannelMetrics {
  double rmse = 0;
  double corr = std::numeric_limits<double>::quiet_NaN();         ///< Pearson r
  double range_ratio = std::numeric_limits<double>::quiet_NaN();  ///< std(pred) / std(truth)
  double jerk = 0;        ///< mean squared jerk of the prediction, (units / s^3)^2
  double jerk_truth = 0;  ///< the same of the truth
  double jerk_ratio = std::numeric_limits<double>::quiet_NaN();  ///< jerk / jerk_truth
};

/// Lip closure at the bilabial rows.
struct ClosureMetrics {
  double level = 0;  ///< the capture's closure level L (aperture units)
  double hit_rate = std::numeric_limits<double>::quiet_NaN();  ///< hits / rows
  std::size_t hits = 0, rows = 0;
  std::size_t truth_closed = 0;  ///< rows where the truth's aperture is at or below L
  double aperture_rmse = 0;      ///< RMSE of the predicted vs the true aperture at the rows
};

struct Metrics {
  std::size_t frames = 0;
  ChannelMetrics overall;
  std::vector<ChannelMetrics> per_channel;  ///< one per column
  std::vector<std::string> channels;        ///< the names given (may be empty)
  std::size_t constant_channels = 0;        ///< channels with constant truth (no corr, range ratio)
  ClosureMetrics closure;

  /// The older summary (eval/metrics.hpp): score() over the same frames gives the same numbers.
  Scores scores() const {
    Scores s;
    s.rmse = overall.rmse;
    s.corr = std::isnan(overall.corr) ? 0 : overall.corr;
    s.bilabial = closure.aperture_rmse;
    s.frames = frames;
    s.bilabials = closure.rows;
    return s;
  }
};

namespace detail {
/// Squared jerk per frame window f = 0 .. F-4 of column x (third difference times fps^3).
inline double jerk_squared(const Eigen::MatrixXd& x, Eigen::Index f, Eigen::Index c, double fps3) {
  const double j = (x(f + 3, c) - 3 * x(f + 2, c) + 3 * x(f + 1, c) - x(f, c)) * fps3;
  return j * j;
}
}  // namespace detail

/// All metrics of `predicted` vs `truth` (#F by #C, frames at `fps`); `bilabial_rows` are the
/// frames nearest the P/B/M sample times; `channels` (optional) names the columns.
COART_FUNCTION Metrics compute_metrics(const Eigen::MatrixXd& predicted,
                                       const Eigen::MatrixXd& truth, double fps,
                                       const std::vector<Eigen::Index>& bilabial_rows,
                                       const Aperture& aperture, const MetricOptions& o = {},
                                       std::vector<std::string> channels = {});
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/eval/channel_metrics.cpp>
#endif
