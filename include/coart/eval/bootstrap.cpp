// The bodies of coart/eval/bootstrap.hpp (core/precompiled.hpp).
#include <coart/eval/bootstrap.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace coart {

namespace detail {
/// The q-quantile (R type 7) of v once v[i] holds its i-th order statistic, i = floor(q (n - 1)),
/// with nothing smaller after it (std::nth_element).
inline double selected_quantile(std::vector<double>& v, double q) {
  const double h = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= v.size()) return v[i];
  const double next = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(i) + 1, v.end());
  return v[i] + (h - static_cast<double>(i)) * (next - v[i]);
}

/// Percentile interval of the defined (non-NaN) values, by selection (no full sort);
/// `values` is reordered.
inline void percentile_interval(std::vector<double>& values, double level, Interval& out) {
  std::erase_if(values, [](double x) { return std::isnan(x); });
  out.valid = values.size();
  if (values.empty()) return;
  const double qlo = (1 - level) / 2, qhi = (1 + level) / 2;
  const auto n = values.size();
  auto index = [&](double q) {
    return static_cast<std::ptrdiff_t>(std::floor(q * static_cast<double>(n - 1)));
  };
  // hi first over all values, then lo inside the part below it
  std::nth_element(values.begin(), values.begin() + index(qhi), values.end());
  out.hi = selected_quantile(values, qhi);
  std::nth_element(values.begin(), values.begin() + index(qlo), values.begin() + index(qhi) + 1);
  out.lo = selected_quantile(values, qlo);
}

using BootstrapRows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// How a bootstrap resamples: F frames of C channels for M methods, drawn as K blocks of L frames
/// (the last one last_len long), or as K whole segments.
struct BootstrapLayout {
  Eigen::Index F = 0, C = 0, M = 0, L = 0, K = 0, last_len = 0;
  bool by_segment = false;
};

/// Each prediction's metrics on the original frames, in res.metrics (DimensionError for a
/// prediction whose shape differs from the truth's).
COART_FUNCTION
void score_original_frames(const Eigen::MatrixXd& truth,
                           const std::vector<Eigen::MatrixXd>& predictions, double fps,
                           const std::vector<Eigen::Index>& bilabial_rows, const Aperture& aperture,
                           const MetricOptions& o, BootstrapResult& res) {
  if (predictions.empty()) throw OptionError("bootstrap: no predictions");
  for (std::size_t m = 0; m < predictions.size(); ++m) {
    if (predictions[m].rows() != truth.rows() || predictions[m].cols() != truth.cols())
      throw DimensionError("bootstrap: prediction " + std::to_string(m) + " (" +
                           std::to_string(predictions[m].rows()) + " x " +
                           std::to_string(predictions[m].cols()) + ") differs in shape from " +
                           "the truth (" + std::to_string(truth.rows()) + " x " +
                           std::to_string(truth.cols()) + ")");
    res.metrics.push_back(compute_metrics(predictions[m], truth, fps, bilabial_rows, aperture, o));
  }
}

/// The options checked and the blocks (or segments) laid out over F frames.
COART_FUNCTION
BootstrapLayout bootstrap_layout(Eigen::Index F, Eigen::Index C, Eigen::Index M, double fps,
                                 const BootstrapOptions& o) {
  if (!(o.block_seconds > 0) || !std::isfinite(o.block_seconds))
    throw OptionError("bootstrap: block length must be positive, got " +
                      std::to_string(o.block_seconds) + " s");
  if (o.resamples < 1) throw OptionError("bootstrap: no resamples");
  if (!(o.level > 0 && o.level < 1))
    throw OptionError("bootstrap: confidence level must be in (0, 1), got " +
                      std::to_string(o.level));
  BootstrapLayout l;
  l.F = F, l.C = C, l.M = M;
  const auto& seg = o.segments;
  l.by_segment = !seg.empty();
  if (l.by_segment) {
    if (seg.size() < 2) throw OptionError("bootstrap: fewer than 2 segments to resample");
    for (std::size_t i = 0; i < seg.size(); ++i)
      if ((i == 0 && seg[0] != 0) || (i > 0 && !(seg[i] > seg[i - 1])) || seg[i] >= F)
        throw OptionError("bootstrap: segment " + std::to_string(i) + " starts at frame " +
                          std::to_string(seg[i]) +
                          ": segments must start at 0, ascend and lie inside the frames");
  }
  l.L = l.by_segment ? F : std::max<Eigen::Index>(1, std::lround(o.block_seconds * fps));
  if (!l.by_segment && F < 2 * l.L)
    throw OptionError("bootstrap: " + std::to_string(F) + " frames hold fewer than 2 blocks of " +
                      std::to_string(l.L) + " frames (" + std::to_string(o.block_seconds) + " s)");
  l.K = l.by_segment ? static_cast<Eigen::Index>(seg.size()) : (F + l.L - 1) / l.L;
  l.last_len = F - (l.K - 1) * l.L;
  return l;
}

