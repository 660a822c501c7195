// coart synth: timed phones + a model + key shapes -> an animation (CSV or JSON curves).
#include "commands.hpp"

#include <CLI/CLI.hpp>
#include "player.hpp"

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#undef COART_DETAIL_INSIDE

#include <coart/io/gltf.hpp>
#include <coart/io/live_link_csv.hpp>
#include <coart/io/model_file.hpp>
#include <coart/io/read.hpp>
#include <coart/io/rhubarb.hpp>
#include <coart/io/write.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>

namespace coart::tool {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

namespace {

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
  return call_by_part(std::array{synth_order2, synth_order2_high, synth_order3, synth_order3_high,
                                 synth_order4, synth_order4_high},
                      job);
}

std::string default_asset(const std::string& name) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("COART_DATA_DIR"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path().parent_path() / "share" / "coart");  // installed: bin/..
    // run from its build tree: the source tree's assets
    if (fs::equivalent(exe.parent_path(), fs::path(COART_BUILD_BIN_DIR), ec))
      dirs.emplace_back(COART_ASSET_DIR);
  }
  std::string looked;
  for (const auto& d : dirs) {
    if (fs::exists(d / name, ec)) return (d / name).string();
    looked += (looked.empty() ? "" : ", ") + d.string();
  }
  throw OptionError("no default " + name + " (looked in " + (looked.empty() ? "nothing" : looked) +
                    "): give the file, or set COART_DATA_DIR to the folder that holds it");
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

void add_output_options(CLI::App* cmd, OutputOptions& o) {
  cmd->add_option("--rig", o.rig, "Rig .glb for -o .glb (default: the bundled ICT FaceKit head)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--target-map", o.target_map,
                  "JSON map from the rig's morph targets (names, or MESH/INDEX) to curves, "
                  "weighted sums of curves, or visemes (docs/formats.md#rig-targets)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--visemes", o.visemes,
                  "oculus: write the weights of the 15 Oculus visemes (viseme_sil .. viseme_U), "
                  "fitted to the model's output, instead of its channels; none: the channels")
      ->check(CLI::IsMember({"none", "oculus"}))
      ->capture_default_str();
  cmd->add_option("--format", o.format,
                  "Layout: auto (by extension: .csv curves, .json curves and key weights, .tsv "
                  "Rhubarb mouth cues, .glb the rig), curves, livelink (Live Link Face CSV), "
                  "rhubarb (Rhubarb Lip Sync mouth cues: .tsv or .json)")
      ->check(CLI::IsMember({"auto", "curves", "livelink", "rhubarb"}))
      ->capture_default_str();
  cmd->add_option("--rhubarb-shapes", o.rhubarb_shapes,
                  "Rhubarb's extended mouth shapes the character has, for mouth cues: some of G, "
                  "H, X (as Rhubarb's --extendedShapes); one left out becomes a basic shape A-F; "
                  "--rhubarb-shapes \"\" for A-F only")
      ->capture_default_str();
}

namespace {
enum class Layout { curves_csv, curves_json, glb, livelink, rhubarb_tsv, rhubarb_json };

Layout output_layout(const std::string& path, const OutputOptions& o) {
  const std::string ext = lower_extension(path);
  const std::string where = "-o " + path + ": ";
  if (ext == ".glb") {
    if (o.format == "livelink" || o.format == "rhubarb")
      throw OptionError(where + "--format " + o.format + " writes " +
                        (o.format == "rhubarb" ? ".tsv or .json" : ".csv") + ", not a rig");
    return Layout::glb;
  }
  if (o.format == "livelink") {
    if (ext != ".csv") throw OptionError(where + "Live Link Face CSV is written as .csv");
    if (o.visemes != "none")
      throw OptionError(where + "Live Link Face CSV holds ARKit blendshapes, not --visemes " +
                        o.visemes);
    return Layout::livelink;
  }
  if (o.format == "rhubarb" || (o.format == "auto" && ext == ".tsv")) {
    if (o.visemes != "none")
      throw OptionError(where + "mouth cues are chosen from the phones; --visemes does not apply");
    if (ext == ".tsv" || ext == ".txt") return Layout::rhubarb_tsv;
    if (ext == ".json") return Layout::rhubarb_json;
    throw OptionError(where + "Rhubarb mouth cues are written as .tsv or .json");
  }
  if (ext == ".csv") return Layout::curves_csv;
  if (ext == ".json") return Layout::curves_json;
  throw OptionError(where + "unknown output format (use .csv, .json, .tsv or .glb)");
}

std::string name_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}
}  // namespace

void check_output_format(const std::string& path, const OutputOptions& o) {
  try {
    check_rhubarb_extended_shapes(o.rhubarb_shapes);
  } catch (const OptionError&) {
    throw OptionError("--rhubarb-shapes '" + o.rhubarb_shapes +
                      "': expected some of G, H and X, each at most once (empty for A-F only)");
  }
  output_layout(path, o);
}

