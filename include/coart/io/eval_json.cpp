// The bodies of coart/io/eval_json.hpp (core/precompiled.hpp).
#include <coart/io/eval_json.hpp>

namespace coart {

namespace detail {
/// A number, or null when it is not finite.
inline nlohmann::json finite_json(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

/// A bootstrap interval {estimate, lo, hi}, or null when it has no finite bounds.
inline nlohmann::json interval_json(const Interval& i) {
  if (!std::isfinite(i.lo) || !std::isfinite(i.hi)) return nlohmann::json();
  return nlohmann::json{{"estimate", i.estimate}, {"lo", i.lo}, {"hi", i.hi}};
}

/// The metrics every interval and difference is given for.
inline constexpr Metric eval_json_metrics[] = {Metric::rmse,           Metric::corr,
                                               Metric::range_ratio,    Metric::closure_hit_rate,
                                               Metric::aperture_error, Metric::jerk_ratio};

}  // namespace detail

namespace detail {

/// A method's metrics beyond its scores: overall, closures, per channel.
COART_FUNCTION
nlohmann::json metrics_json(const Metrics& m) {
  nlohmann::json per = nlohmann::json::object();
  for (std::size_t c = 0; c < m.per_channel.size() && c < m.channels.size(); ++c)
    per[m.channels[c]] = {{"rmse", finite_json(m.per_channel[c].rmse)},
                          {"corr", finite_json(m.per_channel[c].corr)},
                          {"range_ratio", finite_json(m.per_channel[c].range_ratio)},
                          {"jerk_ratio", finite_json(m.per_channel[c].jerk_ratio)}};
  return nlohmann::json{{"range_ratio", finite_json(m.overall.range_ratio)},
                        {"jerk", finite_json(m.overall.jerk)},
                        {"jerk_truth", finite_json(m.overall.jerk_truth)},
                        {"jerk_ratio", finite_json(m.overall.jerk_ratio)},
                        {"closure_hit_rate", finite_json(m.closure.hit_rate)},
                        {"closure_level", finite_json(m.closure.level)},
                        {"closures", m.closure.rows},
                        {"per_channel", per}};
}

/// Every method of `r` under its id: scores, metrics, intervals, label.
COART_FUNCTION
nlohmann::json methods_json(const EvalResult& r) {
  nlohmann::json methods = nlohmann::json::object();
  for (std::size_t i = 0; i < r.methods.size(); ++i) {
    const auto& mr = r.methods[i];
    nlohmann::json j = {{"rmse", mr.scores.rmse},
                        {"corr", mr.scores.corr},
                        {"bilabial", mr.scores.bilabial},
                        {"keys", mr.keys}};
    j.update(metrics_json(mr.metrics));
    if (r.bootstrap) {
      nlohmann::json ci = nlohmann::json::object();
      for (Metric k : eval_json_metrics) ci[metric_name(k)] = interval_json(r.bootstrap->at(i, k));
      j["intervals"] = ci;
    }
    j["label"] = method_label(mr.name);
    methods[mr.name] = j;
  }
  return methods;
}

/// "same_as" on a method that predicts what one shown before it (in `order`) does.
COART_FUNCTION
void mark_same_methods(const EvalResult& r, const std::vector<std::string>& order,
                       nlohmann::json& methods) {
  auto pred_of = [&](const std::string& id) -> const Eigen::MatrixXd& {
    return r.methods[r.method_index(id)].pred;
  };
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t k = 0; k < i; ++k) {
      if (methods[order[k]].contains("same_as")) continue;
      const Eigen::MatrixXd &a = pred_of(order[i]), &b = pred_of(order[k]);
      if (a.rows() != b.rows() || a.cols() != b.cols() || a.size() == 0) continue;
      const double scale = 1 + b.cwiseAbs().maxCoeff();
      if ((a - b).cwiseAbs().maxCoeff() <= 1e-12 * scale) {
        methods[order[i]]["same_as"] = order[k];
        break;
      }
    }
}

/// The paired-bootstrap differences of the learned methods against every other (the baselines,
/// and with context keys the baselines with the same keys), and of the dominance blend against
/// the n-gram curves.
COART_FUNCTION
nlohmann::json differences_json(const EvalResult& r, const BootstrapResult& b) {
  auto diff = [&](const std::string& a, const std::string& z) {
    nlohmann::json d = nlohmann::json::object();
    for (Metric k : eval_json_metrics)
      d[metric_name(k)] = interval_json(b.diff(r.method_index(a), r.method_index(z), k));
    return d;
  };
  static constexpr const char* learned[] = {"learned", "dominance", "learned_context",
                                            "dominance_context"};
  auto is_learned = [](const std::string& n) {
    return std::find(std::begin(learned), std::end(learned), n) != std::end(learned);
  };
  nlohmann::json diffs = nlohmann::json::object();
  for (const char* a : learned) {
    if (!r.method(a)) continue;
    for (const auto& other : r.methods)
      if (!is_learned(other.name)) diffs[std::string(a) + " - " + other.name] = diff(a, other.name);
  }
  if (r.method("dominance")) diffs["dominance - learned"] = diff("dominance", "learned");
  return diffs;
}
}  // namespace detail

COART_FUNCTION_BODY
nlohmann::json eval_json(const EvalResult& r, KeySource keys, bool paper) {
  const char* key_names[] = {"data", "solved", "oracle"};
  nlohmann::json methods = detail::methods_json(r);
  const std::vector<std::string> order = method_order(methods);
  detail::mark_same_methods(r, order, methods);
  nlohmann::json j{{"frames", r.learned.frames},
                   {"recordings", r.recordings.size()},
                   {"keys", key_names[static_cast<int>(keys)]},
                   {"phones", r.phones},
                   {"aperture", r.aperture},
                   {"methods", methods},
                   {"coverage",
                    {{"exact", r.coverage[0]},
                     {"class", r.coverage[1]},
                     {"pooled", r.coverage[2]},
                     {"linear", r.coverage[3]}}}};
  // what synthesis writes by default (recommended(): the dominance blend, articulated, in the
  // distinct shapes when scored; the n-gram curves under the paper's planning), and the best
  const std::string synthesis = paper                                      ? "learned"
                                : methods.contains("distinct_articulated") ? "distinct_articulated"
                                : methods.contains("dominance_articulated")
                                    ? "dominance_articulated"
                                : methods.contains("dominance") ? "dominance"
                                                                : "learned";
  if (methods.contains(synthesis)) j["synthesis"] = synthesis;
  std::string best;
  for (const auto& id : order)
    if (best.empty() || methods[id]["rmse"].get<double>() < methods[best]["rmse"].get<double>())
      best = id;
  if (!best.empty()) j["best"] = best;
  if (r.bootstrap) {
    const auto& b = *r.bootstrap;
    j["bootstrap"] = {{"unit", b.block_frames == 0 ? "recording" : "block"},
                      {"block_seconds", static_cast<double>(b.block_frames) / r.fps},
                      {"blocks", b.blocks},
                      {"resamples", b.resamples},
                      {"level", b.level}};
    j["differences"] = detail::differences_json(r, b);
  }
  return j;
}
}  // namespace coart
