// The tool's functions that take a model type: learning, describing, evaluating and
// synthesizing for every supported type (AllModelTypes), each function in its own translation
// unit (models_learn.cpp: learn, sweep, info; models_eval.cpp; models_synth.cpp) so that they
// build in parallel, and the types of one function share their instantiations. The library's
// dispatchers (model/visit_model_type.hpp, io/visit_model_file.hpp) pick the type at run time.
// The library's own functions (learning, the model file, evaluation, synthesis, for every type)
// come compiled from coart::precompiled; what is instantiated here is the tool's glue.
#pragma once

#include "commands.hpp"

#include <coart/eval/evaluate.hpp>
#include <coart/io/key_set_json.hpp>
#include <coart/io/model_json.hpp>
#include <coart/io/visit_model_file.hpp>
#include <coart/learn/degree_sweep.hpp>
#include <coart/learn/fit_blends.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/learn_recipe.hpp>
#include <coart/learn/learner.hpp>
#include <coart/learn/solve_key_shapes.hpp>
#include <coart/model/visit_model_type.hpp>
#include <coart/synth/synthesize.hpp>

namespace coart::tool {

template <class M>
nlohmann::json describe(const M& m, std::size_t bytes) {
  nlohmann::json orders = nlohmann::json::array();
  std::size_t ngrams = 0;
  M::for_each_order([&](auto order) {
    constexpr int n = decltype(order)::value;
    ngrams += m.template table<n>().size() + m.template class_table<n>().size();
    orders.push_back({{"order", n},
                      {"ngrams", m.template table<n>().size()},
                      {"class_ngrams", m.template class_table<n>().size()},
                      {"error", m.template table<n>().total_error()},
                      {"pooled_points", m.template pooled<n>().points}});
  });
  nlohmann::json j = {
      {"degree", M::degree},
      {"max_order", M::max_order},
      {"shrink", m.info.shrink},
      {"lag", m.info.lag},
      {"pca_dims", m.info.pca_dims},
      {"pca_covered", m.info.pca_covered},
      {"training_frames", m.info.training_frames},
      {"training_phones", m.info.training_phones},
      {"orders", orders},
      {"total_fitting_error", total_fitting_error(m)},
      {"bytes", bytes},
      {"bytes_per_ngram", ngrams ? static_cast<double>(bytes) / static_cast<double>(ngrams) : 0.0}};
  nlohmann::json blends = nlohmann::json::array();
  for (const auto& b : m.info.blends) blends.push_back(blend_to_json(b));
  j["blends"] = blends;
  j["key_ridge"] = m.info.blend_ridge;
  j["classes"] = m.info.classes;
  j["cohen_massaro_shared"] = {{"theta", m.info.cm_theta}, {"c", m.info.cm_c}};
  if (m.info.key_shapes) {
    j["channels"] = m.info.key_shapes->channels;
    j["key_shape_bytes"] = 4 * m.info.key_shapes->means.size();
  }
  return j;
}

inline LearnOptions learn_options_with_progress(const LearnRecipe& r) {
  LearnOptions o = learn_options(r);
  o.progress = [](int order, std::size_t done, std::size_t total) {
    progress("learning order " + std::to_string(order) + ": " + std::to_string(done) + "/" +
             std::to_string(total) + " pieces");
  };
  return o;
}

template <class Types>
nlohmann::json learn_part(const LearnJob& job) {
  return Types::visit(job.recipe.degree, job.recipe.order, [&]<class M>() {
    M m = learn<M>(job.dataset->utterances(job.lag), learn_options_with_progress(job.recipe));
    progress_done();
    m.info.lag = job.lag;
    m.info.pca_covered = job.dataset->pca.covered();
    const std::size_t curve_bytes = model_to_bytes(m).size();
    m.info.key_shapes = phone_mean_key_shapes(*job.dataset, job.lag, m.info.phones.size());
    progress("fitting the Cohen-Massaro baseline");
    std::vector<Eigen::MatrixXd> channels;
    for (const auto& p : job.dataset->pieces) channels.push_back(p.channels);
    const CohenMassaro cm =
        fit_cohen_massaro(channels, job.dataset->utterances(job.lag), data_key_shapes(m.info));
    progress_done();
    m.info.cm_theta = cm.theta;
    m.info.cm_c = cm.c;
    nlohmann::json ridge_search, exponent;
    if (job.recipe.fits_blends()) {  // every method gets its own keys
      BlendFitOptions bo;
      try {
        bo = blend_fit_options(job.recipe);
      } catch (const OptionError& e) {  // "coart: dominance '...': ..."
        throw OptionError("--" + std::string(e.what()).substr(7));
      }
      bo.progress = [](const std::string& what) { progress(what); };
      const BlendFit bf = fit_blends(*job.dataset, job.lag, m.info, bo);
      m.info.blends = bf.blends;
      m.info.blend_ridge = bf.ridge;
      if (!bf.search.ridges.empty())
        ridge_search = {{"ridges", bf.search.ridges}, {"rmse", bf.search.rmse}};
      if (bf.exponent)
        exponent = {{"rmse_shared", bf.exponent->rmse_shared},
                    {"rmse_per_class", bf.exponent->rmse_per_class},
                    {"per_class", bf.exponent->per_class}};
      progress("solving key shapes for the model's blending");
      SolveKeyOptions so;
      so.ridge = bf.ridge;
      m.info.key_shapes->solved = solve_key_shapes(m, *job.dataset, job.lag, so);
      m.info.key_shapes->solved_ridge = bf.ridge;
      progress_done();
    }
    const std::string bytes = model_to_bytes(m);
    if (!job.out.empty()) write_file_atomically(job.out, bytes);
    nlohmann::json j = describe(m, bytes.size());
    j["bytes_without_key_shapes"] = curve_bytes;
    if (!ridge_search.is_null()) j["key_ridge_search"] = ridge_search;
    if (!exponent.is_null()) j["dominance_exponent_search"] = exponent;
    return j;
  });
}

template <class Types>
SweepRow sweep_part(const LearnJob& job) {
  return Types::visit(job.recipe.degree, job.recipe.order, [&]<class M>() {
    return sweep_row<M>(job.dataset->utterances(job.lag), learn_options_with_progress(job.recipe),
                        [](SweepRow& row, const M& m) { row.bytes = model_to_bytes(m).size(); });
  });
}

template <class Types>
nlohmann::json info_part(const ModelJob& job) {
  return visit_model_file<Types>(job.model_bytes, job.model_path, [&]<class M>(const M& m) {
    check_model_phones(m.info, job.model_path);
    M bare = m;
    bare.info.key_shapes.reset();
    for (auto& b : bare.info.blends) b.keys.resize(0, 0);
    nlohmann::json j = describe(m, job.model_bytes.size());
    j["bytes_without_key_shapes"] = model_to_bytes(bare).size();
    j["file"] = job.model_path;
    return j;
  });
}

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

template <class Types>
nlohmann::json eval_part(const EvalJob& job) {
  return visit_model_file<Types>(job.model_bytes, job.model_path, [&]<class M>(const M& m) {
    check_model_phones(m.info, job.model_path);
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
    const EvalResult r = evaluate(m, job.motion, job.phones, o);
    nlohmann::json j = eval_json(r, o.keys);
    if (job.report) j["report"] = report_data(m, r, job.report_channels);
    return j;
  });
}

/// Do all-zero channel values mean the neutral face (blendshape weights, FLAME parameters), so that
/// silence can hold them? Not for markers or EMA coils (positions).
inline bool zero_is_rest(const std::vector<std::string>& channels) {
  for (const auto& c : channels) {
    const bool blendshape = c.rfind("jaw", 0) == 0 || c.rfind("mouth", 0) == 0 ||
                            c.rfind("cheek", 0) == 0 || c.rfind("expr", 0) == 0 ||
                            c.rfind("tongue", 0) == 0;
    const bool point = c.size() > 2 && c[c.size() - 2] == '.' && c.rfind("jaw.", 0) != 0;
    if (!blendshape || point) return false;
  }
  return !channels.empty();
}

template <class Types>
SynthResult synth_part(const SynthJob& job) {
  SynthResult out;
  out.summary = visit_model_file<Types>(job.model_bytes, job.model_path, [&]<class M>(const M& m) {
    check_model_phones(m.info, job.model_path);
    const ModelInfo::Blend* dom = job.method == "ngram" || (job.method == "auto" && job.paper)
                                      ? nullptr
                                      : m.info.blend("dominance");
    if (job.method == "dominance" && !dom)
      throw OptionError(job.model_path +
                        ": --method dominance, but the model has no learned "
                        "dominance blend (coart learn --preset best makes one)");
    KeySetFile keys;
    if (job.keys == "model" || job.keys == "solved" || job.keys == "means") {
      const bool solved = job.keys != "means" && !job.paper;
      keys.key_set = KeySet::from_model(m.info, solved ? KeySet::Kind::solved : KeySet::Kind::means,
                                        dom ? "dominance" : "");
    } else {
      keys = read_key_set_json(job.keys, m.info);
    }
    const bool model_keys = job.keys == "model" || job.keys == "solved";
    // articulation: the model's calibrated default belongs to its dominance blend's keys
    const double art = job.articulation >= 0             ? job.articulation
                       : dom && model_keys && !job.paper ? dom->articulation
                                                         : 1.0;
    if (art != 1 || job.jaw != 1 || job.lips != 1) {
      Eigen::VectorXd g(static_cast<Eigen::Index>(keys.key_set.channels.size()));
      for (std::size_t c = 0; c < keys.key_set.channels.size(); ++c)
        g[static_cast<Eigen::Index>(c)] =
            art * (starts_with_ci(keys.key_set.channels[c], "jaw") ? job.jaw : job.lips);
      keys.key_set.articulate(g);
    }
    if (job.rest == "zero" || (job.rest == "auto" && job.keys != "means" &&
                               zero_is_rest(keys.key_set.channels) && model_keys)) {
      // silence holds the rig's neutral, not the capture's rest
      keys.key_set.set_rest(Eigen::VectorXd::Zero(keys.key_set.phone_keys.cols()));
    }
    for (const auto& [name, gain] : job.gains) try {
        keys.key_set.set_gain(name, gain, m.info);
      } catch (const OptionError& e) {
        throw OptionError("--gain " + std::string(e.what()).substr(7));
      }
    SynthOptions o;
    o.fps = job.fps;
    o.max_frames = job.max_frames;
    o.lag = job.lag_from_model ? m.info.lag : job.lag;
    if (job.paper) o.plan = PlanOptions::paper();
    if (dom) o.dominance = dom->dominance;
    out.animation = synthesize(m, job.phones, keys.key_set, o, keys.overrides);
    out.phones = m.info.phones;
    out.timed_phones = job.phones;
    if (m.info.key_shapes) try {
        out.visemes = oculus_viseme_keys(m.info);
      } catch (const OptionError&) {  // other viseme classes: no Oculus visemes
      }
    return nlohmann::json{{"frames", out.animation.times.size()},
                          {"fps", o.fps},
                          {"lag", o.lag},
                          {"samples", out.animation.samples},
                          {"channels", out.animation.channels.size()},
                          {"model", job.model_path},
                          {"keys", keys.key_set.source},
                          {"method", dom ? "dominance" : "ngram"},
                          {"articulation", art},
                          {"jaw", job.jaw},
                          {"lips", job.lips},
                          {"rest", keys.key_set.phone_keys.row(0).isZero() ? "zero" : "capture"},
                          {"unresolved_phones", keys.unresolved},
                          {"coverage",
                           {{"exact", out.animation.coverage[0]},
                            {"class", out.animation.coverage[1]},
                            {"pooled", out.animation.coverage[2]},
                            {"linear", out.animation.coverage[3]}}}};
  });
  return out;
}

}  // namespace coart::tool
