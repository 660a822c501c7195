// coart say: text -> Festival speech + segment times -> mouth animation beside the .wav.
#include "commands.hpp"

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#undef COART_DETAIL_INSIDE

#include <coart/io/read.hpp>
#include <coart/io/write.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

namespace coart::tool {

namespace {
namespace fs = std::filesystem;

/// A Scheme string literal.
std::string scheme_string(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

/// A shell word: `s` in single quotes (TMPDIR may hold any character).
std::string shell_word(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool have_command(const char* name) {
  return std::system(("command -v " + std::string(name) + " >/dev/null 2>&1").c_str()) == 0;
}

/// Run a Festival script (Festival's init file first: --script mode skips it); its output goes to
/// `log`. Returns the exit status.
int run_festival(const std::string& body, const fs::path& dir, const std::string& name,
                 const fs::path& log) {
  const fs::path scm = dir / (name + ".scm");
  write_file_atomically(scm.string(), "(load (path-append datadir \"init.scm\"))\n" + body);
  const std::string cmd =
      "festival --script " + shell_word(scm.string()) + " >" + shell_word(log.string()) + " 2>&1";
  return std::system(cmd.c_str());
}

/// The voice Festival has installed that `wanted` names ("kal_diphone" or "voice_kal_diphone"),
/// taken from Festival's own list, so no text of the user's reaches its Scheme.
std::string installed_voice(const std::string& wanted, const fs::path& dir) {
  const fs::path log = dir / "voices.txt";
  run_festival("(format t \"%l\\n\" (voice.list))\n", dir, "voices", log);
  std::string list = fs::exists(log) ? detail::read_file(log.string()) : "";
  const auto open = list.rfind('('), close = list.rfind(')');
  std::vector<std::string> voices;
  if (open != std::string::npos && close != std::string::npos && open < close)
    for (auto v : detail::split_ws(std::string_view(list).substr(open + 1, close - open - 1))) {
      const std::string name(detail::trim(v));
      const bool symbol = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
      });
      if (symbol) voices.push_back(name);
    }
  const std::string bare = wanted.rfind("voice_", 0) == 0 ? wanted.substr(6) : wanted;
  for (const auto& v : voices)
    if (v == bare) return v;
  std::string known;
  for (const auto& v : voices) known += (known.empty() ? "" : ", ") + v;
  throw OptionError("--voice '" + wanted + "': not an installed Festival voice (installed: " +
                    (known.empty() ? std::string("none") : known) + ")");
}

/// Festival speaks `text` into dir/speech.wav and its segments into dir/speech.segs.
void festival_say(const std::string& text, const fs::path& dir, const std::string& voice) {
  if (!have_command("festival"))
    throw OptionError(
        "coart say needs Festival: install the Debian packages festival and festvox-kallpc16k "
        "(scripts/setup does)");
  const std::string name = installed_voice(voice, dir);
  const fs::path wav = dir / "speech.wav", segs = dir / "speech.segs", log = dir / "festival.log";
  // The text goes in as a string literal, evaluated by `eval` since Utterance does not evaluate
  // its argument.
  std::string script = "(voice_" + name + ")\n";
  script += "(set! utt (eval (list 'Utterance 'Text " + scheme_string(text) + ")))\n";
  script += "(utt.synth utt)\n";
  script += "(utt.save.wave utt " + scheme_string(wav.string()) + " 'riff)\n";
  script += "(utt.save.segs utt " + scheme_string(segs.string()) + ")\n";
  const int rc = run_festival(script, dir, "say", log);
  if (rc != 0 || !fs::exists(wav) || !fs::exists(segs)) {
    std::string why = fs::exists(log) ? detail::read_file(log.string()) : "";
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    // the shell reports a crash of Festival as exit 128 + the signal
    const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    const std::string status = WIFSIGNALED(rc) ? "killed by signal " + std::to_string(WTERMSIG(rc))
                               : code > 128    ? "it crashed: signal " + std::to_string(code - 128)
                               : code >= 0     ? "exit " + std::to_string(code)
                                               : "status " + std::to_string(rc);
    throw IoError(Location{(dir / "say.scm").string()},
                  "Festival failed (" + status + ")" + (why.empty() ? "" : ": " + why));
  }
}
}  // namespace

Action add_say(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "say", "Speak TEXT with Festival and animate the mouth in sync (glTF, CSV, WAV)");
  auto text = std::make_shared<std::string>();
  auto model = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto wav = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  auto output = std::make_shared<OutputOptions>();
  auto voice = std::make_shared<std::string>("voice_kal_diphone");
  auto json = std::make_shared<bool>(false);
  auto job = std::make_shared<SynthJob>();
  cmd->add_option("text", *text, "What to say")->required();
  cmd->add_option("-o,--output", *out,
                  "Animation: .glb (the rig, animated), .json, .csv or .tsv (mouth cues)")
      ->required();
  cmd->add_option("--wav", *wav, "Write the speech here (in sync with the animation)");
  cmd->add_option("--csv", *csv, "Also write the curves as CSV");
  cmd->add_option("--model", *model, "Model file (default: the bundled model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--keys", job->keys, "Key shapes: model, means, or a key-set JSON file")
      ->capture_default_str();
  add_output_options(cmd, *output);
  cmd->add_option("--fps", job->fps, "Frames per second")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  add_max_frames(cmd, *job);
  cmd->add_option("--voice", *voice, "Festival voice, one of those installed")
      ->capture_default_str();
  const auto articulation = add_articulation_options(cmd, *job);
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  return [=]() {
    if (!cmd->parsed()) return -1;
    articulation();
    if (text->find_first_not_of(" \t\r\n") == std::string::npos)
      throw OptionError("say: the text is empty");
    const fs::path tmp = fs::temp_directory_path() / ("coart-say-" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    struct Cleanup {
      fs::path p;
      ~Cleanup() {
        std::error_code ec;
        fs::remove_all(p, ec);
      }
    } cleanup{tmp};
    check_output_format(*out, *output);
    output->sound_file = *wav;
    OutputOptions csv_output = *output;  // --csv: curves (or Live Link Face), never cues
    if (csv_output.format == "rhubarb") csv_output.format = "auto";
    if (!csv->empty()) check_output_format(*csv, csv_output);
    check_outputs_distinct({*model, job->keys, output->rig, output->target_map},
                           {*out, *csv, *wav});
    progress("Festival: speaking");
    festival_say(*text, tmp, *voice);
    progress_done();
    job->load_model(*model);
    job->phones = read_alignment((tmp / "speech.segs").string());
    const SynthResult r = run_synth(*job);
    OutputSet outputs;  // all three or none
    nlohmann::json s = r.summary;
    s.update(write_animation(outputs, *out, r, *output));
    if (!csv->empty()) write_animation(outputs, *csv, r, csv_output);
    if (!wav->empty()) outputs.add(*wav, detail::read_file((tmp / "speech.wav").string()));
    outputs.commit();
    s["output"] = *out;
    s["phones"] = job->phones.size();
    s["duration"] = job->phones.end();
    if (*json) {
      std::cout << detail::dump_json(s, 2) << "\n";
      return 0;
    }
    std::printf("said \"%s\": %zu phones, %.2f s; wrote %s (%zu frames at %g fps)%s%s%s%s\n",
                text->c_str(), job->phones.size(), job->phones.end(), out->c_str(),
                s["frames"].get<std::size_t>(), job->fps, wav->empty() ? "" : ", ", wav->c_str(),
                csv->empty() ? "" : ", ", csv->c_str());
    return 0;
  };
}

}  // namespace coart::tool
