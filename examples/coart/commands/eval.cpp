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

namespace {
/// The options of coart eval.
struct EvalArgs {
  std::string model, motion, align, range;
  std::string keys = "preset";
  std::string preset = "best";
  std::string aperture;
  bool json = false;
  std::vector<std::string> lists, folders;
  bool raw = false;
  std::string shapes = "auto";
};

/// What is scored: the model, and the held-out motion (--motion and --align) or set (--list,
/// --folder), with --raw-landmarks and --range.
void add_eval_input_options(CLI::App* cmd, EvalArgs& a) {
  cmd->add_option("--model", a.model, "Model file (.coart)")->required()->check(CLI::ExistingFile);
  auto* mo =
      cmd->add_option("--motion", a.motion, "Held-out motion file")->check(CLI::ExistingFile);
  auto* al = cmd->add_option("--align", a.align, "Its alignment")->check(CLI::ExistingFile);
  mo->needs(al);
  al->needs(mo);
  cmd->add_option("--list", a.lists,
                  "A held-out set: a list file of recordings, one a line: MOTION ALIGNMENT "
                  "[START:END]; scored as one (frame-weighted, the bootstrap resampling whole "
                  "recordings); repeatable")
      ->check(CLI::ExistingFile)
      ->excludes(mo);
  cmd->add_option("--folder", a.folders,
                  "A held-out set: a folder of recordings (motion + alignment of the same stem); "
                  "repeatable")
      ->check(CLI::ExistingDirectory)
      ->excludes(mo);
  add_raw_landmarks(cmd, a.raw);
  cmd->add_option("--range", a.range, "START:END seconds to score (alignment time), e.g. 39.9:51");
}

/// How it is scored: --keys, --preset, --aperture and --shapes.
void add_eval_scoring_options(CLI::App* cmd, EvalArgs& a) {
  cmd->add_option("--keys", a.keys,
                  "Key shapes: data (the model's phone means, every method), solved (every "
                  "method uses key shapes solved for its own blending; one the model has none "
                  "for keeps the means), oracle (each test phone's own sample); default: solved "
                  "under --preset best when the model has them, else data")
      ->check(CLI::IsMember({"data", "solved", "oracle"}));
  cmd->add_option("--preset", a.preset,
                  "Planning: paper (exact n-grams, unseen diphones linear) or best (class and "
                  "pooled back-off)")
      ->check(CLI::IsMember({"paper", "best"}))
      ->capture_default_str();
  cmd->add_option("--aperture", a.aperture,
                  "Lip aperture for the bilabial score, over the model's channels: a sum or "
                  "difference of channels with optional coefficients ('jawOpen - mouthClose', "
                  "'jaw.x') or dist(UPPER, LOWER) of two points; default by the channel names");
  cmd->add_option("--shapes", a.shapes,
                  "Distinct shapes also scored (distinct_fit, distinct_articulated): auto (the "
                  "bundled ARKit bounds for ARKit channels), distinct, learned (none), or a "
                  "bounds JSON file")
      ->capture_default_str();
}

/// The recordings of --list and --folder, read (progress on stderr), each within --range.
void read_held_out_set(const EvalArgs& a, EvalJob& job) {
  std::vector<RecordingPaths> set;
  for (const auto& l : a.lists)
    for (auto& r : read_recording_list(l)) set.push_back(std::move(r));
  for (const auto& d : a.folders)
    for (auto& r : find_recordings(d)) set.push_back(std::move(r));
  if (set.empty()) throw OptionError("eval: give --motion and --align, --list or --folder");
  for (std::size_t i = 0; i < set.size(); ++i) {
    progress("reading " + std::to_string(i + 1) + "/" + std::to_string(set.size()) + " " +
             set[i].motion);
    job.recordings.push_back(
        {read_motion_file(set[i].motion, a.raw), read_alignment(set[i].alignment),
         std::max(set[i].range_start, job.range_start), std::min(set[i].range_end, job.range_end)});
  }
  progress_done();
}

EvalJob eval_job(const EvalArgs& a) {
  EvalJob job;
  job.shapes = a.shapes;
  job.load_model(a.model);
  if (!a.range.empty()) std::tie(job.range_start, job.range_end) = parse_range(a.range);
  if (!a.motion.empty()) {
    job.motion = read_motion_file(a.motion, a.raw);
    job.phones = read_alignment(a.align);
  } else {
    read_held_out_set(a, job);
  }
  job.aperture = a.aperture;
  job.keys = a.keys;
  job.paper = a.preset == "paper";
  return job;
}

/// A number of eval JSON, NaN for null.
double number_or_nan(const nlohmann::json& x) { return x.is_number() ? x.get<double>() : NAN; }

/// " [LO, HI]", a method's 95% interval of score `k`; "" when it has none.
std::string interval_text(const nlohmann::json& m, const char* k, int digits = 4) {
  if (!m.contains("intervals") || m["intervals"][k].is_null()) return std::string();
  char b[64];
  std::snprintf(b, sizeof b, " [%.*f, %.*f]", digits, number_or_nan(m["intervals"][k]["lo"]),
                digits, number_or_nan(m["intervals"][k]["hi"]));
  return std::string(b);
}

/// The table of scores, a row a method shown (identical ones together), and what the columns
/// mean.
void print_eval_scores(const nlohmann::json& j, const std::string& preset) {
  std::printf("%zu frames, %zu phones, %s keys, %s planning, aperture %s\n",
              j["frames"].get<std::size_t>(), j["phones"].get<std::size_t>(),
              j["keys"].get<std::string>().c_str(), preset.c_str(),
              j["aperture"].get<std::string>().c_str());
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
    std::snprintf(rm, sizeof rm, "%.4f%s", m["rmse"].get<double>(),
                  interval_text(m, "rmse").c_str());
    std::snprintf(co, sizeof co, "%.3f%s", m["corr"].get<double>(),
                  interval_text(m, "corr", 3).c_str());
    std::string marks;
    if (j.value("synthesis", "") == id) marks += "  <- synthesis";
    if (j.value("best", "") == id) marks += "  <- best RMSE";
    std::printf("  %-*s %-6s %-25s %-23s %-8.4f %-6.2f %3.0f%%%s\n", static_cast<int>(width),
                shown_label(methods, id).c_str(), m["keys"].get<std::string>().c_str(), rm, co,
                m["bilabial"].get<double>(), number_or_nan(m["range_ratio"]),
                100 * number_or_nan(m["closure_hit_rate"]), marks.c_str());
  }
  std::printf(
      "  RMSE: root-mean-square error against the capture (channel units; lower is better);\n"
      "  correlation: with the capture, per channel, averaged (higher is better); bilabial: the\n"
      "  lip aperture error at P, B and M; range: the prediction's standard deviation over the\n"
      "  capture's (1 = as much motion); closures: the share of P, B and M whose lips close;\n"
      "  keys: the key shapes a method blends (solved: solved for its own blending; data: the\n"
      "  phone means; oracle: each phone's own frame); [95%%]: paired bootstrap intervals.\n");
}

