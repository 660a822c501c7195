// coart synth: timed phones + a model + key shapes -> an animation (CSV or JSON curves).
#include "commands.hpp"

#include <CLI/CLI.hpp>
#include "player.hpp"

#include <coart/core/text.hpp>
#include <coart/io/json.hpp>

#include <coart/io/read.hpp>
#include <coart/io/write.hpp>
#include <coart/io/write_animation.hpp>
#include <coart/model/model_file.hpp>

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
  cmd->add_option("--shapes", job.shapes,
                  "Distinct shapes: auto (distinct for the model's ARKit keys), distinct (the "
                  "bundled ARKit bounds: rounded vowels round, F/V tuck the lower lip, open "
                  "vowels open), learned (the keys as learned), or a bounds JSON file")
      ->capture_default_str();
  return [art, &job]() {
    if (*art == "auto")
      job.articulation = -1;
    else if (*art == "fit")
      job.articulation = 1;
    else if (!try_parse_double(*art, job.articulation) || !(job.articulation >= 0) ||
             job.articulation > 10)
      throw OptionError("--articulation '" + *art + "': expected auto, fit or a gain in [0, 10]");
  };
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
  model_bytes = read_file(model_path);
  const auto h = peek_model_file(model_bytes, model_path);
  degree = h.degree;
  max_order = h.max_order;
}

CLI::Validator finite_range(double lo, double hi) {
  const std::string range = "[" + format_number(lo) + ", " + format_number(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        double v = 0;
        if (!try_parse_double(s, v) || !(v >= lo && v <= hi))
          return "expected a number in " + range + ", not '" + s + "'";
        return {};
      },
      range);
}

CLI::Validator finite_non_negative() {
  return finite_range(0, std::numeric_limits<double>::max()).description(">= 0");
}

void add_max_frames(CLI::App* cmd, SynthJob& job) {
  // a double, so that 1e7 is read as docs/cli.md writes it; then a whole number of frames
  cmd->add_option_function<double>(
         "--max-frames",
         [&job](double v) {
           if (v != std::floor(v))
             throw CLI::ValidationError("--max-frames", "expected a whole number of frames");
           job.max_frames = static_cast<std::size_t>(v);
         },
         "Refuse an animation of more frames (a guard against absurd phone times)")
      ->check(finite_range(1, 1e12))
      ->default_str(std::to_string(job.max_frames));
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
                  "JSON map from the rig's morph targets (NAME, OBJECT/NAME or OBJECT/INDEX, "
                  "OBJECT as Blender or three.js names it) to curves, "
                  "weighted sums of curves, or visemes (docs/formats.md#rig-targets)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--visemes", o.visemes,
                  "oculus: write the weights of the 15 Oculus visemes (viseme_sil .. viseme_U), "
                  "the blend weights of their phones, instead of the channels; none: the "
                  "channels")
      ->check(CLI::IsMember({"none", "oculus"}))
      ->capture_default_str();
  cmd->add_option("--format", o.format,
                  "Layout: auto (by extension: .csv curves, .json curves and key weights, .tsv, "
                  ".xml and .dat Rhubarb mouth cues, .glb the rig), curves, livelink (Live Link "
                  "Face CSV), rhubarb (Rhubarb Lip Sync mouth cues: .tsv, .json, .xml or .dat)")
      ->check(CLI::IsMember({"auto", "curves", "livelink", "rhubarb"}))
      ->capture_default_str();
  cmd->add_option("--rhubarb-shapes", o.rhubarb_shapes,
                  "Rhubarb's extended mouth shapes the character has, for mouth cues: some of G, "
                  "H, X (as Rhubarb's --extendedShapes); one left out becomes a basic shape A-F; "
                  "--rhubarb-shapes \"\" for A-F only")
      ->capture_default_str();
  cmd->add_option("--head-motion", o.head_motion,
                  "Live Link Face CSV: take the head and eye rotations and the eye blendshapes "
                  "from this capture (a Live Link Face take, ARKit CSV, BEAT JSON, or a BEAT2 "
                  "SMPL-X .npz), sampled at the animation's frames; without it they are 0")
      ->check(CLI::ExistingFile);
  cmd->add_option("--dat-frame-rate", o.dat_frame_rate,
                  "Frames per second of a .dat output (Rhubarb's Moho switch data, as Rhubarb's "
                  "--datFrameRate; default 24)")
      ->check(finite_range(24.0, 100.0));
  cmd->add_flag("--dat-preston-blair", o.dat_preston_blair,
                "A .dat output names the shapes as Preston Blair does (MBP, etc, E, AI, O, U, FV, "
                "L, rest), as Rhubarb's --datUsePrestonBlair");
}

namespace {
/// The DAT options of `o` as the library takes them.
RhubarbDatOptions dat_options(const OutputOptions& o) {
  return {.frame_rate = o.dat_frame_rate > 0 ? o.dat_frame_rate : 24.0,
          .preston_blair = o.dat_preston_blair};
}
/// The library's options for `o` (its names were checked by the command line); the bundled rig
/// when a .glb is written without --rig.
AnimationWriteOptions write_options(const std::string& path, const OutputOptions& o) {
  AnimationWriteOptions w;
  w.layout = animation_layout_named(o.format).value_or(AnimationLayout::automatic);
  w.oculus_visemes = o.visemes == "oculus";
  w.rhubarb_shapes = o.rhubarb_shapes;
  w.sound_file = o.sound_file;
  w.rhubarb_dat = dat_options(o);
  w.rig = o.rig;
  w.target_map = o.target_map;
  if (w.rig.empty() && (path.empty() || animation_format(path, w) == AnimationFormat::glb))
    w.rig = default_asset("ict-mouth.glb");
  return w;
}

AnimationSource source_of(const SynthResult& r) { return {r.animation, r.phones, &r.timed_phones}; }

std::string name_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}
}  // namespace

