// coart learn / sweep / info: learning a model from motion + alignment pairs, the degree sweep
// C(D), and what a model file holds.
#include "commands.hpp"

#include <coart/io/read.hpp>
#include <coart/learn/lag.hpp>
#include <coart/model/model_file.hpp>

#include <unistd.h>
#include <cstdio>
#include <iostream>
#include <memory>
#include <tuple>

namespace coart::tool {

/// "START:END" seconds; either side may be empty (open).
std::pair<double, double> parse_range(const std::string& r) {
  const auto colon = r.find(':');
  double a = -INFINITY, b = INFINITY;
  if (colon == std::string::npos ||
      (colon > 0 && !detail::try_parse_double(r.substr(0, colon), a)) ||
      (colon + 1 < r.size() && !detail::try_parse_double(r.substr(colon + 1), b)) || !(a < b))
    throw OptionError("--range '" + r + "': expected START:END seconds with START < END");
  return {a, b};
}

namespace {
bool stderr_is_terminal() {
  static const bool tty = isatty(2) != 0;
  return tty;
}
}  // namespace

void progress(const std::string& message) {
  if (stderr_is_terminal()) std::fprintf(stderr, "\r\033[Kcoart: %s", message.c_str());
}
void progress_done() {
  if (stderr_is_terminal()) std::fprintf(stderr, "\r\033[K");
}

void add_input_options(CLI::App* cmd, InputOptions& o) {
  o.cmd = cmd;
  cmd->add_option("--motion", o.motion,
                  "Motion file (.json .csv .trc .c3d .ema .est .npy .npz); repeat, one per --align")
      ->required();
  cmd->add_option("--align", o.align, "Alignment of the motion before it (.TextGrid .lab ...)")
      ->required();
  cmd->add_option(
      "--range", o.range,
      "START:END seconds of the input pair before it to use (alignment time), e.g. 0:39.9");
  cmd->add_option("--channels", o.channels,
                  "Channel name patterns (default: ARKit mouth channels; expr*,jaw.* for FLAME)")
      ->capture_default_str();
  cmd->add_option("--lag", o.lag,
                  "Motion-behind-audio lag in seconds, or 'auto' (search -0.3..0.3 s)")
      ->capture_default_str();
  cmd->add_option("--dims", o.dims, "PCA dimensions K (default: by --variance)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--variance", o.variance, "PCA variance fraction to cover")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  cmd->add_option("--order", o.order, "Highest n-gram order, 2..4")
      ->check(CLI::Range(2, 4))
      ->capture_default_str();
  cmd->add_option("--shrink", o.shrink,
                  "Shrinkage lambda toward parent curves (0 = the paper; default by --preset)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--preset", o.preset,
                  "paper: lambda 0 (the paper's curves); best: lambda 5, the best measured "
                  "(docs/evaluation.md). "
                  "An explicit --shrink wins")
      ->check(CLI::IsMember({"paper", "best"}))
      ->capture_default_str();
}

Dataset load_inputs(InputOptions& o) {
  if (o.cmd->count("--shrink") == 0) o.shrink = o.preset == "paper" ? 0.0 : 5.0;
  if (o.motion.size() != o.align.size())
    throw OptionError(std::to_string(o.motion.size()) + " --motion files for " +
                      std::to_string(o.align.size()) + " --align files: give them in pairs");
  // --range belongs to the pair given before it: walk the options in command-line order
  std::vector<std::pair<double, double>> ranges(o.motion.size(), {-INFINITY, INFINITY});
  std::size_t pairs = 0, next_range = 0;
  for (const CLI::Option* opt : o.cmd->parse_order()) {
    if (opt->get_name() == "--align") ++pairs;
    if (opt->get_name() == "--range") {
      if (pairs == 0) throw OptionError("--range comes before any --motion/--align pair");
      ranges[pairs - 1] = parse_range(o.range.at(next_range++));
    }
  }
  std::vector<TakeInput> takes;
  for (std::size_t i = 0; i < o.motion.size(); ++i) {
    progress("reading " + o.motion[i]);
    TakeInput t{read_motion_file(o.motion[i]), read_alignment(o.align[i]), ranges[i].first,
                ranges[i].second};
    takes.push_back(std::move(t));
  }
  if (o.cmd->count("--channels") == 0) o.channels = default_channels(takes.front().motion);
  DatasetOptions d;
  d.channels = o.channels;
  d.pca.dims = o.dims;
  d.pca.variance = o.variance;
  progress("PCA");
  Dataset ds = build_dataset(takes, d);
  progress_done();
  return ds;
}

double resolve_lag(const InputOptions& o, const Dataset& ds, nlohmann::json* report) {
  if (o.lag != "auto") {
    double lag;
    if (!detail::try_parse_double(o.lag, lag) || std::abs(lag) > 5)
      throw OptionError("--lag '" + o.lag + "': expected seconds (|lag| <= 5) or 'auto'");
    if (report) (*report)["lag"] = {{"value", lag}, {"source", "given"}};
    return lag;
  }
  LagOptions lo;
  lo.learn.shrink = o.shrink;
  progress("searching the lag in -0.3..0.3 s");
  const LagSearch s = estimate_lag<Model<Degree<3>, MaxOrder<2>>>(ds, lo);
  progress_done();
  if (report)
    (*report)["lag"] = {{"value", s.best},
                        {"source", "auto"},
                        {"criterion", "resynthesis"},
                        {"lags", s.lags},
                        {"scores", s.scores}};
  return s.best;
}

namespace {
nlohmann::json learn_any(const LearnJob& job) {
  switch (job.order) {
    case 2: return learn_order2(job);
    case 3: return learn_order3(job);
    case 4: return learn_order4(job);
    default: throw OptionError("the order must be 2..4, not " + std::to_string(job.order));
  }
}
}  // namespace

Action add_learn(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("learn", "Learn a co-articulation model from motion + alignment pairs");
  auto o = std::make_shared<InputOptions>();
  auto degree = std::make_shared<int>(3);
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  add_input_options(cmd, *o);
  cmd->add_option("--degree", *degree, "Polynomial degree of the curves, 1..8")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  cmd->add_option("--key-ridge", o->key_ridge,
                  "Solve key shapes for the model's blending, pulled toward the phone means with "
                  "this ridge (frames' worth; 0 = do not; the paper preset does not)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("-o,--output", *out, "Model file to write")->required();
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  return [cmd, o, degree, out, json]() {
    if (!cmd->parsed()) return -1;
    if (cmd->count("--key-ridge") == 0 && o->preset == "paper") o->key_ridge = 0;
    const Dataset ds = load_inputs(*o);
    nlohmann::json report;
    const double lag = resolve_lag(*o, ds, &report);
    LearnJob job{&ds, lag, *degree, o->order, o->shrink, *out, o->key_ridge};
    nlohmann::json summary = learn_any(job);
    summary["output"] = *out;
    summary["lag_source"] = report["lag"]["source"];
    if (*json) {
      std::cout << summary.dump(2) << "\n";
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
    std::printf("  C(%d)        %.4f\n", *degree, summary["total_fitting_error"].get<double>());
    if (o->key_ridge > 0)
      std::printf("  key shapes  phone means, and solved for the model (ridge %g)\n", o->key_ridge);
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
    if (std::sscanf(degrees->c_str(), "%d-%d", &a, &b) != 2 || a < 1 || b > 8 || a > b)
      throw OptionError("--degrees '" + *degrees + "': expected A-B within 1-8");
    const Dataset ds = load_inputs(*o);
    nlohmann::json report;
    const double lag = resolve_lag(*o, ds, &report);
    nlohmann::json rows = nlohmann::json::array();
    for (int d = a; d <= b; ++d) {
      progress("degree " + std::to_string(d));
      LearnJob job{&ds, lag, d, o->order, o->shrink, ""};
      const auto s = learn_any(job);
      rows.push_back({{"degree", d},
                      {"C", s["total_fitting_error"]},
                      {"bytes", s["bytes_without_key_shapes"]}});
    }
    progress_done();
    if (*json) {
      std::cout << nlohmann::json{{"lag", lag}, {"order", o->order}, {"sweep", rows}}.dump(2)
                << "\n";
      return 0;
    }
    std::printf("lag %.2f s, orders 2..%d\n degree  C(D)       bytes\n", lag, o->order);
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
    const nlohmann::json j = call_by_order(std::array{info_order2, info_order3, info_order4}, job);
    if (*json) {
      std::cout << j.dump(2) << "\n";
      return 0;
    }
    std::printf("%s\n  degree %d, orders 2..%d, lambda %g, lag %.2f s, PCA %d dims (%.1f%%)\n",
                path->c_str(), job.degree, job.max_order, j["shrink"].get<double>(),
                j["lag"].get<double>(), j["pca_dims"].get<int>(),
                100 * j["pca_covered"].get<double>());
    for (const auto& ord : j["orders"])
      std::printf("  order %d: %zu n-grams, %zu class n-grams\n", ord["order"].get<int>(),
                  ord["ngrams"].get<std::size_t>(), ord["class_ngrams"].get<std::size_t>());
    std::printf("  %zu bytes (%zu without key shapes)\n", j["bytes"].get<std::size_t>(),
                j["bytes_without_key_shapes"].get<std::size_t>());
    if (j.contains("channels")) {
      std::string names;
      for (const auto& c : j["channels"]) names += " " + c.get<std::string>();
      std::printf("  key shapes over %zu channels:%s\n", j["channels"].size(), names.c_str());
    }
    return 0;
  };
}

}  // namespace coart::tool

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
  cmd->add_option("--motion", *motion, "Held-out motion file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--align", *align, "Its alignment")->required()->check(CLI::ExistingFile);
  cmd->add_option("--range", *range, "START:END seconds to score (alignment time), e.g. 39.9:51");
  cmd->add_option("--keys", *keys,
                  "Key shapes: data (the model's phone means, every method), solved (the learned "
                  "method uses the key shapes solved for it, the baselines the means), oracle "
                  "(each test phone's own sample); default: solved under --preset best when the "
                  "model has them, else data")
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
  cmd->add_flag("--json", *json, "Print exactly one JSON object");
  return [=]() {
    if (!cmd->parsed()) return -1;
    EvalJob job;
    job.load_model(*model);
    job.motion = read_motion_file(*motion);
    job.phones = read_alignment(*align);
    job.aperture = *aperture;
    if (!range->empty()) {
      std::tie(job.range_start, job.range_end) = parse_range(*range);
    }
    job.keys = *keys;
    job.paper = *preset == "paper";
    const nlohmann::json j = run_eval(job);
    if (*json) {
      std::cout << j.dump() << "\n";
      return 0;
    }
    std::printf("%zu frames, %zu phones, %s keys, %s planning, aperture %s\n",
                j["frames"].get<std::size_t>(), j["phones"].get<std::size_t>(),
                j["keys"].get<std::string>().c_str(), preset->c_str(),
                j["aperture"].get<std::string>().c_str());
    std::printf("  method          RMSE     corr   bilabial\n");
    for (const char* name : {"learned", "linear", "cohen_massaro"}) {
      const auto& s = j["methods"][name];
      std::printf("  %-14s %.4f   %.3f   %.4f\n", name, s["rmse"].get<double>(),
                  s["corr"].get<double>(), s["bilabial"].get<double>());
    }
    const auto& c = j["coverage"];
    std::printf("  segments: %.0f%% exact, %.0f%% class, %.0f%% pooled, %.0f%% linear\n",
                100 * c["exact"].get<double>(), 100 * c["class"].get<double>(),
                100 * c["pooled"].get<double>(), 100 * c["linear"].get<double>());
    return 0;
  };
}

nlohmann::json run_eval(const EvalJob& job) {
  return call_by_order(std::array{eval_order2, eval_order3, eval_order4}, job);
}

}  // namespace coart::tool
