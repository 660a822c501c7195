// coart learn / sweep / info: learning a model from motion + alignment pairs, the degree sweep
// C(D), and what a model file holds (coart eval and cv: eval.cpp).
#include "tool.hpp"

#include <CLI/CLI.hpp>

#define COART_DETAIL_INSIDE
#include <coart/io/json.hpp>
#undef COART_DETAIL_INSIDE

#include <coart/eval/method_label.hpp>
#include <coart/io/recording_list.hpp>
#include <coart/learn/degree_sweep.hpp>
#include <coart/model/model_file.hpp>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <tuple>

namespace coart::tool {

Action add_learn(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("learn", "Learn a co-articulation model from motion + alignment pairs");
  auto o = std::make_shared<InputOptions>();
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  add_input_options(cmd, *o);
  cmd->add_option("--degree", o->recipe.degree, "Polynomial degree of the curves, 1..8")
      ->check(finite_range(model_degree_min, model_degree_max))
      ->capture_default_str();
  cmd->add_option("--key-ridge", o->recipe.key_ridge,
                  "Solve key shapes for each method's own blending (the learned curves, linear, "
                  "Cohen-Massaro, the learned dominance blend), pulled toward the phone means with "
                  "this ridge (frames' worth); default: chosen by 4-fold cross-validation over "
                  "time blocks of the training part; 0 = do not (the paper preset does not)")
      ->check(finite_non_negative());
  cmd->add_option("-o,--output", *out, "Model file to write")->required();
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  return [cmd, o, out, json]() {
    if (!cmd->parsed()) return -1;
    std::vector<std::string> inputs = o->motion;
    inputs.insert(inputs.end(), o->align.begin(), o->align.end());
    check_outputs_distinct(inputs, {*out});
    const Dataset ds = load_inputs(*o);
    nlohmann::json report;
    const double lag = resolve_lag(*o, ds, &report);
    const LearnJob job{&ds, lag, o->recipe, *out};
    nlohmann::json summary = learn_any(job);
    summary["output"] = *out;
    summary["lag_source"] = report["lag"]["source"];
    if (*json) {
      std::cout << dump_json(summary, 2) << "\n";
      return 0;
    }
    std::printf("wrote %s\n", out->c_str());
    std::printf("  lag         %.2f s (%s)\n", lag,
                report["lag"]["source"].get<std::string>().c_str());
    std::printf("  PCA         %d dims, %.1f%% of the variance of %zu channels\n",
                summary["pca_dims"].get<int>(), 100 * summary["pca_covered"].get<double>(),
                ds.channels.size());
    std::printf("  training    %u frames, %u phone samples\n",
                summary["training_frames"].get<unsigned>(),
                summary["training_phones"].get<unsigned>());
    for (const auto& ord : summary["orders"])
      std::printf("  order %d     %zu n-grams, %zu class n-grams, error %.4f\n",
                  ord["order"].get<int>(), ord["ngrams"].get<std::size_t>(),
                  ord["class_ngrams"].get<std::size_t>(), ord["error"].get<double>());
    std::printf("  C(%d)        %.4f (total fitting error of the degree-%d curves)\n",
                o->recipe.degree, summary["total_fitting_error"].get<double>(), o->recipe.degree);
    if (o->recipe.fits_blends())
      std::printf("  key shapes  phone means, and solved for each method (ridge %g%s)\n",
                  summary["key_ridge"].get<double>(),
                  summary.contains("key_ridge_search") ? ", cross-validated" : "");
    for (const auto& b : summary["blends"]) {
      if (b["linear"].get<bool>()) continue;
      const auto& th = b["theta"];
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& t : th)
        lo = std::min(lo, t.get<double>()), hi = std::max(hi, t.get<double>());
      std::printf("  %-36s dominance width theta %.1f..%.1f /s over %zu value(s)%s\n",
                  method_label(b["name"].get<std::string>()).c_str(), lo, hi, th.size(),
                  b["timing"].empty() ? "" : ", learned timing and undershoot");
    }
    if (summary.contains("dominance_exponent_search")) {
      const auto& e = summary["dominance_exponent_search"];
      std::printf("  exponent c  %s (held-out RMSE %.4f shared, %.4f per class)\n",
                  e["per_class"].get<bool>() ? "per class" : "shared",
                  e["rmse_shared"].get<double>(), e["rmse_per_class"].get<double>());
    }
    std::printf("  size        %zu bytes (%zu without key shapes, %.1f bytes per n-gram)\n",
                summary["bytes"].get<std::size_t>(),
                summary["bytes_without_key_shapes"].get<std::size_t>(),
                summary["bytes_per_ngram"].get<double>());
    return 0;
  };
}

