// coart align and coart animate: a speech recording (with or without its text) -> timed phones
// (PocketSphinx) -> a TextGrid / label file / JSON, or straight on to animation as coart synth.
#include "tool.hpp"

#include <CLI/CLI.hpp>

#include <coart/core/text.hpp>
#include <coart/io/json.hpp>

#include <coart/audio/sphinx.hpp>
#include <coart/io/read.hpp>
#include <coart/io/write_alignment.hpp>
#include <coart/phone/compare.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>

namespace coart::tool {

namespace {
namespace fs = std::filesystem;

/// The words of a transcript file: a text file, or a TextGrid's "words" tier.
std::string transcript_of(const std::string& path) {
  if (lower_extension(path) != ".textgrid") {
    std::string text = read_file(path);
    refuse_sound_file(text, path, "a transcript", "give the recording first, its words after it");
    return text;
  }
  TextGridOptions o;  // a TextGrid's words tier: its non-empty intervals
  o.tier = "words";
  o.alignment.unknown = UnknownLabelPolicy::map_to(0);
  std::string words;
  for (const auto& w : read_textgrid(path, o).phones)
    if (!w.label.empty()) words += w.label + " ";
  return words;
}

/// The recordings a folder holds: files whose extension libsndfile reads, sorted by name.
std::vector<std::string> audio_files_in(const std::string& dir) {
  static const std::vector<std::string> exts{".wav",  ".flac", ".ogg", ".oga", ".opus", ".aif",
                                             ".aiff", ".au",   ".caf", ".w64", ".rf64", ".mp3"};
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() &&
        std::find(exts.begin(), exts.end(), lower_extension(e.path().string())) != exts.end())
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw IoError(Location{dir}, "the folder holds no audio files");
  return out;
}

/// `stem.txt`, else `stem.TextGrid`, in `dir`; "" when neither exists.
std::string find_by_stem(const fs::path& dir, const std::string& stem,
                         std::initializer_list<const char*> exts) {
  for (const char* e : exts)
    if (const fs::path p = dir / (stem + e); fs::is_regular_file(p)) return p.string();
  return "";
}

/// One recording of a batch: its transcript ("" = recognize) and reference ("" = none).
struct BatchItem {
  std::string audio, transcript, reference, output, phones_output;
  std::string error;  ///< found while gathering (no transcript where one was required)
};

/// What align and animate share: the recording(s), the text, and how to treat unknown words
/// and loud silences.
struct SpeechInput {
  std::vector<std::string> audio;
  std::string text, transcript, list, transcripts;
  const CLI::Option* text_option = nullptr;  // --text given, even as ""
  bool strict_words = false, strict = false, exact = false;
  double hint_penalty = SpeechOptions{}.skip_probability;
  std::string recognize = "words";
  unsigned jobs = 0;
  void add(CLI::App* cmd) {
    cmd->add_option("speech", audio,
                    "Speech recording(s): WAV (PCM or float), FLAC, OGG, ... (any rate, any "
                    "channels); several, or a folder of them, align in one run (-o FOLDER/)")
        ->check(CLI::ExistingPath);
    cmd->add_option("--list", list,
                    "A list file of recordings, one a line: AUDIO, or AUDIO<tab>TRANSCRIPT "
                    "(relative to the list's folder)")
        ->check(CLI::ExistingFile);
    auto* t = cmd->add_option("--text", text, "What is said (forced alignment)");
    text_option = t;
    cmd->add_option("--transcript", transcript,
                    "A text file of what is said, or a TextGrid (its \"words\" tier)")
        ->check(CLI::ExistingFile)
        ->excludes(t);
    cmd->add_option("--transcripts", transcripts,
                    "Several recordings: the folder of their transcripts, STEM.txt or "
                    "STEM.TextGrid (default: beside each recording; none there: recognize)")
        ->check(CLI::ExistingDirectory);
    cmd->add_flag("--strict-words", strict_words,
                  "A word not in the pronunciation dictionary is an error (default: its phones "
                  "are recognized, with a warning)");
    cmd->add_flag("--strict", strict,
                  "The transcript is exact (as --exact) and a silence as loud as speech (words "
                  "missing from it?) is an error (default: a warning naming it, and the "
                  "alignment is written)");
    cmd->add_flag("--exact", exact,
                  "The transcript is exact: no word of it is skipped and no speech is inserted "
                  "between its words (default: a text only roughly right aligns, each word "
                  "skipped and each stretch of speech not in it a warning)");
    cmd->add_option("--hint-penalty", hint_penalty,
                    "Text as a hint: the probability of each word skipped and of each stretch "
                    "of speech inserted (default 1e-30: no cost on a correct transcript; "
                    "1e-20 finds more words of a wrong one; above the search beam, 1e-60)")
        ->check(finite_range(1e-50, 0.5));
    cmd->add_option("--recognize", recognize,
                    "Without a transcript: words (recognize words with the language model, then "
                    "align their phones; the default) or phones (PocketSphinx's phone loop, "
                    "allphone)")
        ->check(CLI::IsMember({"words", "phones"}));
    cmd->add_option("--jobs,-j", jobs,
                    "Several recordings: decoders run at once (default: one per hardware thread)")
        ->check(CLI::Range(1u, 256u));
  }
  bool has_text() const { return !transcript.empty() || (text_option && text_option->count() > 0); }
  bool batch() const {
    return !list.empty() || !transcripts.empty() || audio.size() > 1 ||
           (audio.size() == 1 && fs::is_directory(audio[0]));
  }
  SpeechOptions options() const {
    SpeechOptions o;
    o.unknown_words_as_phones = !strict_words;
    o.strict = strict;
    o.skip_probability = o.insertion_probability = exact ? 0 : hint_penalty;
    o.recognition = recognize == "phones" ? SpeechOptions::Recognition::phones
                                          : SpeechOptions::Recognition::words;
    return o;
  }
  /// The one recording: read, then align (with text) or recognize (without); timing in seconds
  /// on `seconds`.
  AudioAlignment run(double* seconds = nullptr) const {
    if (audio.empty()) throw OptionError("give a speech recording");
    const std::string words = transcript.empty() ? text : transcript_of(transcript);
    if (has_text() && transcript_words(words).empty())
      throw OptionError(transcript.empty()
                            ? "--text: no words to align (leave --text out to recognize the phones)"
                            : transcript + ": no words");
    progress("reading " + audio[0]);
    const Audio a = read_audio(audio[0]);
    SpeechOptions o = options();
    o.warn = [](const std::string& m) {
      std::fprintf(stderr, "coart: warning: %s\n", printable_message(m).c_str());
    };
    const auto t0 = std::chrono::steady_clock::now();
    AudioAlignment r;
    if (has_text()) {
      progress("aligning the transcript");
      SpeechAligner aligner(o);
      r = aligner.align(a, words);
    } else {
      const char* what = recognize == "phones" ? "phones" : "words";
      progress(std::string("recognizing ") + what + " (no transcript)");
      SpeechRecognizer rec(o);
      r = rec.recognize(a, [what](double done, double total) {
        char m[96];
        std::snprintf(m, sizeof m, "recognizing %s (no transcript): %.0f of %.0f s", what, done,
                      total);
        progress(m);
      });
    }
    progress_done();
    if (seconds)
      *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.phones.source = audio[0];
    return r;
  }

