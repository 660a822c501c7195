// coart synth: timed phones + a model + key shapes -> an animation (CSV or JSON curves).
#include "tool.hpp"

#include <CLI/CLI.hpp>
#include "shared/player.hpp"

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

namespace {
/// The options of coart synth.
struct SynthArgs {
  std::string model, phones, out;
  std::string lag = "0";
  std::string preset = "best";
  std::vector<std::string> gains;
  bool json = false;
  OutputOptions output;
  SynthJob job;
  std::function<void()> articulation;  ///< fills job's articulation after parsing
};

/// What is synthesized: the model, the phones, the keys and their gains, the frames and the lag.
void add_synth_input_options(CLI::App* cmd, SynthArgs& a) {
  cmd->add_option("--model", a.model, "Model file (.coart; default: the bundled model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--phones", a.phones,
                  "Timed phones: TextGrid, label file (.lab, HTK, ESPS) or Festival segments")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--keys", a.job.keys,
                  "Key shapes: model (solved for the model when it has them, else its phone "
                  "means), means, or a key-set JSON file (docs/formats.md)")
      ->capture_default_str();
  cmd->add_option("--gain", a.gains,
                  "Emphasis NAME=G for a phone or viseme class (1 = as given; repeat)");
  cmd->add_option("--fps", a.job.fps, "Frames per second")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  add_max_frames(cmd, a.job);
  cmd->add_option("--lag", a.lag,
                  "Seconds added to the phone midpoints, or 'model' for the model's training lag")
      ->capture_default_str();
}

/// How the frames blend the keys: --preset, --method, --rest and the articulation.
void add_synth_blend_options(CLI::App* cmd, SynthArgs& a) {
  cmd->add_option("--preset", a.preset,
                  "Planning and keys: paper (exact n-grams, linear otherwise, phone means) or "
                  "best (class and pooled back-off, solved keys)")
      ->check(CLI::IsMember({"paper", "best"}))
      ->capture_default_str();
  cmd->add_option("--method", a.job.method,
                  "How frames blend the keys: ngram (the model's planned n-gram curves), dominance "
                  "(its learned dominance blend), or auto (dominance under --preset best when the "
                  "model has it, else ngram)")
      ->check(CLI::IsMember({"auto", "ngram", "dominance"}))
      ->capture_default_str();
  cmd->add_option("--rest", a.job.rest,
                  "The silence key of the model's key shapes: zero (the rig's neutral face), "
                  "capture (the capture's average silent pose), or auto (zero for blendshape and "
                  "FLAME channels, capture for markers)")
      ->check(CLI::IsMember({"auto", "zero", "capture"}))
      ->capture_default_str();
  a.articulation = add_articulation_options(cmd, a.job);
}

/// --gain NAME=G, each 0 <= G <= 100, into the job.
void set_gains(SynthJob& job, const std::vector<std::string>& gains) {
  for (const auto& g : gains) {
    const auto eq = g.find('=');
    double v = 0;
    if (eq == std::string::npos || eq == 0 || !try_parse_double(g.substr(eq + 1), v) || !(v >= 0) ||
        v > 100)
      throw OptionError("--gain '" + g + "': expected NAME=GAIN with 0 <= GAIN <= 100");
    job.gains.emplace_back(g.substr(0, eq), v);
  }
}

/// The summary printed: what was written, the n-grams' coverage, and phones without a key.
void print_synth_summary(const std::string& out, const nlohmann::json& s) {
  std::printf("wrote %s: %zu frames at %g fps, %s, %zu phones (%s)\n", out.c_str(),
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
}

int run_synth_command(SynthArgs& a) {
  check_output_format(a.out, a.output);
  check_outputs_distinct(
      {a.model, a.phones, a.job.keys, a.output.rig, a.output.target_map, a.output.head_motion},
      {a.out});
  a.job.load_model(a.model);
  a.job.phones = read_alignment(a.phones);
  a.job.paper = a.preset == "paper";
  a.articulation();
  set_lag(a.job, a.lag);
  set_gains(a.job, a.gains);
  const SynthResult r = run_synth(a.job);
  OutputSet outputs;
  nlohmann::json s = r.summary;
  s.update(write_animation(outputs, a.out, r, a.output));
  outputs.commit();
  s["output"] = a.out;
  if (a.json) {
    std::cout << dump_json(s, 2) << "\n";
    return 0;
  }
  print_synth_summary(a.out, s);
  return 0;
}
}  // namespace

Action add_synth(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "synth", "Synthesize mouth animation from timed phones with a model and key shapes");
  auto a = std::make_shared<SynthArgs>();
  add_synth_input_options(cmd, *a);
  add_synth_blend_options(cmd, *a);
  cmd->add_option("-o,--output", a->out,
                  "Animation to write: .csv (time + channels), .json (curves + key weights), "
                  ".tsv, .xml or .dat (Rhubarb mouth cues) or .glb (the rig with a glTF "
                  "animation of its morph weights); --format picks other layouts")
      ->required();
  add_output_options(cmd, a->output);
  cmd->add_flag("--json", a->json, "Print the summary as JSON");
  return [=]() {
    if (!cmd->parsed()) return -1;
    return run_synth_command(*a);
  };
}

}  // namespace coart::tool