/// The per-frame sums' columns: truth [t, t^2] per channel, then per method [p, p^2, p t,
/// (p - t)^2] per channel (W1 columns in all); then the scalars [bilabial rows, per method hits,
/// squared aperture error] (W columns in all).
struct BootstrapColumns {
  Eigen::Index W1 = 0, W = 0;
  explicit BootstrapColumns(const BootstrapLayout& l)
      : W1(l.C * (2 + 4 * l.M)), W(l.C * (2 + 4 * l.M) + 1 + 2 * l.M) {}
};

/// Prefix sums over the frames (F + 1 rows, BootstrapColumns) of the per-frame values, centred
/// per column (correlation and std do not see the shift, and the pooled sums lose less to
/// cancellation).
COART_FUNCTION
BootstrapRows frame_prefix_sums(const Eigen::MatrixXd& truth,
                                const std::vector<Eigen::MatrixXd>& predictions,
                                const std::vector<Eigen::Index>& bilabial_rows,
                                const Aperture& aperture, double closure_level,
                                double closure_tolerance, const BootstrapLayout& l) {
  const Eigen::Index F = l.F, C = l.C, M = l.M;
  const BootstrapColumns cols(l);
  BootstrapRows prefix = BootstrapRows::Zero(F + 1, cols.W);
  const Eigen::MatrixXd tc = truth.rowwise() - truth.colwise().mean();
  std::vector<Eigen::MatrixXd> pc;
  for (const auto& p : predictions) pc.push_back(p.rowwise() - p.colwise().mean());
  for (Eigen::Index f = 0; f < F; ++f) {
    auto v = prefix.row(f + 1);
    for (Eigen::Index c = 0; c < C; ++c) {
      v[c] = tc(f, c);
      v[C + c] = tc(f, c) * tc(f, c);
    }
    for (Eigen::Index m = 0; m < M; ++m) {
      const Eigen::Index o0 = C * (2 + 4 * m);
      const auto& p = pc[static_cast<std::size_t>(m)];
      const auto& raw = predictions[static_cast<std::size_t>(m)];
      for (Eigen::Index c = 0; c < C; ++c) {
        const double e = raw(f, c) - truth(f, c);
        v[o0 + c] = p(f, c);
        v[o0 + C + c] = p(f, c) * p(f, c);
        v[o0 + 2 * C + c] = p(f, c) * tc(f, c);
        v[o0 + 3 * C + c] = e * e;
      }
    }
  }
  const Eigen::Index W1 = cols.W1;
  for (auto r : bilabial_rows) {
    auto v = prefix.row(r + 1);
    const double t = aperture(truth.row(r));
    v[W1] += 1;
    for (Eigen::Index m = 0; m < M; ++m) {
      const double p = aperture(predictions[static_cast<std::size_t>(m)].row(r));
      v[W1 + 1 + m] += p <= std::max(closure_level, t) + closure_tolerance ? 1 : 0;
      v[W1 + 1 + M + m] += (p - t) * (p - t);
    }
  }
  for (Eigen::Index f = 0; f < F; ++f) prefix.row(f + 1) += prefix.row(f);
  return prefix;
}

