// coart eval / cv: scoring a model on held-out motion beside the baselines, and k-fold
// cross-validation over time blocks.
#include "tool.hpp"

#include <CLI/CLI.hpp>

#define COART_DETAIL_INSIDE
#include <coart/io/json.hpp>
#undef COART_DETAIL_INSIDE

#include <coart/app/cross_validation.hpp>
#include <coart/app/cross_validation_json.hpp>
#include <coart/core/text.hpp>
#include <coart/eval/evaluate.hpp>
#include <coart/eval/method_label.hpp>
#include <coart/io/eval_json.hpp>
#include <coart/io/read.hpp>
#include <coart/io/recording_list.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <tuple>

namespace coart::tool {

Action add_eval(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval", "Score a model on held-out motion beside the linear and Cohen-Massaro baselines");
  auto model = std::make_shared<std::string>();
  auto motion = std::make_shared<std::string>();
  auto align = std::make_shared<std::string>();
  auto range = std::make_shared<std::string>();
  auto keys = std::make_shared<std::string>("preset");
  auto preset = std::make_shared<std::string>("best");
  auto aperture = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("--model", *model, "Model file (.coart)")->required()->check(CLI::ExistingFile);
  auto lists = std::make_shared<std::vector<std::string>>();
  auto folders = std::make_shared<std::vector<std::string>>();
  auto raw = std::make_shared<bool>(false);
  auto* mo = cmd->add_option("--motion", *motion, "Held-out motion file")->check(CLI::ExistingFile);
  auto* al = cmd->add_option("--align", *align, "Its alignment")->check(CLI::ExistingFile);
  mo->needs(al);
  al->needs(mo);
  cmd->add_option("--list", *lists,
                  "A held-out set: a list file of recordings, one a line: MOTION ALIGNMENT "
                  "[START:END]; scored as one (frame-weighted, the bootstrap resampling whole "
                  "recordings); repeatable")
      ->check(CLI::ExistingFile)
      ->excludes(mo);
  cmd->add_option("--folder", *folders,
                  "A held-out set: a folder of recordings (motion + alignment of the same stem); "
                  "repeatable")
      ->check(CLI::ExistingDirectory)
      ->excludes(mo);
  add_raw_landmarks(cmd, *raw);
  cmd->add_option("--range", *range, "START:END seconds to score (alignment time), e.g. 39.9:51");
  cmd->add_option("--keys", *keys,
                  "Key shapes: data (the model's phone means, every method), solved (every "
                  "method uses key shapes solved for its own blending; one the model has none "
                  "for keeps the means), oracle (each test phone's own sample); default: solved "
                  "under --preset best when the model has them, else data")
      ->check(CLI::IsMember({"data", "solved", "oracle"}));
  cmd->add_option("--preset", *preset,
                  "Planning: paper (exact n-grams, unseen diphones linear) or best (class and "
                  "pooled back-off)")
      ->check(CLI::IsMember({"paper", "best"}))
      ->capture_default_str();
  cmd->add_option("--aperture", *aperture,
                  "Lip aperture for the bilabial score, over the model's channels: a sum or "
                  "difference of channels with optional coefficients ('jawOpen - mouthClose', "
                  "'jaw.x') or dist(UPPER, LOWER) of two points; default by the channel names");
  auto shapes = std::make_shared<std::string>("auto");
  cmd->add_option("--shapes", *shapes,
                  "Distinct shapes also scored (distinct_fit, distinct_articulated): auto (the "
                  "bundled ARKit bounds for ARKit channels), distinct, learned (none), or a "
                  "bounds JSON file")
      ->capture_default_str();
  cmd->add_flag("--json", *json, "Print exactly one JSON object");
  return [=]() {
    if (!cmd->parsed()) return -1;
    EvalJob job;
    job.shapes = *shapes;
    job.load_model(*model);
    if (!range->empty()) std::tie(job.range_start, job.range_end) = parse_range(*range);
    if (!motion->empty()) {
      job.motion = read_motion_file(*motion, *raw);
      job.phones = read_alignment(*align);
    } else {
      std::vector<RecordingPaths> set;
      for (const auto& l : *lists)
        for (auto& r : read_recording_list(l)) set.push_back(std::move(r));
      for (const auto& d : *folders)
        for (auto& r : find_recordings(d)) set.push_back(std::move(r));
      if (set.empty()) throw OptionError("eval: give --motion and --align, --list or --folder");
      for (std::size_t i = 0; i < set.size(); ++i) {
        progress("reading " + std::to_string(i + 1) + "/" + std::to_string(set.size()) + " " +
                 set[i].motion);
        job.recordings.push_back({read_motion_file(set[i].motion, *raw),
                                  read_alignment(set[i].alignment),
                                  std::max(set[i].range_start, job.range_start),
                                  std::min(set[i].range_end, job.range_end)});
      }
      progress_done();
    }
    job.aperture = *aperture;
    job.keys = *keys;
    job.paper = *preset == "paper";
    const nlohmann::json j = run_eval(job);
    if (*json) {
      std::cout << dump_json(j) << "\n";
      return 0;
    }
    std::printf("%zu frames, %zu phones, %s keys, %s planning, aperture %s\n",
                j["frames"].get<std::size_t>(), j["phones"].get<std::size_t>(),
                j["keys"].get<std::string>().c_str(), preset->c_str(),
                j["aperture"].get<std::string>().c_str());
    auto num = [](const nlohmann::json& x) { return x.is_number() ? x.get<double>() : NAN; };
    auto ci = [&](const nlohmann::json& m, const char* k, int digits = 4) {
      if (!m.contains("intervals") || m["intervals"][k].is_null()) return std::string();
      char b[64];
      std::snprintf(b, sizeof b, " [%.*f, %.*f]", digits, num(m["intervals"][k]["lo"]), digits,
                    num(m["intervals"][k]["hi"]));
      return std::string(b);
    };
    const auto& methods = j["methods"];
    std::vector<std::string> shown;  // each method once (identical ones together)
    for (const auto& id : method_order(methods))
      if (!methods[id].contains("same_as")) shown.push_back(id);
    std::size_t width = 6;
    for (const auto& id : shown) width = std::max(width, shown_label(methods, id).size());
    std::printf("  %-*s %-6s %-25s %-23s %-8s %-6s %s\n", static_cast<int>(width), "method", "keys",
                "RMSE [95% interval]", "correlation [95%]", "bilabial", "range", "closures");
    for (const auto& id : shown) {
      const auto& m = methods[id];
      char rm[64], co[64];
      std::snprintf(rm, sizeof rm, "%.4f%s", m["rmse"].get<double>(), ci(m, "rmse").c_str());
      std::snprintf(co, sizeof co, "%.3f%s", m["corr"].get<double>(), ci(m, "corr", 3).c_str());
      std::string marks;
      if (j.value("synthesis", "") == id) marks += "  <- synthesis";
      if (j.value("best", "") == id) marks += "  <- best RMSE";
      std::printf("  %-*s %-6s %-25s %-23s %-8.4f %-6.2f %3.0f%%%s\n", static_cast<int>(width),
                  shown_label(methods, id).c_str(), m["keys"].get<std::string>().c_str(), rm, co,
                  m["bilabial"].get<double>(), num(m["range_ratio"]),
                  100 * num(m["closure_hit_rate"]), marks.c_str());
    }
    std::printf(
        "  RMSE: root-mean-square error against the capture (channel units; lower is better);\n"
        "  correlation: with the capture, per channel, averaged (higher is better); bilabial: the\n"
        "  lip aperture error at P, B and M; range: the prediction's standard deviation over the\n"
        "  capture's (1 = as much motion); closures: the share of P, B and M whose lips close;\n"
        "  keys: the key shapes a method blends (solved: solved for its own blending; data: the\n"
        "  phone means; oracle: each phone's own frame); [95%%]: paired bootstrap intervals.\n");
    for (const auto& n : method_notes(j)) {  // wrapped at 100 columns
      std::string line = "  note:";
      for (const auto& word : split(n, " ", false)) {
        if (line.size() + 1 + word.size() > 100) {
          std::printf("%s\n", line.c_str());
          line = "   ";
        }
        line += " " + std::string(word);
      }
      std::printf("%s\n", line.c_str());
    }
    if (j.contains("differences")) {
      const auto& b = j["bootstrap"];
      const std::string unit =
          b["unit"] == "recording"
              ? std::to_string(b["blocks"].get<std::size_t>()) + " recordings resampled"
              : format_number(b["block_seconds"].get<double>()) + " s blocks";
      std::printf("  differences, first minus second (paired bootstrap, %.0f%%, %s):\n",
                  100 * b["level"].get<double>(), unit.c_str());
      std::size_t diff_width = 0;
      for (const auto& [name, d] : j["differences"].items()) {
        const auto dash = name.find(" - ");
        if (dash != std::string::npos)
          diff_width = std::max(diff_width, method_label(name.substr(0, dash)).size() + 3 +
                                                method_label(name.substr(dash + 3)).size());
      }
      for (const auto& [name, d] : j["differences"].items()) {
        if (d["rmse"].is_null()) continue;
        const auto dash = name.find(" - ");
        if (dash == std::string::npos) continue;
        const std::string a = name.substr(0, dash), z = name.substr(dash + 3);
        if (!methods.contains(a) || !methods.contains(z) || methods[a].contains("same_as") ||
            methods[z].contains("same_as"))
          continue;  // an identical method is shown once
        const std::string what = method_label(a) + " - " + method_label(z);
        std::printf("    %-*s RMSE %+.4f [%+.4f, %+.4f]   correlation %+.3f [%+.3f, %+.3f]\n",
                    static_cast<int>(diff_width), what.c_str(), num(d["rmse"]["estimate"]),
                    num(d["rmse"]["lo"]), num(d["rmse"]["hi"]), num(d["corr"]["estimate"]),
                    num(d["corr"]["lo"]), num(d["corr"]["hi"]));
      }
    }
    const auto& c = j["coverage"];
    std::printf(
        "  segments of the paper's n-gram curves: %.0f%% exact n-grams (these phones seen in "
        "training),\n    %.0f%% viseme-class n-grams, %.0f%% pooled curves (all n-grams of an "
        "order), %.0f%% linear (no curve)\n",
        100 * c["exact"].get<double>(), 100 * c["class"].get<double>(),
        100 * c["pooled"].get<double>(), 100 * c["linear"].get<double>());
    return 0;
  };
}

}  // namespace coart::tool