  /// The recordings of a batch with their transcripts, outputs `out_dir/STEM<ext>` (and
  /// `phones_dir/STEM<phones_ext>`), references `compare_dir/STEM.TextGrid|.lab`. OptionError
  /// for options a batch does not take, or two recordings of one stem.
  std::vector<BatchItem> gather(const std::string& out_dir, const std::string& ext,
                                const std::string& phones_dir, const std::string& phones_ext,
                                const std::string& compare_dir) const {
    if (has_text())
      throw OptionError(
          "several recordings: give their transcripts with --transcripts FOLDER "
          "or a list file, not --text or --transcript");
    std::vector<std::pair<std::string, std::string>> inputs;  // audio, transcript
    for (const auto& a : audio)
      if (fs::is_directory(a))
        for (auto& f : audio_files_in(a)) inputs.emplace_back(std::move(f), "");
      else
        inputs.emplace_back(a, "");
    if (!list.empty()) {
      const fs::path base = fs::path(list).parent_path();
      const std::string body = read_file(list);
      refuse_sound_file(body, list, "a list of recordings");
      std::size_t line_no = 0, b = 0;
      while (b < body.size()) {
        std::size_t e = body.find('\n', b);
        if (e == std::string::npos) e = body.size();
        std::string line = body.substr(b, e - b);
        b = e + 1;
        ++line_no;
        while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back())))
          line.pop_back();
        const auto first = line.find_first_not_of(" \t");
        if (first == std::string::npos || line[first] == '#') continue;
        line = line.substr(first);
        std::size_t cut = line.find('\t');
        if (cut == std::string::npos) cut = line.find_first_of(" ");
        std::string a = line.substr(0, cut), t;
        if (cut != std::string::npos) {
          const auto ts = line.find_first_not_of(" \t", cut);
          if (ts != std::string::npos) t = line.substr(ts);
        }
        auto resolve = [&](const std::string& p) {
          const fs::path q = fs::path(p).is_absolute() ? fs::path(p) : base / p;
          if (!fs::is_regular_file(q))
            throw IoError(Location{list, line_no}, "no such file: " + q.string());
          return q.string();
        };
        inputs.emplace_back(resolve(a), t.empty() ? "" : resolve(t));
      }
    }
    if (inputs.empty()) throw OptionError("no recordings given");
    std::vector<BatchItem> items;
    std::unordered_map<std::string, std::string> stems;
    for (auto& [a, t] : inputs) {
      BatchItem it;
      it.audio = a;
      const std::string stem = fs::path(a).stem().string();
      if (auto [p, fresh] = stems.emplace(stem, a); !fresh)
        throw OptionError(a + " and " + p->second + " would write the same output (" + stem +
                          "): give them in separate runs");
      it.transcript = t;
      if (it.transcript.empty()) {
        const fs::path dir =
            transcripts.empty() ? fs::path(a).parent_path() : fs::path(transcripts);
        it.transcript = find_by_stem(dir, stem, {".txt", ".TextGrid", ".textgrid"});
        if (it.transcript.empty() && !transcripts.empty())
          it.error = "no transcript " + (dir / (stem + ".txt")).string() + " or .TextGrid";
      }
      if (!compare_dir.empty()) {
        it.reference = find_by_stem(compare_dir, stem, {".TextGrid", ".textgrid", ".lab"});
        if (it.reference.empty() && it.error.empty())
          it.error = "no reference " + (fs::path(compare_dir) / (stem + ".TextGrid")).string() +
                     " or .lab";
      }
      it.output = (fs::path(out_dir) / (stem + ext)).string();
      if (!phones_dir.empty())
        it.phones_output = (fs::path(phones_dir) / (stem + phones_ext)).string();
      check_outputs_distinct({it.audio, it.transcript, it.reference},
                             {it.output, it.phones_output});
      items.push_back(std::move(it));
    }
    return items;
  }
};

