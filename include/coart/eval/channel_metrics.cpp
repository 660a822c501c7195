// The bodies of coart/eval/channel_metrics.hpp (core/precompiled.hpp).
#include <coart/eval/channel_metrics.hpp>

#include <algorithm>
#include <limits>
#include <string>

namespace coart {

namespace detail {
/// The q-quantile of sorted values, linear interpolation between order statistics (R type 7).
inline double sorted_quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

/// The closure level L: the quantile of the truth's aperture over all frames.
inline double closure_level(const std::vector<double>& truth_aperture, double quantile) {
  std::vector<double> s = truth_aperture;
  std::sort(s.begin(), s.end());
  return sorted_quantile(s, quantile);
}

/// Aperture of every row of a track.
COART_FUNCTION
std::vector<double> apertures(const Eigen::MatrixXd& x, const Aperture& aperture) {
  std::vector<double> a(static_cast<std::size_t>(x.rows()));
  for (Eigen::Index f = 0; f < x.rows(); ++f) a[static_cast<std::size_t>(f)] = aperture(x.row(f));
  return a;
}

inline void check_metric_inputs(const char* what, const Eigen::MatrixXd& predicted,
                                const Eigen::MatrixXd& truth, double fps,
                                const std::vector<Eigen::Index>& bilabial_rows,
                                const MetricOptions& o) {
  const std::string w = what;
  if (predicted.rows() != truth.rows() || predicted.cols() != truth.cols())
    throw DimensionError(w + ": predicted (" + std::to_string(predicted.rows()) + " x " +
                         std::to_string(predicted.cols()) + ") and truth (" +
                         std::to_string(truth.rows()) + " x " + std::to_string(truth.cols()) +
                         ") differ in shape");
  if (truth.rows() < 1 || truth.cols() < 1) throw DimensionError(w + ": no frames or no channels");
  if (!(fps > 0) || !std::isfinite(fps))
    throw OptionError(w + ": fps must be positive, got " + std::to_string(fps));
  if (!(o.closure_quantile >= 0 && o.closure_quantile <= 1))
    throw OptionError(w + ": closure quantile must be in [0, 1], got " +
                      std::to_string(o.closure_quantile));
  if (!(o.closure_tolerance >= 0) || !std::isfinite(o.closure_tolerance))
    throw OptionError(w + ": closure tolerance must be finite and >= 0, got " +
                      std::to_string(o.closure_tolerance));
  for (auto r : bilabial_rows)
    if (r < 0 || r >= truth.rows())
      throw DimensionError(w + ": bilabial row " + std::to_string(r) + " outside the " +
                           std::to_string(truth.rows()) + " frames");
  if (!predicted.allFinite() || !truth.allFinite())
    throw NumericError(w + ": NaN or infinite values in the predicted or true track");
}
}  // namespace detail

COART_FUNCTION_BODY
Metrics compute_metrics(const Eigen::MatrixXd& predicted, const Eigen::MatrixXd& truth, double fps,
                        const std::vector<Eigen::Index>& bilabial_rows, const Aperture& aperture,
                        const MetricOptions& o, std::vector<std::string> channels) {
  detail::check_metric_inputs("compute_metrics", predicted, truth, fps, bilabial_rows, o);
  if (!channels.empty() && channels.size() != static_cast<std::size_t>(truth.cols()))
    throw DimensionError("compute_metrics: " + std::to_string(channels.size()) +
                         " channel names for " + std::to_string(truth.cols()) + " columns");
  const Eigen::Index F = truth.rows(), C = truth.cols();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Metrics m;
  m.frames = static_cast<std::size_t>(F);
  m.channels = std::move(channels);
  m.per_channel.resize(static_cast<std::size_t>(C));

  const double fps3 = fps * fps * fps;
  double corr_sum = 0, range_sum = 0, jerk_p = 0, jerk_t = 0;
  int used = 0;
  for (Eigen::Index c = 0; c < C; ++c) {
    auto& ch = m.per_channel[static_cast<std::size_t>(c)];
    ch.rmse = std::sqrt((predicted.col(c) - truth.col(c)).squaredNorm() / static_cast<double>(F));
    const Eigen::VectorXd a = predicted.col(c).array() - predicted.col(c).mean(),
                          b = truth.col(c).array() - truth.col(c).mean();
    if (b.norm() < 1e-12) {
      ++m.constant_channels;
    } else {
      const double den = a.norm() * b.norm();
      ch.corr = den > 0 ? a.dot(b) / den : 0;
      ch.range_ratio = a.norm() / b.norm();
      corr_sum += ch.corr;
      range_sum += ch.range_ratio;
      ++used;
    }
    if (F >= 4) {
      double sp = 0, st = 0;
      for (Eigen::Index f = 0; f + 3 < F; ++f) {
        sp += detail::jerk_squared(predicted, f, c, fps3);
        st += detail::jerk_squared(truth, f, c, fps3);
      }
      ch.jerk = sp / static_cast<double>(F - 3);
      ch.jerk_truth = st / static_cast<double>(F - 3);
      ch.jerk_ratio = st > 0 ? sp / st : nan;
      jerk_p += sp;
      jerk_t += st;
    }
  }
  m.overall.rmse =
      std::sqrt((predicted - truth).squaredNorm() / static_cast<double>(predicted.size()));
  m.overall.corr = used ? corr_sum / used : 0;
  m.overall.range_ratio = used ? range_sum / used : nan;
  if (F >= 4) {
    const double windows = static_cast<double>((F - 3) * C);
    m.overall.jerk = jerk_p / windows;
    m.overall.jerk_truth = jerk_t / windows;
    m.overall.jerk_ratio = jerk_t > 0 ? jerk_p / jerk_t : nan;
  }

  const std::vector<double> ta = detail::apertures(truth, aperture);
  auto& cl = m.closure;
  cl.level = detail::closure_level(ta, o.closure_quantile);
  double se = 0;
  for (auto r : bilabial_rows) {
    const double p = aperture(predicted.row(r)), t = ta[static_cast<std::size_t>(r)];
    se += (p - t) * (p - t);
    cl.hits += p <= std::max(cl.level, t) + o.closure_tolerance;
    cl.truth_closed += t <= cl.level;
    ++cl.rows;
  }
  if (cl.rows) {
    cl.hit_rate = static_cast<double>(cl.hits) / static_cast<double>(cl.rows);
    cl.aperture_rmse = std::sqrt(se / static_cast<double>(cl.rows));
  }
  return m;
}
}  // namespace coart