namespace coart::tool {

std::string method_colour(const std::string& id) {
  static const std::map<std::string, std::string> colours = {
      {"truth", "#111111"},
      {"dominance_articulated", "#d62728"},
      {"distinct_articulated", "#ff9896"},
      {"distinct_fit", "#ffbb78"},
      {"dominance", "#ff7f0e"},
      {"learned", "#1f77b4"},
      {"linear", "#2ca02c"},
      {"cohen_massaro", "#9467bd"},
      {"cohen_massaro_shared", "#8c564b"},
      {"dominance_context", "#bcbd22"},
      {"learned_context", "#17becf"},
      {"linear_context", "#7f7f7f"},
      {"cohen_massaro_context", "#e377c2"},
      {"cohen_massaro_shared_context", "#393b79"}};
  const auto it = colours.find(id);
  return it != colours.end() ? it->second : "#637939";
}

std::string shown_label(const nlohmann::json& methods, const std::string& id) {
  auto label = [&](const std::string& m) {
    return methods.contains(m) && methods[m].contains("label")
               ? methods[m]["label"].get<std::string>()
               : method_label(m);
  };
  std::string s = label(id);
  for (const auto& other : method_order(methods))
    if (methods[other].value("same_as", "") == id) s += " = " + label(other);
  return s;
}

std::vector<std::string> method_notes(const nlohmann::json& eval) {
  const auto& methods = eval["methods"];
  std::vector<std::string> notes;
  for (const auto& id : method_order(methods)) {
    const std::string same = methods[id].value("same_as", "");
    if (same.empty()) continue;
    std::string n = method_label(id) + " predicts exactly what " + method_label(same) +
                    " does (the same frames), so it is shown once";
    if (id == "cohen_massaro" && same == "dominance")
      n += ": of what the learned blend may add to Cohen-Massaro's per-class dominance (a "
           "per-class exponent, target timing, duration undershoot), cross-validation on the "
           "training data kept nothing, so the learned blend is that baseline at full strength";
    notes.push_back(n + ".");
  }
  if (eval.contains("synthesis") && eval["keys"] != "solved")
    notes.push_back(
        "synthesis uses the model's key shapes solved for its blending where it has "
        "them; these rows use " +
        eval["keys"].get<std::string>() + " keys.");
  return notes;
}

}  // namespace coart::tool