/// `-o` in a batch: a folder (created if missing). OptionError when it is a file.
void make_output_folder(const std::string& dir, const char* option) {
  if (dir.empty())
    throw OptionError(std::string("several recordings: give ") + option + " FOLDER/");
  std::error_code ec;
  const std::string e = lower_extension(dir);
  if ((fs::exists(dir, ec) && !fs::is_directory(dir, ec)) ||
      (!fs::exists(dir, ec) && (e == ".textgrid" || e == ".lab" || e == ".json" || e == ".glb" ||
                                e == ".csv" || e == ".tsv" || e == ".xml" || e == ".dat")))
    throw OptionError(std::string(option) + " " + dir +
                      ": several recordings write into a folder (FOLDER/), not a file");
  fs::create_directories(dir, ec);
  if (ec) throw IoError(Location{dir}, "cannot create the output folder: " + ec.message());
}

/// Words as a PhoneSequence over `vocabulary` (silence, "", "sil" and "sp", id 0), for comparing
/// word boundaries with compare_alignments.
PhoneSequence words_as_sequence(const std::vector<LabelInterval>& words,
                                std::unordered_map<std::string, PhoneId>& vocabulary) {
  PhoneSequence s;
  for (const auto& w : words) {
    TimedPhone p;
    const std::string l = PronunciationDictionary::lower(w.label);
    if (!(l.empty() || l == "sil" || l == "sp" || l == "<sil>"))
      p.id = vocabulary.emplace(l, static_cast<PhoneId>(vocabulary.size() + 1)).first->second;
    p.label = l;
    p.start = w.start;
    p.end = w.end;
    s.phones.push_back(std::move(p));
  }
  return s;
}