/// Squared jerk summed over the channels, per window start f (windows f .. f + 3): truth, then
/// each method; prefix sums over f (F + 1 rows, 1 + M columns).
COART_FUNCTION
BootstrapRows jerk_prefix_sums(const Eigen::MatrixXd& truth,
                               const std::vector<Eigen::MatrixXd>& predictions, double fps,
                               const BootstrapLayout& l) {
  const Eigen::Index F = l.F, C = l.C, M = l.M;
  BootstrapRows jerk = BootstrapRows::Zero(F + 1, 1 + M);
  const double fps3 = fps * fps * fps;
  for (Eigen::Index f = 0; f + 3 < F; ++f)
    for (Eigen::Index c = 0; c < C; ++c) {
      jerk(f + 1, 0) += jerk_squared(truth, f, c, fps3);
      for (Eigen::Index m = 0; m < M; ++m)
        jerk(f + 1, 1 + m) += jerk_squared(predictions[static_cast<std::size_t>(m)], f, c, fps3);
    }
  for (Eigen::Index f = 0; f < F; ++f) jerk.row(f + 1) += jerk.row(f);
  return jerk;
}

/// The resampled metric values: values[(m * metric_count + k) * R + r] for method m, metric k
/// and resample r of R = o.resamples. Each resample draws its blocks (or segments) with `rng`,
/// adds their sums and turns them into the metrics.
COART_FUNCTION
std::vector<double> resampled_values(const BootstrapRows& prefix, const BootstrapRows& jerk,
                                     const BootstrapLayout& l, const BootstrapOptions& o) {
  using std::size_t;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index F = l.F, C = l.C, M = l.M, L = l.L, K = l.K;
  const BootstrapColumns cols(l);
  const Eigen::Index W1 = cols.W1, W = cols.W;
  const auto& seg = o.segments;
  const size_t R = o.resamples;
  std::vector<double> values(static_cast<size_t>(M) * metric_count * R);
  auto value = [&](Eigen::Index m, Metric k, size_t r) -> double& {
    return values[(static_cast<size_t>(m) * metric_count + static_cast<size_t>(k)) * R + r];
  };
  std::mt19937_64 rng(o.seed);
  Eigen::RowVectorXd acc(W), jacc(1 + M);
  for (size_t r = 0; r < R; ++r) {
    acc.setZero();
    jacc.setZero();
    double n = 0;  // frames in this resample
    for (Eigen::Index b = 0; b < K; ++b) {
      Eigen::Index s, len;
      if (l.by_segment) {
        const auto i = uniform_below(rng, seg.size());
        s = seg[i];
        len = (i + 1 < seg.size() ? seg[i + 1] : F) - s;
      } else {
        s = static_cast<Eigen::Index>(uniform_below(rng, static_cast<std::uint64_t>(F - L + 1)));
        len = b + 1 < K ? L : l.last_len;
      }
      n += static_cast<double>(len);
      const double *hi = prefix.data() + (s + len) * W, *lo = prefix.data() + s * W;
      double* a = acc.data();
      for (Eigen::Index w = 0; w < W; ++w) a[w] += hi[w] - lo[w];
      if (len >= 4) jacc += jerk.row(s + len - 3) - jerk.row(s);
    }
    const double rows = acc[W1];
    for (Eigen::Index m = 0; m < M; ++m) {
      const Eigen::Index o0 = C * (2 + 4 * m);
      double se = 0, corr = 0, range = 0;
      int used = 0;
      for (Eigen::Index c = 0; c < C; ++c) {
        const double st = acc[c], stt = acc[C + c];
        const double sp = acc[o0 + c], spp = acc[o0 + C + c], spt = acc[o0 + 2 * C + c];
        se += acc[o0 + 3 * C + c];
        const double ctt = stt - st * st / n;
        if (ctt <= 1e-24 || ctt <= 1e-12 * stt) continue;  // constant truth in this resample
        const double cpp = spp - sp * sp / n, cpt = spt - sp * st / n;
        if (cpp > 1e-12 * spp && cpp > 0) {
          corr += cpt / std::sqrt(cpp * ctt);
          range += std::sqrt(cpp / ctt);
        }
        ++used;
      }
      value(m, Metric::rmse, r) = std::sqrt(se / (n * static_cast<double>(C)));
      value(m, Metric::corr, r) = used ? corr / used : nan;
      value(m, Metric::range_ratio, r) = used ? range / used : nan;
      value(m, Metric::closure_hit_rate, r) = rows > 0 ? acc[W1 + 1 + m] / rows : nan;
      value(m, Metric::aperture_error, r) = rows > 0 ? std::sqrt(acc[W1 + 1 + M + m] / rows) : nan;
      value(m, Metric::jerk_ratio, r) = jacc[0] > 0 ? jacc[1 + m] / jacc[0] : nan;
    }
  }
  return values;
}

