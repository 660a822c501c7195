// `coart learn`, `sweep` and `info` for every model type: the tool's functions that take a model
// type are one a source (models/learn.cpp, models/eval.cpp, models/synth.cpp), so that they build
// in parallel and the types of one function share their instantiations. visit_model_type /
// visit_model_file pick the type at run time; the library's own functions come compiled from
// coart::precompiled, what is instantiated here is the tool's glue.
#include "tool.hpp"

#include <coart/app/cross_validate.hpp>
#include <coart/app/learn_model.hpp>
#include <coart/io/model_json.hpp>
#include <coart/learn/degree_sweep.hpp>
#include <coart/model/visit_model_file.hpp>
#include <coart/model/visit_model_type.hpp>

namespace coart::tool {
namespace {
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
    if (!m.info.key_shapes->context.empty())
      j["context_keys"] = {{"lambda", m.info.key_shapes->context.shrink},
                           {"contexts", m.info.key_shapes->context.keys.size()}};
  }
  return j;
}

LearnOptions learn_options_with_progress(const LearnRecipe& r) {
  LearnOptions o = learn_options(r);
  o.progress = [](int order, std::size_t done, std::size_t total) {
    progress("learning order " + std::to_string(order) + ": " + std::to_string(done) + "/" +
             std::to_string(total) + " pieces");
  };
  return o;
}

/// A (value, RMSE) search as JSON rows {name: value or "none" for infinity, rmse}.
nlohmann::json search_json(const std::vector<std::pair<double, double>>& search, const char* name) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [v, e] : search)
    rows.push_back(
        {{name, std::isinf(v) ? nlohmann::json("none") : nlohmann::json(v)}, {"rmse", e}});
  return rows;
}

/// The size of the model's file with the curves alone (no keys, no blends).
template <class M>
std::size_t curve_bytes(const M& m) {
  M bare = m;
  bare.info.key_shapes.reset();
  bare.info.blends.clear();
  return model_to_bytes(bare).size();
}
}  // namespace

void check_recipe(const LearnRecipe& r) {
  if (r.fits_blends()) try {  // an unknown --dominance feature before any work
      (void)blend_fit_options(r);
    } catch (const OptionError& e) {  // "coart: dominance '...': ..."
      throw OptionError("--" + std::string(e.what()).substr(7));
    }
}

nlohmann::json learn_any(const LearnJob& job) {
  check_recipe(job.recipe);
  return visit_model_type(job.recipe.degree, job.recipe.order, [&]<class M>() {
    const LearnProgress say{[](const std::string& what) { progress(what); },
                            [] { progress_done(); }};
    const auto [m, report] = learn_model<M>(*job.dataset, job.lag, job.recipe, say);
    const std::string bytes = model_to_bytes(m);
    if (!job.out.empty()) write_file_atomically(job.out, bytes);
    nlohmann::json j = describe(m, bytes.size());
    j["bytes_without_key_shapes"] = curve_bytes(m);
    if (!report.key_ridge_search.ridges.empty())
      j["key_ridge_search"] = {{"ridges", report.key_ridge_search.ridges},
                               {"rmse", report.key_ridge_search.rmse}};
    if (const auto& x = report.dominance_exponent)
      j["dominance_exponent_search"] = {{"rmse_shared", x->rmse_shared},
                                        {"rmse_per_class", x->rmse_per_class},
                                        {"per_class", x->per_class}};
    if (report.context_tried) {
      nlohmann::json context = {{"search", search_json(report.context_shrink_search, "lambda")}};
      if (std::isfinite(report.context_shrink)) {
        context["lambda"] = report.context_shrink;
        context["contexts"] = report.contexts;
        if (report.context_solve_tried) {
          context["solve"] = search_json(report.context_solve.search, "ridge");
          context["solved"] = report.context_solve.solved;
          if (report.context_solve.solved) context["ridge"] = report.context_solve.ridge;
        }
      }
      j["context_keys"] = context;
    }
    return j;
  });
}

CrossValidation cross_validate_any(const std::vector<TakeInput>& takes, const LearnRecipe& recipe,
                                   const CrossValidateOptions& o) {
  return visit_model_type(recipe.degree, recipe.order, [&]<class M>() {
    const LearnProgress say{[](const std::string& what) { progress(what); },
                            [] { progress_done(); }};
    return cross_validate<M>(takes, recipe, o, say);
  });
}

SweepRow sweep_any(const LearnJob& job) {
  return visit_model_type(job.recipe.degree, job.recipe.order, [&]<class M>() {
    return sweep_row<M>(job.dataset->utterances(job.lag), learn_options_with_progress(job.recipe),
                        [](SweepRow& row, const M& m) { row.bytes = model_to_bytes(m).size(); });
  });
}

nlohmann::json info_any(const ModelJob& job) {
  return visit_model_file(job.model_bytes, job.model_path, [&]<class M>(const M& m) {
    require_phone_set(m.info.phones, PhoneSet::arpabet(), "ARPAbet", Location{job.model_path});
    M bare = m;
    bare.info.key_shapes.reset();
    for (auto& b : bare.info.blends) b.keys.resize(0, 0);
    nlohmann::json j = describe(m, job.model_bytes.size());
    j["bytes_without_key_shapes"] = model_to_bytes(bare).size();
    j["file"] = job.model_path;
    return j;
  });
}

}  // namespace coart::tool