namespace coart::tool {

Action add_cv(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "cv",
      "k-fold cross-validation over contiguous time blocks: learn on the other blocks, score "
      "each held-out block beside the baselines");
  auto o = std::make_shared<InputOptions>();
  auto folds = std::make_shared<int>(4);
  auto by_take = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  add_input_options(cmd, *o);
  cmd->add_option("--degree", o->recipe.degree, "Polynomial degree of the curves, 1..8")
      ->check(finite_range(model_degree_min, model_degree_max))
      ->capture_default_str();
  cmd->add_option("--key-ridge", o->recipe.key_ridge, "As for learn (default: cross-validated)")
      ->check(finite_non_negative());
  cmd->add_option("--folds", *folds,
                  "Folds: contiguous time blocks per take, or with --by-take "
                  "groups of takes")
      ->check(finite_range(2, 50))
      ->capture_default_str();
  cmd->add_flag("--by-take", *by_take,
                "Hold out whole takes instead: take i in fold i % --folds (without --folds one "
                "take a fold, at most 10 folds); needs two takes or more");
  cmd->add_flag("--json", *json, "Print JSON");
  return [cmd, o, folds, by_take, json]() {
    if (!cmd->parsed()) return -1;
    const std::vector<TakeInput> takes = read_takes(*o);
    if (*by_take && takes.size() < 2) throw OptionError("--by-take needs two recordings or more");
    check_recipe(o->recipe);
    // --by-take: take i in fold i % k (k = --folds when given, else one take a fold up to 10);
    // else each take cut into --folds contiguous time blocks
    CrossValidateOptions co;
    co.by_take = *by_take;
    co.folds = !*by_take || cmd->get_option("--folds")->count() > 0 ? *folds : 10;
    co.dataset = dataset_options(*o);
    co.lag = given_lag(*o);
    co.paper = o->preset == "paper";
    const MotionTrack& first = takes.front().motion;
    co.eval.shapes = eval_shapes(
        "auto", co.dataset.channels.empty() ? first.channels
                                            : select_channels(first, co.dataset.channels).channels);
    const CrossValidation cv = cross_validate_any(takes, o->recipe, co);
    nlohmann::json j = cross_validation_json(cv, *by_take);
    j["preset"] = o->preset;
    const nlohmann::json& rows = j["folds"];
    const nlohmann::json& mean = j["mean"];
    const int k = cv.folds;
    if (*json) {
      std::cout << dump_json(j, 2) << "\n";
      return 0;
    }
    std::printf("%d folds (%s), %s preset; RMSE / correlation of each held-out block\n", k,
                *by_take ? "whole takes" : "contiguous time blocks", o->preset.c_str());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& row = rows[i];
      if (row.contains("takes"))
        std::printf("  block %zu: fold %d, %zu take%s\n", i + 1, row["fold"].get<int>(),
                    row["takes"].size(), row["takes"].size() == 1 ? "" : "s");
      else
        std::printf("  block %zu: take %zu, %.1f-%.1f s\n", i + 1, row["take"].get<std::size_t>(),
                    row["start"].get<double>(), row["end"].get<double>());
    }
    std::size_t width = 6;
    const std::vector<std::string> order = method_order(mean);
    for (const auto& id : order) width = std::max(width, method_label(id).size());
    std::printf("  %-*s", static_cast<int>(width), "method");
    for (std::size_t i = 0; i < rows.size(); ++i) std::printf("  block %-6zu", i + 1);
    std::printf("  mean (frame-weighted)\n");
    bool partial = false;
    for (const auto& id : order) {
      std::printf("  %-*s", static_cast<int>(width), method_label(id).c_str());
      for (const auto& row : rows) {
        if (!row["methods"].contains(id)) {
          std::printf("  %-12s", "-");
          continue;
        }
        const auto& m = row["methods"][id];
        std::printf("  %.4f/%.3f", m["rmse"].get<double>(), m["corr"].get<double>());
      }
      const bool part = mean[id]["frames"].get<double>() < static_cast<double>(cv.frames);
      partial = partial || part;
      std::printf("  %.4f/%.3f%s\n", mean[id]["rmse"].get<double>(), mean[id]["corr"].get<double>(),
                  part ? " *" : "");
    }
    if (partial)
      std::printf(
          "  * over the blocks that score it only (its fold models lack it elsewhere): not\n"
          "    comparable with the other means\n");
    std::printf(
        "  (RMSE: root-mean-square error against the capture, lower is better; correlation:\n"
        "  with the capture, per channel, averaged)\n");
    return 0;
  };
}

}  // namespace coart::tool
