// coart align and coart animate: a speech recording (with or without its text) -> timed phones
// (PocketSphinx) -> a TextGrid / label file / JSON, or straight on to animation as coart synth.
#include "commands.hpp"

#include <CLI/CLI.hpp>

#include <coart/core/text.hpp>
#include <coart/io/json.hpp>

#include <coart/audio/sphinx.hpp>
#include <coart/io/read.hpp>
#include <coart/io/write_alignment.hpp>
#include <coart/phone/compare.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace coart::tool {

namespace {
/// What align and animate share: the recording, its text, and how to treat unknown words.
struct SpeechInput {
  std::string audio, text, transcript;
  bool strict_words = false;
  void add(CLI::App* cmd) {
    cmd->add_option("speech", audio,
                    "Speech recording: WAV (PCM or float), FLAC, OGG, ... (any rate, any channels)")
        ->required()
        ->check(CLI::ExistingFile);
    auto* t = cmd->add_option("--text", text, "What is said (forced alignment)");
    cmd->add_option("--transcript", transcript,
                    "A text file of what is said, or a TextGrid (its \"words\" tier)")
        ->check(CLI::ExistingFile)
        ->excludes(t);
    cmd->add_flag("--strict-words", strict_words,
                  "A word not in the pronunciation dictionary is an error (default: its phones "
                  "are recognized, with a warning)");
  }
  /// Read, then align (with text) or recognize (without); timing in seconds on `seconds`.
  AudioAlignment run(double* seconds = nullptr) const {
    std::string words = text;
    if (!transcript.empty() && lower_extension(transcript) == ".textgrid") {
      TextGridOptions o;  // a TextGrid's words tier: its non-empty intervals
      o.tier = "words";
      o.alignment.unknown = UnknownLabelPolicy::map_to(0);
      for (const auto& w : read_textgrid(transcript, o).phones)
        if (!w.label.empty()) words += w.label + " ";
    } else if (!transcript.empty()) {
      words = read_file(transcript);
    }
    progress("reading " + audio);
    const Audio a = read_audio(audio);
    SpeechOptions o;
    o.unknown_words_as_phones = !strict_words;
    o.warn = [](const std::string& m) {
      std::fprintf(stderr, "coart: warning: %s\n", printable_message(m).c_str());
    };
    const auto t0 = std::chrono::steady_clock::now();
    AudioAlignment r;
    if (!transcript.empty() || !text.empty()) {
      if (transcript_words(words).empty())
        throw OptionError(transcript.empty() ? "--text: no words" : transcript + ": no words");
      progress("aligning the transcript");
      SpeechAligner aligner(o);
      r = aligner.align(a, words);
    } else {
      progress("recognizing phones (no transcript)");
      PhoneRecognizer rec(o);
      r = rec.recognize(a);
    }
    progress_done();
    if (seconds)
      *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.phones.source = audio;
    return r;
  }
};

AlignmentTiers tiers_of(const AudioAlignment& r) {
  return {phones_as_intervals(r.phones), r.words, r.duration,
          r.recognized ? "phones recognized without a transcript" : ""};
}

void write_phones(OutputSet& out, const std::string& path, const AudioAlignment& r) {
  const std::string ext = lower_extension(path);
  const AlignmentTiers t = tiers_of(r);
  if (ext == ".textgrid")
    out.add(path, textgrid_text(t));
  else if (ext == ".lab")
    out.add(path, label_file_text(t.phones));
  else if (ext == ".json") {
    nlohmann::json j = alignment_json(t);
    j["recognized"] = r.recognized;
    out.add(path, dump_json(j, 1) + "\n");
  } else
    throw OptionError("-o " + path + ": unknown phone format (use .TextGrid, .lab or .json)");
}
}  // namespace