/// A reference's words: a TextGrid's "words" tier, or a label file's labels.
std::vector<LabelInterval> reference_words(const std::string& path) {
  AlignmentOptions ao;
  ao.unknown = UnknownLabelPolicy::map_to(0);
  PhoneSequence s;
  if (lower_extension(path) == ".textgrid") {
    TextGridOptions o;
    o.tier = "words";
    o.alignment = ao;
    s = read_textgrid(path, o);
  } else {
    LabelFileOptions lo;
    lo.alignment = ao;
    s = read_label_file(path, lo);
  }
  std::vector<LabelInterval> out;
  for (const auto& p : s.phones) out.push_back({p.start, p.end, p.label, 0});
  return out;
}

nlohmann::json comparison_json(const AlignmentComparison& c, bool words) {
  return {{words ? "reference_words" : "reference_phones", c.reference_phones},
          {words ? "words" : "phones", c.hypothesis_phones},
          {words ? "word_error_rate" : "phone_error_rate", c.phone_error_rate()},
          {"matched", c.matched},
          {"boundaries", c.errors.size()},
          {"median_ms", 1e3 * c.median()},
          {"within_20ms", c.within(0.02)},
          {"within_50ms", c.within(0.05)},
          {"bias_ms", 1e3 * c.bias()}};
}