namespace {
/// The rig (o.rig, else the bundled one) animated by `values` over `channels` (the model's, or the
/// viseme weights when `visemes_only`); adds "rig" to `extra`; prints the targeting report.
std::string animation_glb(const SynthResult& r, const std::vector<std::string>& channels,
                          const Eigen::MatrixXd& values, bool visemes_only, const OutputOptions& o,
                          nlohmann::json& extra) {
  const std::string rig_path = o.rig.empty() ? default_asset("ict-mouth.glb") : o.rig;
  WeightAnimation a;
  a.name = "coart";
  a.names = channels;
  a.weights = values.cast<float>();
  if (!visemes_only && r.visemes) try {  // the visemes beside the channels, for a viseme rig
      const VisemeFit v = fit_visemes(*r.visemes, r.animation.channels, r.animation.values);
      a.secondary_from = a.names.size();
      a.names.insert(a.names.end(), v.names.begin(), v.names.end());
      Eigen::MatrixXf w(a.weights.rows(), a.weights.cols() + v.weights.cols());
      w << a.weights, v.weights.cast<float>();
      a.weights = std::move(w);
    } catch (const OptionError&) {  // key shapes in other channels: no visemes
    }
  for (double t : r.animation.times) a.times.push_back(static_cast<float>(t));
  for (const auto& p : r.timed_phones.phones) a.phones.push_back({p.start, p.end, p.label});
  std::optional<TargetMap> map;
  if (!o.target_map.empty()) map = read_target_map(o.target_map);
  const auto rig = animate_rig(detail::read_file(rig_path), rig_path, a, map ? &*map : nullptr);
  std::fprintf(stderr, "coart: %s", rig.plan.report().c_str());
  extra["rig"] = {{"path", rig_path},
                  {"meshes", rig.plan.meshes.size()},
                  {"targets", rig.plan.target_count()},
                  {"animated", rig.plan.matched()},
                  {"unused_channels", rig.plan.unused_curves()}};
  return rig.glb;
}
}  // namespace

std::string animation_glb(const SynthResult& r, const OutputOptions& o) {
  nlohmann::json extra;
  return animation_glb(r, r.animation.channels, r.animation.values, false, o, extra);
}

nlohmann::json write_animation(OutputSet& out, const std::string& path, const SynthResult& r,
                               const OutputOptions& o) {
  const Layout layout = output_layout(path, o);
  nlohmann::json extra = nlohmann::json::object();
  std::optional<VisemeFit> fit;
  if (o.visemes == "oculus") {
    if (!r.visemes)
      throw OptionError(
          "--visemes oculus needs a model with key shapes and the Oculus viseme "
          "classes");
    fit = fit_visemes(*r.visemes, r.animation.channels, r.animation.values);
    extra["visemes"] = {{"set", "oculus"}, {"rmse", fit->rmse}, {"rms", fit->rms}};
  }
  // the curves written: the model's channels, or the viseme weights fitted to them
  const auto& channels = fit ? fit->names : r.animation.channels;
  const Eigen::MatrixXd& values = fit ? fit->weights : r.animation.values;
  auto track = [&] {  // as a MotionTrack (a copy), for the writers that take one
    MotionTrack t = r.animation.track();
    t.channels = channels;
    t.values = values;
    return t;
  };
  switch (layout) {
    case Layout::glb:
      out.add(path, animation_glb(r, channels, values, fit.has_value(), o, extra));
      break;
    case Layout::curves_json:
      if (fit) {
        nlohmann::json j = motion_to_json(track());
        j["visemes"] = extra["visemes"];
        out.add(path, detail::dump_json(j) + "\n");
      } else {
        out.add(path, detail::dump_json(animation_json(r)) + "\n");
      }
      break;
    case Layout::curves_csv:  // streamed: a long take is not held twice in memory
      out.add_written(path, [&](std::FILE* f) {
        return write_motion_csv(f, channels, r.animation.times, values);
      });
      break;
    case Layout::livelink: {
      std::vector<std::string> dropped;
      out.add(path, live_link_face_csv(track(), {}, &dropped));
      if (!dropped.empty())
        std::fprintf(stderr, "coart: note: %s: %zu channels are no Live Link Face column: %s\n",
                     path.c_str(), dropped.size(), name_list(dropped).c_str());
      break;
    }
    case Layout::rhubarb_tsv:
    case Layout::rhubarb_json: {
      const auto cues =
          animation_mouth_cues(r.animation, r.phones, r.animation.times.back(), o.rhubarb_shapes);
      out.add(path, layout == Layout::rhubarb_tsv ? mouth_cues_tsv(cues, o.rhubarb_shapes)
                                                  : mouth_cues_json(cues, o.sound_file));
      extra["mouth_cues"] = cues.size();
      break;
    }
  }
  return extra;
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
  auto output = std::make_shared<OutputOptions>();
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
                  "Animation to write: .csv (time + channels), .json (curves + key weights), "
                  ".tsv (Rhubarb mouth cues) or .glb (the rig with a glTF animation of its "
                  "morph weights); --format picks other layouts")
      ->required();
  add_output_options(cmd, *output);
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  return [=]() {
    if (!cmd->parsed()) return -1;
    check_output_format(*out, *output);
    check_outputs_distinct({*model, *phones, job->keys, output->rig, output->target_map}, {*out});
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
    OutputSet outputs;
    nlohmann::json s = r.summary;
    s.update(write_animation(outputs, *out, r, *output));
    outputs.commit();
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