Action add_sweep(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "sweep", "The degree sweep C(D): total fitting error per polynomial degree");
  auto o = std::make_shared<InputOptions>();
  auto degrees = std::make_shared<std::string>("1-8");
  auto json = std::make_shared<bool>(false);
  add_input_options(cmd, *o);
  cmd->add_option("--degrees", *degrees, "Degree range A-B within 1-8")->capture_default_str();
  cmd->add_flag("--json", *json, "Print JSON");
  return [cmd, o, degrees, json]() {
    if (!cmd->parsed()) return -1;
    int a = 0, b = 0;
    if (std::sscanf(degrees->c_str(), "%d-%d", &a, &b) != 2 || a < model_degree_min ||
        b > model_degree_max || a > b)
      throw OptionError("--degrees '" + *degrees + "': expected A-B within 1-8");
    const Dataset ds = load_inputs(*o);
    nlohmann::json report;
    const double lag = resolve_lag(*o, ds, &report);
    nlohmann::json rows = nlohmann::json::array();
    for (int d = a; d <= b; ++d) {  // the library's sweep_row, one part of the types per degree
      progress("degree " + std::to_string(d));
      LearnJob job{&ds, lag, o->recipe, ""};
      job.recipe.degree = d;
      const SweepRow s = sweep_any(job);
      rows.push_back({{"degree", d}, {"C", s.total_error}, {"bytes", s.bytes}});
    }
    progress_done();
    const int order = o->recipe.order;
    if (*json) {
      std::cout << nlohmann::json{{"lag", lag}, {"order", order}, {"sweep", rows}}.dump(2) << "\n";
      return 0;
    }
    std::printf("lag %.2f s, orders 2..%d\n degree  C(D)       bytes\n", lag, order);
    for (const auto& r : rows)
      std::printf(" %6d  %9.4f  %6zu\n", r["degree"].get<int>(), r["C"].get<double>(),
                  r["bytes"].get<std::size_t>());
    return 0;
  };
}

Action add_info(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "info", "What a model file holds: options, counts per order, size, lag, channels");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("model", *path, "Model file (.coart)")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", *json, "Print JSON");
  return [cmd, path, json]() {
    if (!cmd->parsed()) return -1;
    ModelJob job;
    job.load_model(*path);
    const nlohmann::json j = info_any(job);
    if (*json) {
      std::cout << dump_json(j, 2) << "\n";
      return 0;
    }
    std::printf("%s\n  degree %d, orders 2..%d, lambda %g, lag %.2f s, PCA %d dims (%.1f%%)\n",
                path->c_str(), job.degree, job.max_order, j["shrink"].get<double>(),
                j["lag"].get<double>(), j["pca_dims"].get<int>(),
                100 * j["pca_covered"].get<double>());
    if (j.contains("key_shapes") && j["key_shapes"]["normalized"] != "none")
      std::printf("  each recording centred on its %s (per-recording normalization)\n",
                  j["key_shapes"]["normalized"] == "rest" ? "rest pose" : "mean");
    for (const auto& ord : j["orders"])
      std::printf("  order %d: %zu n-grams, %zu class n-grams\n", ord["order"].get<int>(),
                  ord["ngrams"].get<std::size_t>(), ord["class_ngrams"].get<std::size_t>());
    std::printf("  %zu bytes (%zu without key shapes)\n", j["bytes"].get<std::size_t>(),
                j["bytes_without_key_shapes"].get<std::size_t>());
    if (!j["blends"].empty())
      std::printf("  blends fitted beside the curves (key-shape ridge %g):\n",
                  j["key_ridge"].get<double>());
    for (const auto& b : j["blends"]) {
      if (b["linear"].get<bool>()) {
        std::printf("    %-21s linear interpolation%s\n", b["name"].get<std::string>().c_str(),
                    b["solved_keys"].get<bool>() ? ", its own solved key shapes" : "");
        continue;
      }
      std::string line;
      for (const char* k : {"alpha", "theta", "c", "timing", "undershoot"}) {
        if (b[k].empty()) continue;
        line += std::string(" ") + k + "=";
        for (std::size_t i = 0; i < b[k].size(); ++i) {
          char v[32];
          std::snprintf(v, sizeof v, "%s%.3g", i ? "," : "", b[k][i].get<double>());
          line += v;
        }
      }
      if (b.contains("articulation") && b["articulation"].get<double>() != 1) {
        char v[48];
        std::snprintf(v, sizeof v, " articulation=%.3g", b["articulation"].get<double>());
        line += v;
      }
      std::printf("    %-21s%s\n", b["name"].get<std::string>().c_str(), line.c_str());
    }
    if (!j["blends"].empty() && !j["classes"].empty()) {
      std::string names;
      for (const auto& c : j["classes"]) names += " " + c.get<std::string>();
      std::printf("  (per-class values in the order of the viseme classes:%s)\n", names.c_str());
    }
    if (j.contains("channels")) {
      std::string names;
      for (const auto& c : j["channels"]) names += " " + c.get<std::string>();
      std::printf("  key shapes over %zu channels:%s\n", j["channels"].size(), names.c_str());
    }
    return 0;
  };
}

}  // namespace coart::tool