/// The notes on the methods, wrapped at 100 columns.
void print_eval_notes(const nlohmann::json& j) {
  for (const auto& n : method_notes(j)) {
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
}

/// The paired differences between methods (each shown once), when eval JSON has them.
void print_eval_differences(const nlohmann::json& j) {
  if (!j.contains("differences")) return;
  const auto& methods = j["methods"];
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
                static_cast<int>(diff_width), what.c_str(), number_or_nan(d["rmse"]["estimate"]),
                number_or_nan(d["rmse"]["lo"]), number_or_nan(d["rmse"]["hi"]),
                number_or_nan(d["corr"]["estimate"]), number_or_nan(d["corr"]["lo"]),
                number_or_nan(d["corr"]["hi"]));
  }
}

/// How the paper's n-gram curves covered the segments scored.
void print_eval_coverage(const nlohmann::json& j) {
  const auto& c = j["coverage"];
  std::printf(
      "  segments of the paper's n-gram curves: %.0f%% exact n-grams (these phones seen in "
      "training),\n    %.0f%% viseme-class n-grams, %.0f%% pooled curves (all n-grams of an "
      "order), %.0f%% linear (no curve)\n",
      100 * c["exact"].get<double>(), 100 * c["class"].get<double>(),
      100 * c["pooled"].get<double>(), 100 * c["linear"].get<double>());
}

int run_eval_command(const EvalArgs& a) {
  const nlohmann::json j = run_eval(eval_job(a));
  if (a.json) {
    std::cout << dump_json(j) << "\n";
    return 0;
  }
  print_eval_scores(j, a.preset);
  print_eval_notes(j);
  print_eval_differences(j);
  print_eval_coverage(j);
  return 0;
}
}  // namespace