AlignmentTiers tiers_of(const AudioAlignment& r) {
  return {phones_as_intervals(r.phones), r.words, r.duration,
          !r.recognized     ? ""
          : r.words.empty() ? "phones recognized without a transcript"
                            : "words recognized without a transcript, their phones aligned"};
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

/// Write one recording's outputs (called one file at a time).
using BatchWriter = std::function<void(OutputSet&, const BatchItem&, const AudioAlignment&)>;

/// One recording's result in a batch: its alignment and the seconds it took, or its error, and
/// its comparison with the reference.
struct BatchResult {
  AudioAlignment r;
  double seconds = 0;
  std::string error;
  std::optional<AlignmentComparison> compare;
};

/// The dictionary of a batch, loaded once: when any recording has a transcript, or words are
/// recognized; else none.
std::shared_ptr<const PronunciationDictionary> batch_dictionary(
    const SpeechOptions& so, const std::vector<BatchItem>& items) {
  if (so.recognition == SpeechOptions::Recognition::words ||
      std::any_of(items.begin(), items.end(),
                  [](const BatchItem& i) { return !i.transcript.empty(); }))
    return std::make_shared<PronunciationDictionary>(PronunciationDictionary::load(so.model.dict));
  return nullptr;
}

/// The decoders of one thread of a batch, each made when first needed.
struct BatchDecoders {
  const SpeechOptions& so;
  std::shared_ptr<const PronunciationDictionary> dict;
  std::optional<SpeechAligner> aligner;
  std::optional<SpeechRecognizer> recognizer;
};

/// The comparison of an alignment with the item's reference: its phones, or with
/// `compare_words` its words.
AlignmentComparison compare_with_reference(const BatchItem& it, const AudioAlignment& r,
                                           bool compare_words) {
  if (!compare_words) return compare_alignments(read_alignment(it.reference), r.phones);
  std::unordered_map<std::string, PhoneId> v;
  const auto ref = words_as_sequence(reference_words(it.reference), v);
  const auto hyp = words_as_sequence(r.words, v);
  std::vector<std::string> names(v.size() + 1, "sil");
  for (const auto& [w, id] : v) names[id] = w;
  return compare_alignments(ref, hyp, PhoneSet(names));
}

/// Read one recording, align it (with a transcript) or recognize it, and compare it with its
/// reference.
void decode_item(const BatchItem& it, bool compare_words, BatchDecoders& d, BatchResult& res) {
  if (!it.error.empty()) throw IoError(Location{it.audio}, it.error);
  const std::string words = it.transcript.empty() ? "" : transcript_of(it.transcript);
  if (!it.transcript.empty() && transcript_words(words).empty())
    throw OptionError(it.transcript + ": no words");
  const Audio a = read_audio(it.audio);
  const auto s0 = std::chrono::steady_clock::now();
  if (!it.transcript.empty()) {
    if (!d.aligner) d.aligner.emplace(d.so, d.dict);
    res.r = d.aligner->align(a, words);
  } else {
    if (!d.recognizer) d.recognizer.emplace(d.so, d.dict);
    res.r = d.recognizer->recognize(a);
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  res.r.phones.source = it.audio;
  if (!it.reference.empty()) res.compare = compare_with_reference(it, res.r, compare_words);
}

/// A failed recording's message: "coart: AUDIO: ...", in the tool's words.
std::string batch_error(const std::exception& e, const BatchItem& it) {
  std::string m = in_tool_words(e.what());
  if (m.rfind("coart: ", 0) != 0) m = "coart: " + m;
  if (m.find(it.audio) == std::string::npos) m = "coart: " + it.audio + ": " + m.substr(7);
  return m;
}

/// A batch run: its recordings and their results, the progress, and the summary.
struct Batch {
  const std::vector<BatchItem>& items;
  std::vector<BatchResult> results;
  bool compare_words = false;
  const char* verb = "";
  std::size_t jobs = 1, done = 0, failed = 0;
  double wall = 0;  ///< seconds, the whole batch

  /// Item `i` is done (called under the batch's mutex): its error or warnings on stderr, and the
  /// progress.
  void report(std::size_t i) {
    ++done;
    const BatchResult& res = results[i];
    if (!res.error.empty()) {
      ++failed;
      progress_done();
      std::fprintf(stderr, "%s\n", res.error.c_str());
    } else if (!res.r.warnings.empty()) {
      progress_done();
      for (const auto& m : res.r.warnings)
        std::fprintf(stderr, "coart: warning: %s: %s\n", printable_message(items[i].audio).c_str(),
                     printable_message(m).c_str());
    }
    progress(std::string(verb) + " " + std::to_string(done) + " of " +
             std::to_string(items.size()) + " files" +
             (failed ? " (" + std::to_string(failed) + " failed)" : ""));
  }

  /// What the summary adds up over the files.
  struct Totals {
    double audio_seconds = 0;
    std::size_t recognized = 0, warned = 0;
    AlignmentComparison pooled;
    bool compared = false;
  };

  /// Each file's figures (per_file of --json), added up in `t`.
  nlohmann::json files(Totals& t) const {
    nlohmann::json files = nlohmann::json::array();
    for (std::size_t i = 0; i < items.size(); ++i) {
      const BatchResult& res = results[i];
      nlohmann::json f{{"speech", items[i].audio}};
      if (!res.error.empty()) {
        f["error"] = res.error;
      } else {
        t.audio_seconds += res.r.duration;
        t.recognized += res.r.recognized;
        t.warned += !res.r.warnings.empty();
        f.update({{"output", items[i].output},
                  {"mode", res.r.recognized ? "recognized" : "aligned"},
                  {"duration", res.r.duration},
                  {"phones", res.r.phones.size()},
                  {"words", res.r.words.size()},
                  {"seconds", res.seconds},
                  {"warnings", res.r.warnings}});
        if (res.compare) {
          f["compare"] = comparison_json(*res.compare, compare_words);
          t.pooled.add(*res.compare);
          t.compared = true;
        }
      }
      files.push_back(std::move(f));
    }
    return files;
  }

  /// The summary as text: the totals, the files that failed or warned, the pooled comparison.
  void print(const Totals& t) const {
    const std::size_t n = items.size();
    std::printf(
        "%s %zu of %zu files (%zu recognized without a transcript, %zu with warnings): "
        "%.1f s of audio in %.1f s (%.1fx real time, %zu jobs)\n",
        verb, n - failed, n, t.recognized, t.warned, t.audio_seconds, wall,
        wall > 0 ? t.audio_seconds / wall : 0, jobs);
    for (std::size_t i = 0; i < n; ++i)
      if (!results[i].error.empty())
        std::printf("  failed: %s\n", items[i].audio.c_str());
      else if (!results[i].r.warnings.empty())
        std::printf("  %zu warning%s: %s\n", results[i].r.warnings.size(),
                    results[i].r.warnings.size() > 1 ? "s" : "", items[i].audio.c_str());
    if (t.compared)
      std::printf(
          "against the references: %s error rate %.1f%% (%zu reference %s), %zu "
          "boundaries of matched %s: median %.1f ms, %.1f%% within 20 ms, %.1f%% within "
          "50 ms, bias %+.1f ms\n",
          compare_words ? "word" : "phone", 100 * t.pooled.phone_error_rate(),
          t.pooled.reference_phones, compare_words ? "words" : "phones", t.pooled.errors.size(),
          compare_words ? "words" : "phones", 1e3 * t.pooled.median(), 100 * t.pooled.within(0.02),
          100 * t.pooled.within(0.05), 1e3 * t.pooled.bias());
  }

  /// Print the summary (or its JSON); the exit status: 1 when any file failed.
  int summary(bool json) const {
    Totals t;
    nlohmann::json per_file = files(t);
    nlohmann::json s{{"files", items.size()},
                     {"failed", failed},
                     {"recognized", t.recognized},
                     {"with_warnings", t.warned},
                     {"audio_seconds", t.audio_seconds},
                     {"seconds", wall},
                     {"jobs", jobs},
                     {"real_time_factor", wall > 0 ? t.audio_seconds / wall : 0}};
    if (t.compared) s["compare"] = comparison_json(t.pooled, compare_words);
    if (json) {
      s["per_file"] = std::move(per_file);
      std::cout << dump_json(s, 2) << "\n";
    } else {
      print(t);
    }
    return failed ? 1 : 0;
  }
};

/// Align (or recognize) every item, `jobs` decoders at once (0: one per hardware thread), the
/// dictionary loaded once; each file's outputs written as it finishes (atomically, through
/// `write`). A failing file is reported on stderr and the others go on. Prints a summary (or its
/// JSON); returns the exit status: 1 when any file failed.
int run_batch(const SpeechInput& in, std::vector<BatchItem> items, const BatchWriter& write,
              bool compare_words, bool json, const char* verb) {
  const std::size_t n = items.size();
  Batch batch{items, std::vector<BatchResult>(n), compare_words, verb};
  SpeechOptions so = in.options();
  so.model.check();
  const std::shared_ptr<const PronunciationDictionary> dict = batch_dictionary(so, items);
  batch.jobs = std::min<std::size_t>(
      in.jobs ? in.jobs : std::max(1u, std::thread::hardware_concurrency()), n);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;  // outputs, stderr, progress
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    BatchDecoders decoders{so, dict, std::nullopt, std::nullopt};
    for (std::size_t i; (i = next++) < n;) {
      const BatchItem& it = items[i];
      BatchResult& res = batch.results[i];
      try {
        decode_item(it, compare_words, decoders, res);
        std::lock_guard<std::mutex> lock(mutex);
        OutputSet outputs;
        write(outputs, it, res.r);
        outputs.commit();
        batch.report(i);
      } catch (const std::exception& e) {
        const std::string m = batch_error(e, it);
        std::lock_guard<std::mutex> lock(mutex);
        res.error = m;
        batch.report(i);
      }
    }
  };
  {
    std::vector<std::thread> threads;
    for (std::size_t k = 1; k < batch.jobs; ++k) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();
  }
  progress_done();
  batch.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return batch.summary(json);
}
}  // namespace