/// Metric k of method m on the original frames (NaN for the closure metrics without bilabial
/// rows).
inline double original_estimate(const BootstrapResult& res, std::size_t m, Metric k, bool closure) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Metrics& x = res.metrics[m];
  switch (k) {
    case Metric::rmse: return x.overall.rmse;
    case Metric::corr: return x.overall.corr;
    case Metric::range_ratio: return x.overall.range_ratio;
    case Metric::closure_hit_rate: return closure ? x.closure.hit_rate : nan;
    case Metric::aperture_error: return closure ? x.closure.aperture_rmse : nan;
    case Metric::jerk_ratio: return x.overall.jerk_ratio;
  }
  return nan;
}

/// res.method and res.difference from the resampled values (resampled_values' layout, R per
/// method and metric): the estimates on the original frames, the percentile intervals.
COART_FUNCTION
void bootstrap_intervals(const std::vector<double>& values, std::size_t R, double level,
                         bool closure, BootstrapResult& res) {
  using std::size_t;
  const size_t Ms = res.metrics.size();
  res.method.resize(Ms);
  res.difference.resize(Ms * Ms);
  std::vector<double> v(R);
  for (size_t k = 0; k < metric_count; ++k) {
    const auto metric = static_cast<Metric>(k);
    auto estimate = [&](size_t m) { return original_estimate(res, m, metric, closure); };
    for (size_t m = 0; m < Ms; ++m) {
      Interval& out = res.method[m][k];
      out.estimate = estimate(m);
      const double* x = &values[(m * metric_count + k) * R];
      v.assign(x, x + R);
      percentile_interval(v, level, out);
    }
    for (size_t a = 0; a < Ms; ++a)
      for (size_t b = a; b < Ms; ++b) {
        Interval& out = res.difference[a * Ms + b][k];
        out.estimate = estimate(a) - estimate(b);
        const double* xa = &values[(a * metric_count + k) * R];
        const double* xb = &values[(b * metric_count + k) * R];
        v.resize(R);
        for (size_t r = 0; r < R; ++r) v[r] = xa[r] - xb[r];
        percentile_interval(v, level, out);
        // b - a: the mirror image (the same resamples, negated)
        if (b != a) res.difference[b * Ms + a][k] = {-out.estimate, -out.hi, -out.lo, out.valid};
      }
  }
}
}  // namespace detail

COART_FUNCTION_BODY
BootstrapResult bootstrap(const Eigen::MatrixXd& truth,
                          const std::vector<Eigen::MatrixXd>& predictions, double fps,
                          const std::vector<Eigen::Index>& bilabial_rows, const Aperture& aperture,
                          const BootstrapOptions& o) {
  BootstrapResult res;
  detail::score_original_frames(truth, predictions, fps, bilabial_rows, aperture, o.metrics, res);
  const detail::BootstrapLayout l = detail::bootstrap_layout(
      truth.rows(), truth.cols(), static_cast<Eigen::Index>(predictions.size()), fps, o);
  res.frames = static_cast<std::size_t>(l.F);
  res.block_frames = l.by_segment ? 0 : static_cast<std::size_t>(l.L);
  res.blocks = static_cast<std::size_t>(l.K);
  res.resamples = o.resamples;
  res.level = o.level;
  res.closure_level = res.metrics[0].closure.level;
  const detail::BootstrapRows prefix =
      detail::frame_prefix_sums(truth, predictions, bilabial_rows, aperture, res.closure_level,
                                o.metrics.closure_tolerance, l);
  const detail::BootstrapRows jerk = detail::jerk_prefix_sums(truth, predictions, fps, l);
  const std::vector<double> values = detail::resampled_values(prefix, jerk, l, o);
  detail::bootstrap_intervals(values, o.resamples, o.level, !bilabial_rows.empty(), res);
  return res;
}
}  // namespace coart
