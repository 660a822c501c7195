// coart synth: timed phones + a model + key shapes -> an animation (CSV or JSON curves).
#include "commands.hpp"

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#undef COART_DETAIL_INSIDE

#include <coart/io/gltf.hpp>
#include <coart/io/read.hpp>
#include <coart/io/write.hpp>
#include <coart/model/model_file.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>

namespace coart::tool {

namespace {
std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// The animation as JSON: the curves (as io/write.hpp writes tracks) and, per frame, the sparse
/// key-shape weights [[key, weight], ...] over `key_shapes` (the model's phones).
nlohmann::json animation_json(const SynthResult& r) {
  nlohmann::json j = motion_to_json(r.animation.track());
  nlohmann::json weights = nlohmann::json::array();
  const auto& a = r.animation;
  for (std::size_t f = 0; f + 1 < a.weight_begin.size(); ++f) {
    nlohmann::json row = nlohmann::json::array();
    for (auto k = a.weight_begin[f]; k < a.weight_begin[f + 1]; ++k)
      row.push_back({a.weights[k].phone, a.weights[k].weight});
    weights.push_back(std::move(row));
  }
  j["key_shapes"] = r.phones;
  j["weights"] = std::move(weights);
  return j;
}
}  // namespace

std::function<void()> add_articulation_options(CLI::App* cmd, SynthJob& job) {
  auto art = std::make_shared<std::string>("auto");
  cmd->add_option("--articulation", *art,
                  "Motion about the model's mean face: auto (the model's calibrated default: "
                  "more motion than the best fit, for a small loss in accuracy), fit (the "
                  "RMSE-optimal fit), or a gain G (1 = fit)")
      ->capture_default_str();
  cmd->add_option("--jaw", job.jaw, "Further gain for the jaw channels (jaw*)")
      ->check(finite_range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--lips", job.lips, "Further gain for every other channel")
      ->check(finite_range(0.0, 10.0))
      ->capture_default_str();
  return [art, &job]() {
    if (*art == "auto")
      job.articulation = -1;
    else if (*art == "fit")
      job.articulation = 1;
    else if (!detail::try_parse_double(*art, job.articulation) || !(job.articulation >= 0) ||
             job.articulation > 10)
      throw OptionError("--articulation '" + *art + "': expected auto, fit or a gain in [0, 10]");
  };
}

SynthResult run_synth(const SynthJob& job) {
  return call_by_order(std::array{synth_order2, synth_order3, synth_order4}, job);
}

std::string default_asset(const std::string& name) {
  return std::string(COART_ASSET_DIR) + "/" + name;
}

void ModelJob::load_model(const std::string& path) {
  model_path = path.empty() ? default_asset("default.coart") : path;
  model_bytes = detail::read_file(model_path);
  const auto h = peek_model_file(model_bytes, model_path);
  degree = h.degree;
  max_order = h.max_order;
}

CLI::Validator finite_range(double lo, double hi) {
  const std::string range =
      "[" + detail::format_number(lo) + ", " + detail::format_number(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        double v = 0;
        if (!detail::try_parse_double(s, v) || !(v >= lo && v <= hi))
          return "expected a number in " + range + ", not '" + s + "'";
        return {};
      },
      range);
}

CLI::Validator finite_non_negative() {
  return finite_range(0, std::numeric_limits<double>::max()).description(">= 0");
}

void add_max_frames(CLI::App* cmd, SynthJob& job) {
  cmd->add_option("--max-frames", job.max_frames,
                  "Refuse an animation of more frames (a guard against absurd phone times)")
      ->check(finite_range(1, 1e12))
      ->capture_default_str();
}

void check_model_phones(const ModelInfo& info, const std::string& path) {
  const auto& names = PhoneSet::arpabet().names();
  if (info.phones.size() != names.size())
    throw ParseError(Location{path}, std::to_string(info.phones.size()) +
                                         " phones; the tool reads " + "alignments with the " +
                                         std::to_string(names.size()) + " ARPAbet phones");
  for (std::size_t p = 0; p < names.size(); ++p)
    if (info.phones[p] != names[p])
      throw ParseError(Location{path}, "phones[" + std::to_string(p) + "] is '" + info.phones[p] +
                                           "', the ARPAbet phone set has '" +
                                           std::string(names[p]) + "' there");
}

void write_animation(OutputSet& out, const std::string& path, const SynthResult& r,
                     const std::string& rig) {
  const std::string ext = lower_extension(path);
  if (ext == ".glb") {
    const std::string rig_path = rig.empty() ? default_asset("ict-mouth.glb") : rig;
    WeightAnimation a;
    a.names = r.animation.channels;
    a.weights = r.animation.values.cast<float>();
    for (double t : r.animation.times) a.times.push_back(static_cast<float>(t));
    out.add(path, add_weight_animation(detail::read_file(rig_path), rig_path, a));
  } else if (ext == ".json")
    out.add(path, detail::dump_json(animation_json(r)) + "\n");
  else if (ext == ".csv")
    out.add(path, motion_text(path, r.animation.track()));
  else
    throw OptionError("-o " + path + ": unknown output format (use .csv, .json or .glb)");
}

void write_animation(const std::string& path, const SynthResult& r, const std::string& rig) {
  OutputSet out;
  write_animation(out, path, r, rig);
  out.commit();
}

Action add_synth(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "synth", "Synthesize mouth animation from timed phones with a model and key shapes");
  auto model = std::make_shared<std::string>();
  auto phones = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto lag = std::make_shared<std::string>("0");
  auto preset = std::make_shared<std::string>("best");
  auto gains = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  auto rig = std::make_shared<std::string>();
  auto job = std::make_shared<SynthJob>();
  cmd->add_option("--model", *model, "Model file (.coart; default: the bundled model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--phones", *phones,
                  "Timed phones: TextGrid, label file (.lab, HTK, ESPS) or Festival segments")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--keys", job->keys,
                  "Key shapes: model (solved for the model when it has them, else its phone "
                  "means), means, or a key-set JSON file (docs/formats.md)")
      ->capture_default_str();
  cmd->add_option("--gain", *gains,
                  "Emphasis NAME=G for a phone or viseme class (1 = as given; repeat)");
  cmd->add_option("--fps", job->fps, "Frames per second")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  add_max_frames(cmd, *job);
  cmd->add_option("--lag", *lag,
                  "Seconds added to the phone midpoints, or 'model' for the model's training lag")
      ->capture_default_str();
  cmd->add_option("--preset", *preset,
                  "Planning and keys: paper (exact n-grams, linear otherwise, phone means) or "
                  "best (class and pooled back-off, solved keys)")
      ->check(CLI::IsMember({"paper", "best"}))
      ->capture_default_str();
  cmd->add_option("--method", job->method,
                  "How frames blend the keys: ngram (the model's planned n-gram curves), dominance "
                  "(its learned dominance blend), or auto (dominance under --preset best when the "
                  "model has it, else ngram)")
      ->check(CLI::IsMember({"auto", "ngram", "dominance"}))
      ->capture_default_str();
  cmd->add_option("--rest", job->rest,
                  "The silence key of the model's key shapes: zero (the rig's neutral face), "
                  "capture (the capture's average silent pose), or auto (zero for blendshape and "
                  "FLAME channels, capture for markers)")
      ->check(CLI::IsMember({"auto", "zero", "capture"}))
      ->capture_default_str();
  const auto articulation = add_articulation_options(cmd, *job);
  cmd->add_option("-o,--output", *out,
                  "Animation to write: .csv (time + channels), .json (curves + key weights) or "
                  ".glb (the rig with a glTF animation of its morph weights)")
      ->required();
  cmd->add_option("--rig", *rig, "Rig .glb for -o .glb (default: the bundled ICT mouth rig)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  return [=]() {
    if (!cmd->parsed()) return -1;
    const std::string ext = lower_extension(*out);
    if (ext != ".csv" && ext != ".json" && ext != ".glb")
      throw OptionError("-o " + *out + ": unknown output format (use .csv, .json or .glb)");
    check_outputs_distinct({*model, *phones, job->keys, *rig}, {*out});
    job->load_model(*model);
    job->phones = read_alignment(*phones);
    job->paper = *preset == "paper";
    articulation();
    if (*lag == "model")
      job->lag_from_model = true;
    else if (!detail::try_parse_double(*lag, job->lag) || std::abs(job->lag) > 5)
      throw OptionError("--lag '" + *lag + "': expected seconds (|lag| <= 5) or 'model'");
    for (const auto& g : *gains) {
      const auto eq = g.find('=');
      double v = 0;
      if (eq == std::string::npos || eq == 0 || !detail::try_parse_double(g.substr(eq + 1), v) ||
          !(v >= 0) || v > 100)
        throw OptionError("--gain '" + g + "': expected NAME=GAIN with 0 <= GAIN <= 100");
      job->gains.emplace_back(g.substr(0, eq), v);
    }
    const SynthResult r = run_synth(*job);
    write_animation(*out, r, *rig);
    nlohmann::json s = r.summary;
    s["output"] = *out;
    if (*json) {
      std::cout << detail::dump_json(s, 2) << "\n";
      return 0;
    }
    const auto& c = s["coverage"];
    std::printf("wrote %s: %zu frames at %g fps, %zu channels, %zu phones (%s)\n", out->c_str(),
                s["frames"].get<std::size_t>(), s["fps"].get<double>(),
                s["channels"].get<std::size_t>(), s["samples"].get<std::size_t>(),
                s["keys"].get<std::string>().c_str());
    std::printf("  segments: %.0f%% exact, %.0f%% class, %.0f%% pooled, %.0f%% linear\n",
                100 * c["exact"].get<double>(), 100 * c["class"].get<double>(),
                100 * c["pooled"].get<double>(), 100 * c["linear"].get<double>());
    if (!s["unresolved_phones"].empty())
      std::fprintf(stderr, "coart: note: %zu phones have no key and use the neutral face\n",
                   s["unresolved_phones"].size());
    return 0;
  };
}

}  // namespace coart::tool