namespace {
/// The options of coart align.
struct AlignArgs {
  SpeechInput in;
  std::string out, compare;
  bool json = false;
  std::string ext = ".TextGrid";
  bool compare_words = false;
};

void add_align_options(CLI::App* cmd, AlignArgs& a) {
  a.in.add(cmd);
  cmd->add_option("-o,--output", a.out,
                  "Phones to write: .TextGrid (words and phones tiers), .lab (start end phone) or "
                  ".json; several recordings: a folder (STEM.TextGrid each, see --ext)");
  cmd->add_option("--compare", a.compare,
                  "Reference alignment (TextGrid or label file): print phone error rate and "
                  "boundary accuracy against it; several recordings: a folder of STEM.TextGrid "
                  "or STEM.lab")
      ->check(CLI::ExistingPath);
  cmd->add_flag("--compare-words", a.compare_words,
                "Several recordings: compare word boundaries with the references' words (their "
                "words tier, or a label file of words; sil and sp are silence)");
  cmd->add_option("--ext", a.ext,
                  "Several recordings: the outputs' format, .TextGrid, .lab or .json")
      ->capture_default_str();
  cmd->add_flag("--json", a.json, "Print the summary as JSON");
}

/// Several recordings: each one's phones written into the -o folder.
int align_batch(const AlignArgs& a) {
  const std::string e = lower_extension("x" + a.ext);
  if (e != ".textgrid" && e != ".lab" && e != ".json")
    throw OptionError("--ext " + a.ext + ": unknown phone format (use .TextGrid, .lab or .json)");
  if (!a.compare.empty() && !fs::is_directory(a.compare))
    throw OptionError("--compare " + a.compare + ": several recordings compare with a folder");
  auto items = a.in.gather(a.out, a.ext, "", "", a.compare);
  make_output_folder(a.out, "-o");
  return run_batch(
      a.in, std::move(items),
      [](OutputSet& o, const BatchItem& it, const AudioAlignment& r) {
        write_phones(o, it.output, r);
      },
      a.compare_words, a.json, "aligned");
}

/// One recording: the options it takes checked before any work.
void check_align_one(const AlignArgs& a) {
  if (a.compare_words) throw OptionError("--compare-words: for several recordings");
  if (!a.compare.empty() && fs::is_directory(a.compare))
    throw OptionError("--compare " + a.compare + ": a folder, for several recordings");
  if (a.out.empty() && a.compare.empty())
    throw OptionError("align: give -o PHONES (.TextGrid, .lab, .json) and/or --compare REF");
  if (!a.out.empty()) {
    const std::string e = lower_extension(a.out);
    if (e != ".textgrid" && e != ".lab" && e != ".json")
      throw OptionError("-o " + a.out + ": unknown phone format (use .TextGrid, .lab or .json)");
  }
  check_outputs_distinct({a.in.audio[0], a.in.transcript, a.compare}, {a.out});
}

/// The summary of one recording printed: what was found, how fast, and against --compare.
void print_align_one(const AlignArgs& a, const AudioAlignment& r, double seconds,
                     const nlohmann::json& s) {
  std::printf("%s %s: %zu phones, %zu words, %.2f s of audio in %.2f s (%.1fx real time)%s%s\n",
              r.recognized ? "recognized" : "aligned", a.in.audio[0].c_str(), r.phones.size(),
              r.words.size(), r.duration, seconds, seconds > 0 ? r.duration / seconds : 0,
              a.out.empty() ? "" : "; wrote ", a.out.c_str());
  if (!a.compare.empty()) {
    const auto& c = s["compare"];
    std::printf(
        "against %s: phone error rate %.1f%% (%zu reference phones), %zu boundaries of matched "
        "phones: median %.1f ms, %.1f%% within 20 ms, %.1f%% within 50 ms, bias %+.1f ms\n",
        a.compare.c_str(), 100 * c["phone_error_rate"].get<double>(),
        c["reference_phones"].get<std::size_t>(), c["boundaries"].get<std::size_t>(),
        c["median_ms"].get<double>(), 100 * c["within_20ms"].get<double>(),
        100 * c["within_50ms"].get<double>(), c["bias_ms"].get<double>());
  }
}

/// One recording: its phones written to -o and compared with --compare.
int align_one(const AlignArgs& a) {
  check_align_one(a);
  double seconds = 0;
  const AudioAlignment r = a.in.run(&seconds);
  OutputSet outputs;
  if (!a.out.empty()) write_phones(outputs, a.out, r);
  outputs.commit();
  nlohmann::json s{{"speech", a.in.audio[0]},
                   {"mode", r.recognized ? "recognized" : "aligned"},
                   {"duration", r.duration},
                   {"phones", r.phones.size()},
                   {"words", r.words.size()},
                   {"seconds", seconds},
                   {"real_time_factor", seconds > 0 ? r.duration / seconds : 0}};
  if (!a.out.empty()) s["output"] = a.out;
  if (!a.compare.empty()) {
    const PhoneSequence ref = read_alignment(a.compare);
    const AlignmentComparison c = compare_alignments(ref, r.phones);
    s["compare"] = comparison_json(c, false);
    s["compare"]["reference"] = a.compare;
  }
  if (a.json) {
    std::cout << dump_json(s, 2) << "\n";
    return 0;
  }
  print_align_one(a, r, seconds, s);
  return 0;
}

/// The options of coart animate.
struct AnimateArgs {
  SpeechInput in;
  std::string model, out;
  OutputOptions output;
  std::string phones_out;
  bool json = false;
  SynthJob job;
  std::string ext = ".glb";
  std::function<void()> articulation;  ///< fills job's articulation after parsing
};

void add_animate_options(CLI::App* cmd, AnimateArgs& a) {
  a.in.add(cmd);
  cmd->add_option("--model", a.model, "Model file (.coart; default: the bundled model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--keys", a.job.keys, "Key shapes: model, means, or a key-set JSON file")
      ->capture_default_str();
  cmd->add_option("--fps", a.job.fps, "Frames per second")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  add_max_frames(cmd, a.job);
  cmd->add_option("-o,--output", a.out,
                  "Animation: .glb (the rig, animated; starts with the audio), .json, .csv, or "
                  ".tsv, .xml or .dat (mouth cues); several recordings: a folder (STEM.glb each, "
                  "see --ext)")
      ->required();
  add_output_options(cmd, a.output);
  cmd->add_option("--phones", a.phones_out,
                  "Also write the timed phones (.TextGrid, .lab, .json); several recordings: a "
                  "folder (STEM.TextGrid each)");
  cmd->add_option(
         "--ext", a.ext,
         "Several recordings: the animations' format, .glb, .json, .csv, .tsv, .xml or .dat")
      ->capture_default_str();
  a.articulation = add_articulation_options(cmd, a.job);
  cmd->add_flag("--json", a.json, "Print the summary as JSON");
}

/// Several recordings: each one's animation (and phones) written into the folders.
int animate_batch(AnimateArgs& a) {
  check_output_format("x" + a.ext, a.output);
  auto items = a.in.gather(a.out, a.ext, a.phones_out, ".TextGrid", "");
  make_output_folder(a.out, "-o");
  if (!a.phones_out.empty()) make_output_folder(a.phones_out, "--phones");
  a.job.load_model(a.model);
  return run_batch(
      a.in, std::move(items),
      [&a](OutputSet& o, const BatchItem& it, const AudioAlignment& r) {
        a.job.phones = r.phones;
        const SynthResult sr = run_synth(a.job);
        OutputOptions oo = a.output;
        oo.sound_file = it.audio;
        write_animation(o, it.output, sr, oo);
        if (!it.phones_output.empty()) write_phones(o, it.phones_output, r);
      },
      false, a.json, "animated");
}

/// One recording: its animation (and phones) written, both or neither.
int animate_one(AnimateArgs& a) {
  check_output_format(a.out, a.output);
  a.output.sound_file = a.in.audio[0];
  check_outputs_distinct({a.in.audio[0], a.in.transcript, a.model, a.job.keys, a.output.rig,
                          a.output.target_map, a.output.head_motion},
                         {a.out, a.phones_out});
  a.job.load_model(a.model);
  const AudioAlignment r = a.in.run();
  a.job.phones = r.phones;
  const SynthResult sr = run_synth(a.job);
  OutputSet outputs;  // both or neither
  nlohmann::json s = sr.summary;
  s.update(write_animation(outputs, a.out, sr, a.output));
  if (!a.phones_out.empty()) write_phones(outputs, a.phones_out, r);
  outputs.commit();
  s["output"] = a.out;
  s["speech"] = a.in.audio[0];
  s["mode"] = r.recognized ? "recognized" : "aligned";
  s["duration"] = r.duration;
  if (a.json) {
    std::cout << dump_json(s, 2) << "\n";
    return 0;
  }
  std::printf("%s %s: %zu phones, %.2f s; wrote %s (%zu frames at %g fps)\n",
              r.recognized ? "recognized" : "aligned", a.in.audio[0].c_str(), r.phones.size(),
              r.duration, a.out.c_str(), s["frames"].get<std::size_t>(), a.job.fps);
  return 0;
}
}  // namespace

Action add_align(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "align",
      "Time the phones of a speech recording: forced alignment of its text, or phone "
      "recognition without one");
  auto a = std::make_shared<AlignArgs>();
  add_align_options(cmd, *a);
  return [=]() {
    if (!cmd->parsed()) return -1;
    if (a->in.audio.empty() && a->in.list.empty())
      throw OptionError("align: give a speech recording (or several, a folder, or --list FILE)");
    return a->in.batch() ? align_batch(*a) : align_one(*a);
  };
}

Action add_animate(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "animate",
      "Animate the mouth from a speech recording: align (or recognize) its phones, "
      "then synthesize as coart synth does");
  auto a = std::make_shared<AnimateArgs>();
  add_animate_options(cmd, *a);
  return [=]() {
    if (!cmd->parsed()) return -1;
    a->articulation();
    if (a->in.audio.empty() && a->in.list.empty())
      throw OptionError("animate: give a speech recording (or several, a folder, or --list FILE)");
    return a->in.batch() ? animate_batch(*a) : animate_one(*a);
  };
}

}  // namespace coart::tool