std::string written_what(const nlohmann::json& s) {
  if (s.contains("mouth_cues"))
    return std::to_string(s["mouth_cues"].get<std::size_t>()) + " mouth cues";
  if (s.contains("visemes"))
    return std::to_string(s["visemes"]["count"].get<std::size_t>()) + " Oculus visemes";
  return std::to_string(s["channels"].get<std::size_t>()) + " channels";
}

void check_output_format(const std::string& path, const OutputOptions& o) {
  try {
    check_rhubarb_extended_shapes(o.rhubarb_shapes);
  } catch (const OptionError&) {
    throw OptionError("--rhubarb-shapes '" + o.rhubarb_shapes +
                      "': expected some of G, H and X, each at most once (empty for A-F only)");
  }
  AnimationWriteOptions w;
  w.layout = animation_layout_named(o.format).value_or(AnimationLayout::automatic);
  w.oculus_visemes = o.visemes == "oculus";
  w.rhubarb_dat = dat_options(o);
  AnimationFormat f{};
  w.target_map = o.target_map;
  try {
    f = animation_format(path, w);
  } catch (const OptionError& e) {  // named as the command line gives it
    throw OptionError("-o " + std::string(e.what()).substr(std::string_view("coart: ").size()));
  }
  if (f != AnimationFormat::live_link_csv && !o.head_motion.empty())
    throw OptionError("--head-motion: for Live Link Face CSV (--format livelink -o .csv), not " +
                      path);
  if (f != AnimationFormat::rhubarb_dat && (o.dat_frame_rate > 0 || o.dat_preston_blair))
    throw OptionError(
        std::string(o.dat_frame_rate > 0 ? "--dat-frame-rate" : "--dat-preston-blair") +
        ": for a .dat output (Rhubarb's Moho switch data), not " + path);
}

std::string animation_glb(const SynthResult& r, const OutputOptions& o) {
  const AnimatedRig rig = animation_rig(source_of(r), write_options("", o));
  std::fprintf(stderr, "coart: %s", terminal_text(rig.plan.report()).c_str());
  return rig.glb;
}

nlohmann::json write_animation(OutputSet& out, const std::string& path, const SynthResult& r,
                               const OutputOptions& o) {
  AnimationWriteOptions wo = write_options(path, o);
  std::optional<MotionTrack> head;
  if (!o.head_motion.empty()) {
    head = read_head_motion(o.head_motion);
    wo.head_motion = &*head;
  }
  const AnimationWritten w = coart::write_animation(out, path, source_of(r), wo);
  if (!w.rig_report.empty()) std::fprintf(stderr, "coart: %s", terminal_text(w.rig_report).c_str());
  if (!w.dropped_channels.empty())
    std::fprintf(stderr, "coart: note: %s: %zu channels are no Live Link Face column: %s\n",
                 printable_message(path).c_str(), w.dropped_channels.size(),
                 printable_message(name_list(w.dropped_channels)).c_str());
  return w.summary;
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
                  ".tsv, .xml or .dat (Rhubarb mouth cues) or .glb (the rig with a glTF "
                  "animation of its morph weights); --format picks other layouts")
      ->required();
  add_output_options(cmd, *output);
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  return [=]() {
    if (!cmd->parsed()) return -1;
    check_output_format(*out, *output);
    check_outputs_distinct(
        {*model, *phones, job->keys, output->rig, output->target_map, output->head_motion}, {*out});
    job->load_model(*model);
    job->phones = read_alignment(*phones);
    job->paper = *preset == "paper";
    articulation();
    if (*lag == "model")
      job->lag_from_model = true;
    else if (!try_parse_double(*lag, job->lag) || std::abs(job->lag) > 5)
      throw OptionError("--lag '" + *lag + "': expected seconds (|lag| <= 5) or 'model'");
    for (const auto& g : *gains) {
      const auto eq = g.find('=');
      double v = 0;
      if (eq == std::string::npos || eq == 0 || !try_parse_double(g.substr(eq + 1), v) ||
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
      std::cout << dump_json(s, 2) << "\n";
      return 0;
    }
    std::printf("wrote %s: %zu frames at %g fps, %s, %zu phones (%s)\n", out->c_str(),
                s["frames"].get<std::size_t>(), s["fps"].get<double>(), written_what(s).c_str(),
                s["samples"].get<std::size_t>(), s["keys"].get<std::string>().c_str());
    if (s.contains("coverage")) {  // the planned n-grams (the dominance blend plans none)
      const auto& c = s["coverage"];
      std::printf("  segments: %.0f%% exact, %.0f%% class, %.0f%% pooled, %.0f%% linear\n",
                  100 * c["exact"].get<double>(), 100 * c["class"].get<double>(),
                  100 * c["pooled"].get<double>(), 100 * c["linear"].get<double>());
    }
    if (!s["unresolved_phones"].empty())
      std::fprintf(stderr, "coart: note: %zu phones have no key and use the neutral face\n",
                   s["unresolved_phones"].size());
    return 0;
  };
}

}  // namespace coart::tool
