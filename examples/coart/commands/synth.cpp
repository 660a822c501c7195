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
