// coart say: text -> Festival speech + segment times -> mouth animation beside the .wav.
#include "tool.hpp"

#include <CLI/CLI.hpp>

#include <coart/core/text.hpp>
#include <coart/io/json.hpp>

#include <coart/io/read.hpp>
#include <coart/io/write.hpp>

#include <sndfile.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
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

/// The temporary folder of one `say`: every file Festival writes there.
class SayFolder : public ScratchFolder {
 public:
  SayFolder()
      : ScratchFolder({"voices.scm", "say.scm", "batch.wav", "batch.segs", "speech.segs"}) {}
  fs::path operator/(const char* name) const { return fs::path(ScratchFolder::operator/(name)); }
};

/// Run a Festival script (Festival's init file first: --script mode skips it). Each line it
/// prints goes to `on_line` as it comes (progress); the whole output is returned with the exit
/// status. Festival is a child of this process: a signal that ends the tool ends it too.
std::pair<int, std::string> run_festival(const std::string& body, const SayFolder& dir,
                                         const char* name,
                                         const std::function<void(const std::string&)>& on_line) {
  const fs::path scm = dir / name;
  write_file_atomically(scm.string(), "(load (path-append datadir \"init.scm\"))\n" + body);
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) throw IoError(Location{scm.string()}, "cannot start Festival (pipe)");
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    throw IoError(Location{scm.string()}, "cannot start Festival (fork)");
  }
  if (pid == 0) {  // the child: stdout and stderr into the pipe, then Festival
    ::dup2(pipe_fd[1], STDOUT_FILENO);
    ::dup2(pipe_fd[1], STDERR_FILENO);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    const std::string path = scm.string();
    ::execlp("festival", "festival", "--script", path.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  child_process = pid;
  std::string all, line;
  char buf[4096];
  for (;;) {
    const ssize_t got = ::read(pipe_fd[0], buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    for (ssize_t i = 0; i < got; ++i) {
      if (all.size() < (1u << 20)) all += buf[i];  // the log, capped
      if (buf[i] != '\n') {
        line += buf[i];
        continue;
      }
      on_line(line);
      line.clear();
    }
  }
  ::close(pipe_fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  child_process = 0;
  return {status, all};
}

/// The voices Festival has installed, from its own list (names of letters, digits and '_').
std::vector<std::string> installed_voices(const SayFolder& dir) {
  const auto [status, list] =
      run_festival("(format t \"%l\\n\" (voice.list))\n", dir, "voices.scm", [](auto&) {});
  const auto open = list.rfind('('), close = list.rfind(')');
  std::vector<std::string> voices;
  if (open != std::string::npos && close != std::string::npos && open < close)
    for (auto v : split_ws(std::string_view(list).substr(open + 1, close - open - 1))) {
      const std::string name(trim(v));
      const bool symbol = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
      });
      if (symbol) voices.push_back(name);
    }
  return voices;
}

/// The voices `say` prefers, best first: Debian's festvox-us-slt-hts (an HTS voice), then
/// festvox-kallpc16k's diphone voice.
constexpr std::array<const char*, 2> preferred_voices = {"cmu_us_slt_arctic_hts", "kal_diphone"};

/// The voice `say` speaks with by default: the first of preferred_voices installed, else the
/// first installed; "" when none is.
std::string default_voice(const std::vector<std::string>& voices) {
  for (const char* p : preferred_voices)
    if (std::find(voices.begin(), voices.end(), p) != voices.end()) return p;
  return voices.empty() ? "" : voices.front();
}

/// The voice Festival has installed that `wanted` names ("kal_diphone" or "voice_kal_diphone";
/// "" for default_voice()), taken from Festival's own list, so no text of the user's reaches
/// its Scheme.
std::string installed_voice(const std::string& wanted, const SayFolder& dir) {
  const std::vector<std::string> voices = installed_voices(dir);
  if (wanted.empty()) {
    if (voices.empty())
      throw OptionError(
          "Festival has no voice installed: install festvox-us-slt-hts or festvox-kallpc16k");
    return default_voice(voices);
  }
  const std::string bare = wanted.rfind("voice_", 0) == 0 ? wanted.substr(6) : wanted;
  for (const auto& v : voices)
    if (v == bare) return v;
  std::string known;
  for (const auto& v : voices) known += (known.empty() ? "" : ", ") + v;
  throw OptionError("--voice '" + wanted + "': not an installed Festival voice (installed: " +
                    (known.empty() ? std::string("none") : known) + ")");
}

/// The Scheme that speaks sentences [first, last) of `sentences` into dir/batch.wav and their
/// segments into dir/batch.segs, the segment times offset by `offset` seconds.
std::string batch_script(const std::string& voice, const std::vector<std::string>& sentences,
                         std::size_t first, std::size_t last, double offset, const SayFolder& dir) {
  std::string script = "(voice_" + voice + ")\n";
  script += "(set! coart-segs (fopen " + scheme_string((dir / "batch.segs").string()) +
            " \"w\"))\n(set! coart-waves nil)\n(set! coart-offset " + format_number(offset) + ")\n";
  // Each sentence goes in as a string literal, evaluated by `eval` since Utterance does not
  // evaluate its argument. The waves are joined pairwise at the end (appending each to one
  // growing wave would copy it again for every sentence).
  script += R"((define (coart-duration w)
  (/ (cadr (assoc 'num_samples (wave.info w))) (cadr (assoc 'sample_rate (wave.info w)))))
(define (coart-say k text)
  (let ((utt (utt.synth (eval (list 'Utterance 'Text text)))))
    (mapcar (lambda (s) (format coart-segs "%f 100 %s\n" (+ coart-offset (item.feat s 'end))
                                (item.name s)))
            (utt.relation.items utt 'Segment))
    (set! coart-waves (cons (utt.wave utt) coart-waves))
    (set! coart-offset (+ coart-offset (coart-duration (car coart-waves))))
    (format t "coart-sentence %d\n" k)))
(define (coart-join waves)
  (while (cdr waves)
    (let ((joined nil))
      (while waves
        (set! joined (cons (if (cdr waves) (wave.append (car waves) (cadr waves)) (car waves))
                           joined))
        (set! waves (if (cdr waves) (cddr waves) nil)))
      (set! waves (reverse joined))))
  (car waves))
)";
  for (auto k = first; k < last; ++k)
    script += "(coart-say " + std::to_string(k + 1) + " " + scheme_string(sentences[k]) + ")\n";
  script += "(fclose coart-segs)\n";
  script += "(wave.save (coart-join (reverse coart-waves)) " +
            scheme_string((dir / "batch.wav").string()) + " 'riff)\n";
  return script;
}

/// Why Festival failed, from its exit status and its output (without our progress lines).
[[noreturn]] void festival_failed(int rc, const std::string& log, const fs::path& script) {
  std::string why;
  for (auto l : split(log, "\n", false))
    if (l.rfind("coart-sentence ", 0) != 0) why += std::string(l) + "\n";
  while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
  if (why.size() > 2000) why = why.substr(0, 2000) + "...";
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  const std::string status = WIFSIGNALED(rc) ? "it crashed: signal " + std::to_string(WTERMSIG(rc))
                             : code == 127   ? "it could not be run"
                             : code >= 0     ? "exit " + std::to_string(code)
                                             : "status " + std::to_string(rc);
  throw IoError(Location{script.string()},
                "Festival failed (" + status + ")" + (why.empty() ? "" : ": " + why));
}

/// Append the samples of a 16-bit mono WAV to `samples` (its rate must be `rate`, or set it).
void append_wave(const fs::path& path, std::vector<short>& samples, int& rate) {
  SF_INFO info{};
  const std::unique_ptr<SNDFILE, int (*)(SNDFILE*)> f(sf_open(path.c_str(), SFM_READ, &info),
                                                      sf_close);
  if (!f)
    throw IoError(Location{path.string()},
                  std::string("Festival's speech: ") + sf_strerror(nullptr));
  if (info.channels != 1 || (rate != 0 && info.samplerate != rate))
    throw IoError(Location{path.string()}, "Festival's speech changed its channels or rate");
  rate = info.samplerate;
  const auto at = samples.size();
  samples.resize(at + static_cast<std::size_t>(info.frames));
  const auto got = sf_read_short(f.get(), samples.data() + at, info.frames);
  samples.resize(at + static_cast<std::size_t>(std::max<sf_count_t>(got, 0)));
}

/// The speech Festival made: 16-bit mono samples at `rate`.
struct Speech {
  std::vector<short> samples;
  int rate = 0;

  /// As a WAV file into `f` (what OutputSet::add_written takes); false when writing fails.
  bool write_wav(std::FILE* f) const {
    SF_INFO info{};
    info.samplerate = rate;
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    std::fflush(f);
    const std::unique_ptr<SNDFILE, int (*)(SNDFILE*)> w(sf_open_fd(fileno(f), SFM_WRITE, &info, 0),
                                                        sf_close);
    const auto n = static_cast<sf_count_t>(samples.size());
    return w && sf_write_short(w.get(), samples.data(), n) == n;
  }
};

/// Festival speaks `text`; its segments go into dir/speech.segs, one
/// utterance per sentence (split_sentences), `batch` sentences per Festival process, so time
/// and memory grow linearly with the text; the tool joins the batches.
Speech festival_say(const std::string& text, const SayFolder& dir, const std::string& voice,
                    std::string* used, std::size_t batch = 100) {
  if (!have_command("festival"))
    throw OptionError(
        "coart say needs Festival: install the Debian packages festival and festvox-us-slt-hts "
        "(or festvox-kallpc16k; scripts/setup installs both)");
  const std::string name = installed_voice(voice, dir);
  *used = name;
  const auto sentences = split_sentences(text);
  const std::string of = " of " + std::to_string(sentences.size());
  Speech speech;
  std::string segs = "#\n";  // the header Festival's own segment files have
  for (std::size_t first = 0; first < sentences.size(); first += batch) {
    const auto last = std::min(sentences.size(), first + batch);
    const double offset =
        speech.rate ? static_cast<double>(speech.samples.size()) / speech.rate : 0.0;
    const auto [rc, log] =
        run_festival(batch_script(name, sentences, first, last, offset, dir), dir, "say.scm",
                     [&](const std::string& line) {
                       if (line.rfind("coart-sentence ", 0) == 0)
                         progress("Festival: spoke sentence " + line.substr(15) + of);
                     });
    if (WIFSIGNALED(rc) && (WTERMSIG(rc) == SIGINT || WTERMSIG(rc) == SIGTERM)) {
      progress_done();
      std::raise(WTERMSIG(rc));  // interrupted: end as the user asked (the handler cleans up)
    }
    if (rc != 0 || !fs::exists(dir / "batch.wav") || !fs::exists(dir / "batch.segs")) {
      progress_done();
      festival_failed(rc, log, dir / "say.scm");
    }
    segs += read_file((dir / "batch.segs").string());
    append_wave(dir / "batch.wav", speech.samples, speech.rate);
  }
  progress_done();
  write_file_atomically((dir / "speech.segs").string(), segs);
  return speech;
}

/// The options of coart say.
struct SayArgs {
  std::string text, model, out, wav, csv;
  OutputOptions output;
  std::string voice;
  bool json = false;
  SynthJob job;
  const CLI::Option* out_option = nullptr;
  const CLI::Option* voice_option = nullptr;
  std::function<void()> articulation;  ///< fills job's articulation after parsing
};

void add_say_options(CLI::App* cmd, SayArgs& a) {
  cmd->add_option("text", a.text, "What to say (required but with --voice list)");
  a.out_option = cmd->add_option(
      "-o,--output", a.out,
      "Animation: .glb (the rig, animated), .json, .csv, or .tsv, .xml or .dat (mouth cues)");
  cmd->add_option("--wav", a.wav, "Write the speech here (in sync with the animation)");
  cmd->add_option("--csv", a.csv, "Also write the curves as CSV");
  cmd->add_option("--model", a.model, "Model file (default: the bundled model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--keys", a.job.keys, "Key shapes: model, means, or a key-set JSON file")
      ->capture_default_str();
  add_output_options(cmd, a.output);
  cmd->add_option("--fps", a.job.fps, "Frames per second")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  add_max_frames(cmd, a.job);
  a.voice_option =
      cmd->add_option("--voice", a.voice,
                      "Festival voice, one of those installed (default: cmu_us_slt_arctic_hts, "
                      "Debian's festvox-us-slt-hts, when installed, else kal_diphone); --voice "
                      "alone or --voice list lists those installed")
          ->expected(0, 1);
  a.articulation = add_articulation_options(cmd, a.job);
  cmd->add_flag("--json", a.json, "Print the summary as JSON");
}

/// --voice list: the voices installed, and the default among them.
int list_voices(bool json) {
  const SayFolder tmp;
  if (!have_command("festival"))
    throw OptionError(
        "coart say needs Festival: install the Debian packages festival and "
        "festvox-us-slt-hts (scripts/setup does)");
  const std::vector<std::string> voices = installed_voices(tmp);
  const std::string chosen = default_voice(voices);
  if (json) {
    std::cout << dump_json({{"voices", voices}, {"default", chosen}}, 2) << "\n";
    return 0;
  }
  std::printf("Festival voices installed (--voice NAME):\n");
  for (const auto& v : voices) std::printf("  %s%s\n", v.c_str(), v == chosen ? "  (default)" : "");
  if (voices.empty()) std::printf("  none: install festvox-us-slt-hts\n");
  return 0;
}

/// The outputs checked before Festival speaks; returns the options of --csv: curves (or Live
/// Link Face), never cues, without -o's DAT options or the rig's target map.
OutputOptions check_say_outputs(SayArgs& a) {
  check_output_format(a.out, a.output);
  a.output.sound_file = a.wav;
  OutputOptions csv_output = a.output;
  if (csv_output.format == "rhubarb") csv_output.format = "auto";
  csv_output.dat_frame_rate = 0;  // the DAT options are -o's
  csv_output.dat_preston_blair = false;
  if (csv_output.format != "livelink") csv_output.head_motion.clear();
  csv_output.target_map.clear();                           // the rig's, for -o .glb
  if (!a.csv.empty() && lower_extension(a.csv) != ".csv")  // curves, never cues (.tsv)
    throw OptionError("--csv " + a.csv + ": the curves are written as .csv");
  if (!a.csv.empty()) check_output_format(a.csv, csv_output);
  check_outputs_distinct(
      {a.model, a.job.keys, a.output.rig, a.output.target_map, a.output.head_motion},
      {a.out, a.csv, a.wav});
  return csv_output;
}

/// The summary printed: what was said (a long text by its start), and what was written.
void print_said(const SayArgs& a, const nlohmann::json& s, const std::string& voice_used) {
  std::string said = a.text;
  if (said.size() > 60) {
    std::size_t cut = 57;  // not inside a UTF-8 sequence
    while (cut > 0 && (static_cast<unsigned char>(said[cut]) & 0xC0) == 0x80) --cut;
    said = said.substr(0, cut) + "...";
  }
  std::printf("said \"%s\" (%s): %zu phones, %.2f s; wrote %s (%zu frames at %g fps)%s%s%s%s\n",
              said.c_str(), voice_used.c_str(), a.job.phones.size(), a.job.phones.end(),
              a.out.c_str(), s["frames"].get<std::size_t>(), a.job.fps, a.wav.empty() ? "" : ", ",
              a.wav.c_str(), a.csv.empty() ? "" : ", ", a.csv.c_str());
}

/// Speak the text with Festival, animate its phones, and write the animation, the curves and
/// the speech: all three or none.
int run_say(SayArgs& a) {
  if (a.text.empty() && a.out_option->count() == 0)
    throw OptionError("say: give the text to say and -o OUT (--voice list lists the voices)");
  if (a.out_option->count() == 0) throw OptionError("say: give -o OUT, the animation to write");
  a.articulation();
  if (a.text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw OptionError("say: the text is empty");
  const SayFolder tmp;
  const OutputOptions csv_output = check_say_outputs(a);
  progress("Festival: speaking");
  std::string voice_used;
  const Speech speech = festival_say(a.text, tmp, a.voice, &voice_used);
  progress_done();
  a.job.load_model(a.model);
  a.job.phones = read_alignment((tmp / "speech.segs").string());
  const SynthResult r = run_synth(a.job);
  OutputSet outputs;  // all three or none
  nlohmann::json s = r.summary;
  s.update(write_animation(outputs, a.out, r, a.output));
  if (!a.csv.empty()) write_animation(outputs, a.csv, r, csv_output);
  if (!a.wav.empty()) outputs.add_written(a.wav, [&](std::FILE* f) { return speech.write_wav(f); });
  outputs.commit();
  s["output"] = a.out;
  s["phones"] = a.job.phones.size();
  s["duration"] = a.job.phones.end();
  s["voice"] = voice_used;
  s["sample_rate"] = speech.rate;
  if (a.json) {
    std::cout << dump_json(s, 2) << "\n";
    return 0;
  }
  print_said(a, s, voice_used);
  return 0;
}
}  // namespace

Action add_say(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "say", "Speak TEXT with Festival and animate the mouth in sync (glTF, CSV, WAV)");
  auto a = std::make_shared<SayArgs>();
  add_say_options(cmd, *a);
  return [=]() {
    if (!cmd->parsed()) return -1;
    if (a->voice_option->count() > 0 && (a->voice.empty() || a->voice == "list"))
      return list_voices(a->json);
    return run_say(*a);
  };
}

}  // namespace coart::tool