Action add_eval(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval", "Score a model on held-out motion beside the linear and Cohen-Massaro baselines");
  auto a = std::make_shared<EvalArgs>();
  add_eval_input_options(cmd, *a);
  add_eval_scoring_options(cmd, *a);
  cmd->add_flag("--json", a->json, "Print exactly one JSON object");
  return [=]() {
    if (!cmd->parsed()) return -1;
    return run_eval_command(*a);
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

namespace {
/// The options of coart cv.
struct CvArgs {
  InputOptions inputs;
  int folds = 4;
  bool by_take = false, json = false;
};

/// The folds: --by-take, take i in fold i % k (k = --folds when given, else one take a fold up to
/// 10); else each take cut into --folds contiguous time blocks. With the dataset, lag, planning
/// and distinct shapes of the options.
CrossValidateOptions cv_options(CLI::App* cmd, const CvArgs& a,
                                const std::vector<TakeInput>& takes) {
  CrossValidateOptions co;
  co.by_take = a.by_take;
  co.folds = !a.by_take || cmd->get_option("--folds")->count() > 0 ? a.folds : 10;
  co.dataset = dataset_options(a.inputs);
  co.lag = given_lag(a.inputs);
  co.paper = a.inputs.preset == "paper";
  const MotionTrack& first = takes.front().motion;
  co.eval.shapes = eval_shapes("auto", co.dataset.channels.empty()
                                           ? first.channels
                                           : select_channels(first, co.dataset.channels).channels);
  return co;
}

/// What each held-out block is: a fold of whole takes, or a stretch of one take.
void print_cv_blocks(const nlohmann::json& rows) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    if (row.contains("takes"))
      std::printf("  block %zu: fold %d, %zu take%s\n", i + 1, row["fold"].get<int>(),
                  row["takes"].size(), row["takes"].size() == 1 ? "" : "s");
    else
      std::printf("  block %zu: take %zu, %.1f-%.1f s\n", i + 1, row["take"].get<std::size_t>(),
                  row["start"].get<double>(), row["end"].get<double>());
  }
}

/// A row a method: its RMSE / correlation in each block and their frame-weighted mean.
void print_cv_table(const nlohmann::json& j, const CrossValidation& cv) {
  const nlohmann::json& rows = j["folds"];
  const nlohmann::json& mean = j["mean"];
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
}

int run_cv(CLI::App* cmd, CvArgs& a) {
  const std::vector<TakeInput> takes = read_takes(a.inputs);
  if (a.by_take && takes.size() < 2) throw OptionError("--by-take needs two recordings or more");
  check_recipe(a.inputs.recipe);
  const CrossValidation cv = cross_validate_any(takes, a.inputs.recipe, cv_options(cmd, a, takes));
  nlohmann::json j = cross_validation_json(cv, a.by_take);
  j["preset"] = a.inputs.preset;
  if (a.json) {
    std::cout << dump_json(j, 2) << "\n";
    return 0;
  }
  std::printf("%d folds (%s), %s preset; RMSE / correlation of each held-out block\n", cv.folds,
              a.by_take ? "whole takes" : "contiguous time blocks", a.inputs.preset.c_str());
  print_cv_blocks(j["folds"]);
  print_cv_table(j, cv);
  std::printf(
      "  (RMSE: root-mean-square error against the capture, lower is better; correlation:\n"
      "  with the capture, per channel, averaged)\n");
  return 0;
}
}  // namespace

Action add_cv(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "cv",
      "k-fold cross-validation over contiguous time blocks: learn on the other blocks, score "
      "each held-out block beside the baselines");
  auto a = std::make_shared<CvArgs>();
  InputOptions& o = a->inputs;
  add_input_options(cmd, o);
  cmd->add_option("--degree", o.recipe.degree, "Polynomial degree of the curves, 1..8")
      ->check(finite_range(model_degree_min, model_degree_max))
      ->capture_default_str();
  cmd->add_option("--key-ridge", o.recipe.key_ridge, "As for learn (default: cross-validated)")
      ->check(finite_non_negative());
  cmd->add_option("--folds", a->folds,
                  "Folds: contiguous time blocks per take, or with --by-take "
                  "groups of takes")
      ->check(finite_range(2, 50))
      ->capture_default_str();
  cmd->add_flag("--by-take", a->by_take,
                "Hold out whole takes instead: take i in fold i % --folds (without --folds one "
                "take a fold, at most 10 folds); needs two takes or more");
  cmd->add_flag("--json", a->json, "Print JSON");
  return [cmd, a]() {
    if (!cmd->parsed()) return -1;
    return run_cv(cmd, *a);
  };
}

}  // namespace coart::tool
