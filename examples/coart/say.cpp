// coart say: text -> Festival speech + segment times -> mouth animation beside the .wav.
#include "commands.hpp"

#include <coart/io/read.hpp>
#include <coart/io/write.hpp>

#include <unistd.h>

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

bool have_command(const char* name) {
  return std::system(("command -v " + std::string(name) + " >/dev/null 2>&1").c_str()) == 0;
}

/// Festival speaks `text` into dir/speech.wav and its segments into dir/speech.segs.
void festival_say(const std::string& text, const fs::path& dir, const std::string& voice) {
  if (!have_command("festival"))
    throw OptionError(
        "coart say needs Festival: install the Debian packages festival and festvox-kallpc16k "
        "(scripts/setup does)");
  const fs::path scm = dir / "say.scm", wav = dir / "speech.wav", segs = dir / "speech.segs",
                 log = dir / "festival.log";
  // --script mode skips Festival's init file: load it first. The text goes in as a string
  // literal, evaluated by `eval` since Utterance does not evaluate its argument.
  std::string script = "(load (path-append datadir \"init.scm\"))\n";
  script += "(" + voice + ")\n";
  script += "(set! utt (eval (list 'Utterance 'Text " + scheme_string(text) + ")))\n";
  script += "(utt.synth utt)\n";
  script += "(utt.save.wave utt " + scheme_string(wav.string()) + " 'riff)\n";
  script += "(utt.save.segs utt " + scheme_string(segs.string()) + ")\n";
  write_file_atomically(scm.string(), script);
  const std::string cmd = "festival --script '" + scm.string() + "' >'" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0 || !fs::exists(wav) || !fs::exists(segs)) {
    std::string why = fs::exists(log) ? detail::read_file(log.string()) : "";
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    throw IoError(Location{scm.string()},
                  "Festival failed (exit " + std::to_string(rc) + "): " + why +
                      (voice == "voice_kal_diphone" ? " (is festvox-kallpc16k installed?)" : ""));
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
  auto rig = std::make_shared<std::string>();
  auto voice = std::make_shared<std::string>("voice_kal_diphone");
  auto json = std::make_shared<bool>(false);
  auto job = std::make_shared<SynthJob>();
  cmd->add_option("text", *text, "What to say")->required();
  cmd->add_option("-o,--output", *out, "Animation: .glb (the rig, animated), .json or .csv")
      ->required();
  cmd->add_option("--wav", *wav, "Write the speech here (in sync with the animation)");
  cmd->add_option("--csv", *csv, "Also write the curves as CSV");
  cmd->add_option("--model", *model, "Model file (default: the bundled model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--keys", job->keys, "Key shapes: model, means, or a key-set JSON file")
      ->capture_default_str();
  cmd->add_option("--rig", *rig, "Rig .glb (default: the bundled ICT mouth rig)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--fps", job->fps, "Frames per second")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--voice", *voice, "Festival voice function")->capture_default_str();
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
    progress("Festival: speaking");
    festival_say(*text, tmp, *voice);
    progress_done();
    job->load_model(*model);
    job->phones = read_alignment((tmp / "speech.segs").string());
    const SynthResult r = run_synth(*job);
    write_animation(*out, r, *rig);
    if (!csv->empty()) write_animation(*csv, r, *rig);
    if (!wav->empty())
      write_file_atomically(*wav, detail::read_file((tmp / "speech.wav").string()));
    nlohmann::json s = r.summary;
    s["output"] = *out;
    s["phones"] = job->phones.size();
    s["duration"] = job->phones.end();
    if (*json) {
      std::cout << s.dump(2) << "\n";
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
