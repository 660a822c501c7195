// `coart eval` for every model type: the tool's functions that take a model type are one a source
// (models/learn.cpp, models/eval.cpp, models/synth.cpp), so that they build in parallel and the
// types of one function share their instantiations. visit_model_type / visit_model_file pick the
// type at run time; the library's own functions come compiled from coart::precompiled, what is
// instantiated here is the tool's glue.
#include "tool.hpp"

#include <coart/eval/evaluate.hpp>
#include <coart/io/eval_json.hpp>
#include <coart/io/shape_bounds_json.hpp>
#include <coart/model/visit_model_file.hpp>

namespace coart::tool {
namespace {
/// For coart report: held-out trajectories of some channels, and the curves of the most
/// frequent n-grams of each order (sampled at 41 points of t).
template <class M>
nlohmann::json report_data(const M& m, const EvalResult& r,
                           const std::vector<std::string>& channels) {
  nlohmann::json traj = nlohmann::json::object();
  for (const auto& name : channels) {
    const auto it = std::find(r.channels.begin(), r.channels.end(), name);
    if (it == r.channels.end()) continue;
    const auto c = static_cast<Eigen::Index>(it - r.channels.begin());
    auto col = [&](const Eigen::MatrixXd& x) {
      return std::vector<double>(x.col(c).data(), x.col(c).data() + x.rows());
    };
    traj[name] = {{"truth", col(r.truth)},
                  {"learned", col(r.pred_learned)},
                  {"linear", col(r.pred_linear)},
                  {"cohen_massaro", col(r.pred_cm)}};
    for (const char* extra : {"dominance", "dominance_articulated"})
      if (const auto* mr = r.method(extra)) traj[name][extra] = col(mr->pred);
  }
  nlohmann::json ngrams = nlohmann::json::array();
  M::for_each_order([&](auto order) {
    constexpr int n = decltype(order)::value;
    std::vector<std::pair<int, const NgramKey<n>*>> by_count;
    for (const auto& [k, e] : m.template table<n>()) by_count.emplace_back(e.count, &k);
    std::sort(by_count.begin(), by_count.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t i = 0; i < std::min<std::size_t>(2, by_count.size()); ++i) {
      const auto& key = *by_count[i].second;
      const auto* e = m.template table<n>().find(key);
      nlohmann::json names = nlohmann::json::array(), curves = nlohmann::json::array();
      for (auto p : key) names.push_back(m.info.phones.at(p));
      for (const auto& f : e->curves) {
        std::vector<double> y;
        for (int t = 0; t <= 40; ++t) y.push_back(f(t / 40.0));
        curves.push_back(y);
      }
      ngrams.push_back({{"phones", names}, {"count", e->count}, {"curves", curves}});
    }
  });
  return {{"times", r.times}, {"trajectories", traj}, {"ngrams", ngrams}};
}
}  // namespace

std::optional<ShapeBounds> eval_shapes(const std::string& shapes,
                                       const std::vector<std::string>& channels) {
  if (shapes == "distinct" || (shapes == "auto" && blendshape_weight_channels(channels)))
    return read_shape_bounds_json(default_asset("distinct-shapes.json"));
  if (shapes != "auto" && shapes != "learned") return read_shape_bounds_json(shapes);
  return std::nullopt;
}

nlohmann::json run_eval(const EvalJob& job) {
  return visit_model_file(job.model_bytes, job.model_path, [&]<class M>(const M& m) {
    require_phone_set(m.info.phones, PhoneSet::arpabet(), "ARPAbet", Location{job.model_path});
    EvalOptions o;
    o.range_start = job.range_start;
    o.range_end = job.range_end;
    o.keys = job.keys == "oracle"                         ? KeySource::oracle
             : job.keys == "solved"                       ? KeySource::solved
             : job.keys == "data"                         ? KeySource::data
             : (!job.paper && KeySet::has_solved(m.info)) ? KeySource::solved
                                                          : KeySource::data;
    if (job.paper) o.plan = PlanOptions::paper();
    o.aperture = job.aperture;
    o.shapes = eval_shapes(
        job.shapes, m.info.key_shapes ? m.info.key_shapes->channels : std::vector<std::string>());
    const EvalResult r = job.recordings.empty() ? evaluate(m, job.motion, job.phones, o)
                                                : evaluate_set(m, job.recordings, o);
    nlohmann::json j = eval_json(r, o.keys, job.paper);
    if (job.report) j["report"] = report_data(m, r, job.report_channels);
    return j;
  });
}

}  // namespace coart::tool