Action add_align(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "align",
      "Time the phones of a speech recording: forced alignment of its text, or phone "
      "recognition without one");
  auto in = std::make_shared<SpeechInput>();
  auto out = std::make_shared<std::string>();
  auto compare = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  in->add(cmd);
  cmd->add_option("-o,--output", *out,
                  "Phones to write: .TextGrid (words and phones tiers), .lab (start end phone) or "
                  ".json");
  cmd->add_option("--compare", *compare,
                  "Reference alignment (TextGrid or label file): print phone error rate and "
                  "boundary accuracy against it")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  return [=]() {
    if (!cmd->parsed()) return -1;
    if (out->empty() && compare->empty())
      throw OptionError("align: give -o PHONES (.TextGrid, .lab, .json) and/or --compare REF");
    if (!out->empty()) {
      const std::string ext = lower_extension(*out);
      if (ext != ".textgrid" && ext != ".lab" && ext != ".json")
        throw OptionError("-o " + *out + ": unknown phone format (use .TextGrid, .lab or .json)");
    }
    check_outputs_distinct({in->audio, in->transcript, *compare}, {*out});
    double seconds = 0;
    const AudioAlignment r = in->run(&seconds);
    OutputSet outputs;
    if (!out->empty()) write_phones(outputs, *out, r);
    outputs.commit();
    nlohmann::json s{{"speech", in->audio},
                     {"mode", r.recognized ? "recognized" : "aligned"},
                     {"duration", r.duration},
                     {"phones", r.phones.size()},
                     {"words", r.words.size()},
                     {"seconds", seconds},
                     {"real_time_factor", seconds > 0 ? r.duration / seconds : 0}};
    if (!out->empty()) s["output"] = *out;
    if (!compare->empty()) {
      const PhoneSequence ref = read_alignment(*compare);
      const AlignmentComparison c = compare_alignments(ref, r.phones);
      s["compare"] = {{"reference", *compare},         {"reference_phones", c.reference_phones},
                      {"phones", c.hypothesis_phones}, {"phone_error_rate", c.phone_error_rate()},
                      {"matched", c.matched},          {"boundaries", c.errors.size()},
                      {"median_ms", 1e3 * c.median()}, {"within_20ms", c.within(0.02)},
                      {"within_50ms", c.within(0.05)}, {"bias_ms", 1e3 * c.bias()}};
    }
    if (*json) {
      std::cout << dump_json(s, 2) << "\n";
      return 0;
    }
    std::printf("%s %s: %zu phones, %zu words, %.2f s of audio in %.2f s (%.1fx real time)%s%s\n",
                r.recognized ? "recognized" : "aligned", in->audio.c_str(), r.phones.size(),
                r.words.size(), r.duration, seconds, seconds > 0 ? r.duration / seconds : 0,
                out->empty() ? "" : "; wrote ", out->c_str());
    if (!compare->empty()) {
      const auto& c = s["compare"];
      std::printf(
          "against %s: phone error rate %.1f%% (%zu reference phones), %zu boundaries of matched "
          "phones: median %.1f ms, %.1f%% within 20 ms, %.1f%% within 50 ms, bias %+.1f ms\n",
          compare->c_str(), 100 * c["phone_error_rate"].get<double>(),
          c["reference_phones"].get<std::size_t>(), c["boundaries"].get<std::size_t>(),
          c["median_ms"].get<double>(), 100 * c["within_20ms"].get<double>(),
          100 * c["within_50ms"].get<double>(), c["bias_ms"].get<double>());
    }
    return 0;
  };
}

Action add_animate(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "animate",
      "Animate the mouth from a speech recording: align (or recognize) its phones, "
      "then synthesize as coart synth does");
  auto in = std::make_shared<SpeechInput>();
  auto model = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto output = std::make_shared<OutputOptions>();
  auto phones_out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto job = std::make_shared<SynthJob>();
  in->add(cmd);
  cmd->add_option("--model", *model, "Model file (.coart; default: the bundled model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--keys", job->keys, "Key shapes: model, means, or a key-set JSON file")
      ->capture_default_str();
  cmd->add_option("--fps", job->fps, "Frames per second")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  add_max_frames(cmd, *job);
  cmd->add_option("-o,--output", *out,
                  "Animation: .glb (the rig, animated; starts with the audio), .json, .csv or "
                  ".tsv (mouth cues)")
      ->required();
  add_output_options(cmd, *output);
  cmd->add_option("--phones", *phones_out, "Also write the timed phones (.TextGrid, .lab, .json)");
  const auto articulation = add_articulation_options(cmd, *job);
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  return [=]() {
    if (!cmd->parsed()) return -1;
    articulation();
    check_output_format(*out, *output);
    output->sound_file = in->audio;
    check_outputs_distinct(
        {in->audio, in->transcript, *model, job->keys, output->rig, output->target_map},
        {*out, *phones_out});
    job->load_model(*model);
    const AudioAlignment r = in->run();
    job->phones = r.phones;
    const SynthResult sr = run_synth(*job);
    OutputSet outputs;  // both or neither
    nlohmann::json s = sr.summary;
    s.update(write_animation(outputs, *out, sr, *output));
    if (!phones_out->empty()) write_phones(outputs, *phones_out, r);
    outputs.commit();
    s["output"] = *out;
    s["speech"] = in->audio;
    s["mode"] = r.recognized ? "recognized" : "aligned";
    s["duration"] = r.duration;
    if (*json) {
      std::cout << dump_json(s, 2) << "\n";
      return 0;
    }
    std::printf("%s %s: %zu phones, %.2f s; wrote %s (%zu frames at %g fps)\n",
                r.recognized ? "recognized" : "aligned", in->audio.c_str(), r.phones.size(),
                r.duration, out->c_str(), s["frames"].get<std::size_t>(), job->fps);
    return 0;
  };
}

}  // namespace coart::tool
