#pragma once
/// \file sphinx.hpp
/// Speech audio -> timed phones with PocketSphinx (the Debian packages libpocketsphinx-dev and
/// pocketsphinx-en-us): forced alignment of a transcript, phone recognition without one, and a
/// streaming recognizer fed by audio chunks. Needs the coart::audio CMake target; not included by
/// coart/coart.hpp.
///
/// Forced alignment (align_transcript): the transcript's words are looked up in the CMU
/// dictionary shipped with the acoustic model (every alternative pronunciation, `word(2)`, ...),
/// and turned into a finite-state grammar whose arcs are single phones: optional silence (or
/// noise) before, between and after the words, then the phones of one of each word's
/// pronunciations. PocketSphinx's FSG search decodes the audio against it with context-dependent
/// (triphone) models; every arc is its own dictionary entry, so the best path's segments give each
/// phone's frames (10 ms) and the word it belongs to. The transcript is a hint: each word may
/// be skipped (SpeechOptions::skip_probability) and fillers or spoken noise may be inserted
/// between words (insertion_probability), each one reported as a warning with its time. A path
/// that does not reach the grammar's end, or one that skips more than a third of the words, means
/// the transcript does not fit the audio: an Error, never a partial result.
///
/// Recognition without a transcript (SpeechRecognizer): PocketSphinx recognizes words with the
/// shipped word language model (en-us.lm.bin), then the recognized words are force-aligned as
/// above; phone recognition (PhoneRecognizer, PhoneStream) is PocketSphinx's allphone search with
/// the shipped phone language model (en-us-phone.lm.bin), the fallback. Results are marked
/// `recognized`.
///
/// Output: ARPAbet phones (PocketSphinx's SIL and noise fillers become coart's "sil") as a
/// coart::PhoneSequence, plus a word tier.
///
/// Example:
///     coart::Audio a = coart::read_audio("take.wav");
///     coart::SpeechAligner aligner;                          // the installed en-us model
///     coart::AudioAlignment r = aligner.align(a, "this was easy for us");
///     for (const auto& p : r.phones.phones) std::printf("%s %.2f %.2f\n", ...);

#include <coart/audio/read_audio.hpp>
#include <coart/phone/alignment.hpp>

#include <pocketsphinx.h>
#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/err.h>
#include <sphinxbase/fe.h>
#include <sphinxbase/fsg_model.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace coart {

/// Where the PocketSphinx model files are. Default: $COART_SPHINX_MODEL, else Debian's
/// pocketsphinx-en-us (/usr/share/pocketsphinx/model/en-us).
struct SphinxModel {
  std::string hmm;       ///< acoustic model directory
  std::string dict;      ///< pronunciation dictionary (CMU format)
  std::string phone_lm;  ///< phone language model for recognition
  std::string lm;        ///< word language model for recognition of words

  static SphinxModel installed() {
    const char* env = std::getenv("COART_SPHINX_MODEL");
    const std::string dir = env && *env ? env : "/usr/share/pocketsphinx/model/en-us";
    return {dir + "/en-us", dir + "/cmudict-en-us.dict", dir + "/en-us-phone.lm.bin",
            dir + "/en-us.lm.bin"};
  }
  /// Throws IoError naming the first missing file, with how to install it; the word language
  /// model only when `words` (recognition of words needs it, nothing else does).
  void check(bool words = false) const {
    for (const auto* p : {&hmm, &dict, &phone_lm, &lm})
      if ((p != &lm || words) && !std::filesystem::exists(*p))
        throw IoError(Location{*p},
                      "PocketSphinx model file missing (install the Debian package "
                      "pocketsphinx-en-us, or set COART_SPHINX_MODEL to a model directory)");
  }
};

/// A CMU-format pronunciation dictionary: `word PH ON ES`, alternatives as `word(2) ...`.
class PronunciationDictionary {
 public:
  static PronunciationDictionary load(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw IoError(Location{path}, "cannot open the pronunciation dictionary");
    PronunciationDictionary d;
    d.source_ = path;
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line[0] == ';') continue;
      std::size_t i = line.find_first_of(" \t");
      if (i == std::string::npos) continue;
      std::string word = line.substr(0, i);
      if (auto p = word.find('('); p != std::string::npos && p > 0 && word.back() == ')')
        word.resize(p);
      std::vector<std::string> phones;
      while (i < line.size()) {
        const auto b = line.find_first_not_of(" \t\r", i);
        if (b == std::string::npos || line[b] == '#') break;
        const auto e = line.find_first_of(" \t\r", b);
        phones.push_back(line.substr(b, e == std::string::npos ? std::string::npos : e - b));
        i = e == std::string::npos ? line.size() : e;
      }
      if (!phones.empty()) d.entries_[lower(word)].push_back(std::move(phones));
    }
    return d;
  }
  /// Every pronunciation of `word` (lower-cased), or nullptr.
  const std::vector<std::vector<std::string>>* find(const std::string& word) const {
    auto it = entries_.find(lower(word));
    return it == entries_.end() ? nullptr : &it->second;
  }
  std::size_t size() const { return entries_.size(); }
  const std::string& source() const { return source_; }

  static std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  }

 private:
  std::unordered_map<std::string, std::vector<std::vector<std::string>>> entries_;
  std::string source_;
};

/// The words of a transcript: lower-cased, split at white space and punctuation (apostrophes
/// inside words kept: "don't").
inline std::vector<std::string> transcript_words(const std::string& text) {
  std::vector<std::string> words;
  std::string w;
  auto flush = [&] {
    while (!w.empty() && w.back() == '\'') w.pop_back();
    std::size_t b = 0;
    while (b < w.size() && w[b] == '\'') ++b;
    if (b < w.size()) words.push_back(w.substr(b));
    w.clear();
  };
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '\'' || u >= 0x80)
      w += static_cast<char>(std::tolower(u));
    else
      flush();
  }
  flush();
  return words;
}

/// A number as English words ("1984" -> nineteen eighty four is not attempted: "one thousand nine
/// hundred eighty four"); digits only, below a million; otherwise empty.
inline std::vector<std::string> number_words(const std::string& token) {
  if (token.empty() || token.size() > 6 ||
      token.find_first_not_of("0123456789") != std::string::npos)
    return {};
  static const char* ones[] = {"zero",    "one",     "two",       "three",    "four",
                               "five",    "six",     "seven",     "eight",    "nine",
                               "ten",     "eleven",  "twelve",    "thirteen", "fourteen",
                               "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"};
  static const char* tens[] = {"",      "",      "twenty",  "thirty", "forty",
                               "fifty", "sixty", "seventy", "eighty", "ninety"};
  std::vector<std::string> w;
  auto below_thousand = [&](int n) {
    if (n >= 100) {
      w.push_back(ones[n / 100]);
      w.push_back("hundred");
      n %= 100;
    }
    if (n >= 20) {
      w.push_back(tens[n / 10]);
      if (n % 10) w.push_back(ones[n % 10]);
    } else if (n > 0) {
      w.push_back(ones[n]);
    }
  };
  const int n = std::stoi(token);
  if (n == 0) return {"zero"};
  if (n >= 1000) {
    below_thousand(n / 1000);
    w.push_back("thousand");
  }
  below_thousand(n % 1000);
  return w;
}

/// Timed phones and words from audio.
struct AudioAlignment {
  PhoneSequence phones;              ///< ARPAbet; silences as "sil"
  std::vector<LabelInterval> words;  ///< the transcript's words (empty when recognized)
  bool recognized = false;           ///< true: phone recognition without a transcript
  double duration = 0;               ///< of the audio, seconds
  double score_per_frame = 0;        ///< acoustic log-likelihood per frame (natural log)
  /// What the alignment doubts (a silence as loud as speech, a word not in the dictionary), one
  /// message each; also given to SpeechOptions::warn.
  std::vector<std::string> warnings;
};

struct SpeechOptions {
  SphinxModel model = SphinxModel::installed();
  double beam = 1e-60;           ///< HMM beam (alignment); wider is slower but never loses the path
  double word_beam = 1e-50;      ///< phone-exit beam (alignment)
  double silence_penalty = 0.5;  ///< probability of an optional silence between words
  bool noise = true;             ///< allow PocketSphinx's noise filler where silence may be
  /// A word not in the dictionary: false = Error naming it; true = recognize its phones (any
  /// sequence of one or more) and tell `warn`.
  bool unknown_words_as_phones = false;
  std::function<void(const std::string&)> warn;  ///< warnings (nullptr: none)
  /// A silence of 0.3 s or more whose frames are this often as loud as the aligned speech may
  /// be words missing from the transcript: a warning naming the stretch (an Error when `strict`);
  /// 0 = no check. The bundled takes peak at 0.4.
  double loud_silence_share = 0.6;
  /// The transcript is exact: a loud silence is an Error, not a warning, and no word is skipped
  /// nor speech inserted (skip_probability and insertion_probability are taken as 0).
  bool strict = false;
  /// The transcript as a hint: each word may be skipped (not said), at this probability; each
  /// one skipped is a warning naming it and where it would have been. 0 = every word is said.
  /// It must stay well inside the beam (1e-60): at 1e-50 a path through a skip is pruned and a
  /// transcript with words too many no longer aligns (measured on the bundled takes). 1e-30
  /// (with insertion_probability) is the largest that aligns correct transcripts of 160 GRID
  /// training sentences exactly as well as the exact alignment does; larger ones (1e-20) find
  /// more words of wrong transcripts of short read sentences but skip words that were said
  /// (docs/evaluation.md).
  double skip_probability = 1e-30;
  /// Speech not in the transcript (a filler, an extra word) between words, or before the first
  /// or after the last: any phones, the first at this probability, each next one at
  /// `insertion_continue`; each stretch is a warning naming its time, its neighbours and its
  /// phones. 0 = none.
  double insertion_probability = 1e-30;
  double insertion_continue = 0.02;
  /// The most phones a second of audio can hold: a transcript whose words need more (each word
  /// its shortest pronunciation, an unknown word one phone) is refused before any decoding, so
  /// a transcript far too long for its audio costs nothing. Fast speech is 15 to 20 phones a
  /// second, and PocketSphinx's phone models take at least 30 ms (3 frames) each.
  double max_phones_per_second = 33;
  /// Seconds added to every boundary: PocketSphinx's segments start ~10 ms early against
  /// hand and Montreal Forced Aligner boundaries (measured on the bundled takes).
  double boundary_shift = 0.01;
  // recognition
  /// How recognition without a transcript works. `words` (the default): PocketSphinx
  /// recognizes words with the word language model (SphinxModel::lm) and its dictionary, and
  /// the phones of the recognized words are force-aligned as a transcript's are; a piece whose
  /// words cannot be aligned, or where no word is recognized, falls back to phones. `phones`:
  /// PocketSphinx's allphone search with the phone language model only.
  enum class Recognition { words, phones };
  Recognition recognition = Recognition::words;
  /// Recognition of words: most HMMs active per frame (speed against accuracy; PocketSphinx's
  /// default of 30000 is 2x slower and 3 points better in phone error rate on the bundled takes).
  int word_recognition_hmms = 5000;
  double recognition_beam = 1e-20;
  double language_weight = 2.0;
  int recognition_hmms = 3000;  ///< most HMMs active per frame (speed against accuracy)
  /// Recognition decodes at most this many seconds at once, cut in pauses (PhoneRecognizer),
  /// so an hour of audio needs the memory of one piece.
  double recognition_piece = 60;
  /// PhoneStream ends its utterance and starts the next at the first silence it gives out after
  /// this many seconds (after twice as many, at once), so a stream of hours decodes in the time
  /// and memory of one utterance of this length.
  double stream_utterance = 30;
  /// PhoneStream searches context-independent phones (allphone_ci): streamed with a lag of 0.05 s
  /// on the bundled 13.8 s cut of BEAT2 2_scott_0_2_2 (`coart live --fast`), 1.2 s of CPU in
  /// all against 44 s with triphones (too slow for live audio), for a phone error rate of 66.7%
  /// against 70.3% (the triphone search revises more of its best path after the lag).
  bool stream_ci_phones = true;
  /// PhoneStream gives out a silence still going on in pieces of at least this many seconds
  /// (final as its phones are), so that frames keep coming while nobody speaks.
  double stream_silence_piece = 0.2;
};

namespace detail {

/// A PocketSphinx decoder, configured from `-name value` pairs; logging off.
class SphinxDecoder {
 public:
  explicit SphinxDecoder(std::vector<std::string> args) {
    err_set_logfp(nullptr);
    args.insert(args.begin(), "coart");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    config_ = cmd_ln_parse_r(nullptr, ps_args(), static_cast<int32>(argv.size() - 1),
                             argv.data() + 1, TRUE);
    if (!config_) throw Error("PocketSphinx: invalid configuration");
    ps_ = ps_init(config_);
    if (!ps_) {
      cmd_ln_free_r(config_);
      throw Error("PocketSphinx: cannot load the model (is pocketsphinx-en-us installed?)");
    }
  }
  ~SphinxDecoder() {
    if (ps_) ps_free(ps_);
    if (config_) cmd_ln_free_r(config_);
  }
  SphinxDecoder(const SphinxDecoder&) = delete;
  SphinxDecoder& operator=(const SphinxDecoder&) = delete;
  ps_decoder_t* get() const { return ps_; }

  /// frames per second of the front end
  int frame_rate() const { return static_cast<int>(cmd_ln_int_r(config_, "-frate")); }

  struct Segment {
    std::string word;
    int start = 0, end = 0;  ///< frames, end exclusive
    int ascr = 0;
  };
  /// The best path's segments (call after ps_end_utt, or during an utterance).
  std::vector<Segment> segments() const {
    std::vector<Segment> out;
    for (ps_seg_t* s = ps_seg_iter(ps_); s; s = ps_seg_next(s)) {
      Segment g;
      g.word = ps_seg_word(s);
      ps_seg_frames(s, &g.start, &g.end);
      g.end += 1;
      int32 ascr = 0, lscr = 0, lback = 0;
      ps_seg_prob(s, &ascr, &lscr, &lback);
      g.ascr = ascr;
      out.push_back(std::move(g));
    }
    return out;
  }
  /// Decode one whole utterance. Its features come from a front end of its own: the decoder's
  /// front end keeps its noise estimate (-remove_noise) from one utterance to the next, so the
  /// same recording would align a little differently after others; this way every recording
  /// aligns as the first one of a fresh decoder does.
  void decode(const Audio& a) {
    const auto pcm = to_pcm16(a.samples.data(), a.samples.size());
    std::unique_ptr<fe_t, int (*)(fe_t*)> fe(fe_init_auto_r(config_), fe_free);
    if (!fe) throw Error("PocketSphinx: cannot set up the front end");
    std::size_t n = pcm.size();
    int32 frames = 0;
    if (fe_process_frames(fe.get(), nullptr, &n, nullptr, &frames, nullptr) < 0)
      throw Error("PocketSphinx: decoding failed");
    std::unique_ptr<mfcc_t*, void (*)(void*)> cep(
        static_cast<mfcc_t**>(ckd_calloc_2d(static_cast<std::size_t>(frames) + 1,
                                            static_cast<std::size_t>(fe_get_output_size(fe.get())),
                                            sizeof(mfcc_t))),
        ckd_free_2d);
    const int16* p = pcm.data();
    n = pcm.size();
    int32 tail = 0;
    if (fe_start_utt(fe.get()) < 0 ||
        fe_process_frames(fe.get(), &p, &n, cep.get(), &frames, nullptr) < 0 ||
        fe_end_utt(fe.get(), cep.get()[frames], &tail) < 0)
      throw Error("PocketSphinx: decoding failed");
    if (ps_start_utt(ps_) < 0) throw Error("PocketSphinx: cannot start the utterance");
    if (ps_process_cep(ps_, cep.get(), frames + tail, FALSE, TRUE) < 0)
      throw Error("PocketSphinx: decoding failed");
    if (ps_end_utt(ps_) < 0) throw Error("PocketSphinx: decoding failed");
  }
  /// The best path's score per frame (natural log), after an utterance.
  double score_per_frame() const {
    int32 score = 0;
    if (!ps_get_hyp(ps_, &score)) return -INFINITY;
    const int n = ps_get_n_frames(ps_);
    return n > 0 ? log_of(score) / n : 0;
  }
  /// A search score in natural log: PocketSphinx's search keeps its log scores (base 1.0001)
  /// shifted right by 10 bits (SENSCR_SHIFT, not in its public headers).
  double log_of(int sphinx_log) const {
    return 1024.0 * logmath_log_to_ln(ps_get_logmath(ps_), sphinx_log);
  }

 private:
  cmd_ln_t* config_ = nullptr;
  ps_decoder_t* ps_ = nullptr;
};

/// The phones of the fillers a transcript leaves out (um, uh, ah, er, hmm, mm: the CMU
/// dictionary's).
inline const std::vector<std::vector<std::string>>& filler_phones() {
  static const std::vector<std::vector<std::string>> f{{"AH", "M"}, {"AH"},      {"AA"},
                                                       {"ER"},      {"HH", "M"}, {"M"}};
  return f;
}

/// The acoustic model's speech phones (ARPAbet, no stress).
inline const std::vector<std::string>& sphinx_phones() {
  static const std::vector<std::string> p = [] {
    const auto names = PhoneSet::arpabet().names();
    return std::vector<std::string>(names.begin() + 1, names.end());
  }();
  return p;
}

inline std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

inline void check_rate(const Audio& a) {
  if (a.rate != 16000)
    throw OptionError("PocketSphinx needs 16 kHz audio: read it with read_audio (which resamples)");
}

/// A PocketSphinx phone or filler as a coart label: fillers and SIL -> "sil".
inline std::string arpabet_label(const std::string& w) {
  if (w.empty() || w == "SIL" || w == "<sil>" || w == "<s>" || w == "</s>" || w[0] == '+' ||
      w[0] == '[' || w == "NULL")
    return "sil";
  return w;
}

/// Merge adjacent silences, fill gaps with silence, check times.
inline PhoneSequence finish_phones(std::vector<LabelInterval> iv, const std::string& source,
                                   const std::string& format) {
  std::vector<LabelInterval> merged;
  for (auto& p : iv) {
    if (!merged.empty() && p.start > merged.back().end + 1e-9)
      merged.push_back({merged.back().end, p.start, "sil", 0});
    if (!merged.empty() && p.label == "sil" && merged.back().label == "sil")
      merged.back().end = p.end;
    else
      merged.push_back(std::move(p));
  }
  return to_phone_sequence(merged, source, format);
}

inline std::vector<std::string> recognizer_args(const SpeechOptions& o, bool live) {
  // the empty dictionary PocketSphinx requires: the null device, so no file is shared in $TMPDIR
  static const std::filesystem::path empty = "/dev/null";
  std::vector<std::string> a{"-hmm",
                             o.model.hmm,
                             "-dict",
                             empty.string(),
                             "-allphone",
                             o.model.phone_lm,
                             "-beam",
                             sci(o.recognition_beam),
                             "-pbeam",
                             sci(o.recognition_beam),
                             "-lw",
                             sci(o.language_weight),
                             "-maxhmmpf",
                             std::to_string(o.recognition_hmms),
                             "-remove_silence",
                             "no",
                             "-logfn",
                             "/dev/null"};
  if (live) a.insert(a.end(), {"-cmn", "live"});
  if (live && o.stream_ci_phones) a.insert(a.end(), {"-allphone_ci", "yes"});
  return a;
}

/// The recognizer's segments of an utterance of `n_frames` frames, `duration` s, that starts
/// `offset` s into the audio, as phones appended to `phones`.
inline void append_recognized(const SphinxDecoder& d, const SpeechOptions& o, int n_frames,
                              double duration, double offset, std::vector<LabelInterval>& phones) {
  const double fr = d.frame_rate();
  for (const auto& s : d.segments()) {
    const double t0 = s.start == 0 ? 0.0 : std::min(duration, s.start / fr + o.boundary_shift);
    const double t1 =
        s.end >= n_frames ? duration : std::min(duration, s.end / fr + o.boundary_shift);
    if (t1 > t0) phones.push_back({offset + t0, offset + t1, arpabet_label(s.word), 0});
  }
}

/// Recognized phones as the result for `audio`: silence to its end, adjacent silences merged.
inline AudioAlignment recognized_result(std::vector<LabelInterval> phones, const Audio& audio) {
  AudioAlignment r;
  r.recognized = true;
  r.duration = audio.duration();
  if (phones.empty()) throw Error("recognize: " + audio.source + ": no phones recognized");
  if (phones.back().end < r.duration) phones.push_back({phones.back().end, r.duration, "sil", 0});
  r.phones = finish_phones(std::move(phones), audio.source, "PocketSphinx phone recognition");
  return r;
}

/// Where recognition cuts `a` into pieces of at most `seconds`: each cut at the quietest 10 ms
/// of the piece's last sixth (a pause, where the speech has one). [first, last) sample ranges.
inline std::vector<std::pair<std::size_t, std::size_t>> recognition_pieces(const Audio& a,
                                                                           double seconds) {
  const std::size_t n = a.samples.size(), hop = static_cast<std::size_t>(a.rate / 100);
  const auto most = static_cast<std::size_t>(std::max(seconds, 1.0) * a.rate);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t start = 0; start < n;) {
    std::size_t end = n - start < most + static_cast<std::size_t>(a.rate) ? n : start + most;
    if (end < n) {  // (no last piece shorter than a second)
      double quietest = INFINITY;
      std::size_t cut = end;
      for (std::size_t at = end - most / 6; at + hop <= end; at += hop) {
        double e = 0;
        for (std::size_t i = at; i < at + hop; ++i) e += double(a.samples[i]) * a.samples[i];
        if (e < quietest) quietest = e, cut = at + hop / 2;
      }
      end = cut;
    }
    out.emplace_back(start, end);
    start = end;
  }
  return out;
}

/// Calls f(piece, offset) for each piece of `a` that recognition_pieces() cuts (at most `seconds`
/// each, cut in pauses): `piece` holds its samples (rate and source as `a`'s), `offset` is
/// where it starts in `a` (seconds). One buffer serves every piece.
template <class F>
void for_each_piece(const Audio& a, double seconds, F&& f) {
  Audio piece;
  piece.rate = a.rate;
  piece.source = a.source;
  for (const auto& [first, last] : recognition_pieces(a, seconds)) {
    piece.samples.assign(a.samples.begin() + static_cast<std::ptrdiff_t>(first),
                         a.samples.begin() + static_cast<std::ptrdiff_t>(last));
    f(static_cast<const Audio&>(piece), static_cast<double>(first) / a.rate);
  }
}

/// Speech the alignment calls silence: the longest run of silence whose frames are mostly as loud
/// as the aligned speech (median level of the frames inside phones, minus 10 dB). A transcript
/// that leaves words out puts them there. Returns {start, end} seconds, or {0, 0}.
inline std::pair<double, double> loud_silence(const Audio& a, const PhoneSequence& phones,
                                              double* loud_share = nullptr) {
  const std::size_t hop = static_cast<std::size_t>(a.rate / 100), win = hop * 5 / 2;
  const std::size_t n = a.samples.size() > win ? (a.samples.size() - win) / hop + 1 : 0;
  std::vector<double> db(n);
  for (std::size_t f = 0; f < n; ++f) {
    double e = 1e-10;
    for (std::size_t i = 0; i < win; ++i)
      e += double(a.samples[f * hop + i]) * a.samples[f * hop + i];
    db[f] = 10 * std::log10(e / static_cast<double>(win));
  }
  auto frame = [&](double t) {
    return std::min(n, static_cast<std::size_t>(std::max(0.0, t * 100)));
  };
  std::vector<double> speech;
  for (const auto& p : phones.phones)
    if (p.id != 0)
      for (std::size_t f = frame(p.start); f < frame(p.end); ++f) speech.push_back(db[f]);
  if (speech.empty()) return {0, 0};
  std::nth_element(speech.begin(), speech.begin() + static_cast<std::ptrdiff_t>(speech.size() / 2),
                   speech.end());
  const double level = speech[speech.size() / 2] - 10;
  std::pair<double, double> worst{0, 0};
  double worst_share = 0;
  for (const auto& p : phones.phones) {
    if (p.id != 0 || p.duration() < 0.3) continue;
    std::size_t loud = 0, total = 0;
    for (std::size_t f = frame(p.start); f < frame(p.end); ++f, ++total) loud += db[f] > level;
    const double share = total ? static_cast<double>(loud) / static_cast<double>(total) : 0;
    if (share > worst_share) worst_share = share, worst = {p.start, p.end};
  }
  if (loud_share) *loud_share = worst_share;
  return worst;
}

/// The search of one alignment, as PocketSphinx's finite-state grammar will hold it: states
/// 0 .. n_state - 1, arcs that each say one dictionary word (one phone) and null arcs.
struct AlignGraph {
  struct Arc {
    int word = -1;             ///< -1: a silence, -2: inserted (not in the transcript)
    std::string label, phone;  ///< coart's label, PocketSphinx's phone
  };
  std::unordered_map<std::string, Arc> arcs;  ///< by dictionary word
  int n_state = 0, start = 0, final = 0;
  std::vector<std::tuple<int, int, std::string>> trans;      // from, to, dict word
  std::vector<std::tuple<int, int, std::string>> loop_arcs;  // phone loops of unknown words
  std::vector<std::pair<int, int>> nulls, skip_nulls;        // skip_nulls: probability 1
  std::vector<std::tuple<int, int, int32>> extra_nulls;      // from, to, log probability
  std::vector<std::tuple<int, int, std::string, int32>> extra_arcs;
};

/// What reading an alignment notes beside its words: phones not in the transcript (insertions)
/// and words not in the audio (skips), as warnings; and whether the transcript fits at all.
class AlignmentNotes {
 public:
  AlignmentNotes(const std::vector<std::string>& words, std::vector<std::string>& warnings)
      : words_(words), warnings_(warnings) {}

  int last_word = -1;  ///< the last transcript word aligned

  /// An inserted phone at t0..t1, joined to the insertion before it.
  void inserted(double t0, double t1, const std::string& phone) {
    if (!insertion_) insertion_ = Insertion{t0, t1, ""};
    insertion_->end = t1;
    insertion_->phones += " " + (phone == "+SPN+" ? std::string("(spoken noise)") : phone);
  }
  /// The insertion before word `next_word` (-1 or past the end: after the last word) is over.
  void end_insertion(int next_word) {
    if (!insertion_) return;
    const std::string where = last_word < 0 ? "before " + quoted(next_word)
                              : next_word < 0 || next_word >= static_cast<int>(words_.size())
                                  ? "after " + quoted(last_word)
                                  : "between " + quoted(last_word) + " and " + quoted(next_word);
    char m[120];
    std::snprintf(m, sizeof m, "%.2f s at %.2f..%.2f s ", insertion_->end - insertion_->start,
                  insertion_->start, insertion_->end);
    warnings_.push_back(m + where + " is not in the transcript: aligned as the phones" +
                        insertion_->phones);
    insertion_.reset();
  }
  /// Words last_word + 1 .. w - 1 are not said (at time t).
  void skip_to(int w, double t) {
    for (int k = last_word + 1; k < w; ++k) {
      skipped_.push_back(k);
      char m[80];
      std::snprintf(m, sizeof m, " (word %d of %zu) is not in the audio: skipped at %.2f s", k + 1,
                    words_.size(), t);
      warnings_.push_back(quoted(k) + m);
    }
  }
  /// Error unless every word was aligned, some phone was, and at most a third of the words
  /// were skipped (a hint mostly wrong is no hint).
  void check_fits(const std::string& source, bool any_phone) const {
    const std::size_t n = words_.size();
    const bool too_many = skipped_.size() > 2 && 3 * skipped_.size() > n;
    if (last_word + 1 != static_cast<int>(n) || !any_phone || too_many)
      throw Error(
          "align: " + source + ": the transcript does not fit the audio (" +
          (too_many
               ? std::to_string(skipped_.size()) + " of " + std::to_string(n) + " words not heard"
               : std::to_string(last_word + 1) + " of " + std::to_string(n) + " words aligned" +
                     (last_word + 1 < static_cast<int>(n)
                          ? ", first unaligned: " + quoted(last_word + 1)
                          : std::string())) +
          ")");
  }

 private:
  struct Insertion {
    double start = 0, end = 0;
    std::string phones;
  };
  std::string quoted(int w) const { return "'" + words_[static_cast<std::size_t>(w)] + "'"; }

  const std::vector<std::string>& words_;
  std::vector<std::string>& warnings_;
  std::optional<Insertion> insertion_;
  std::vector<int> skipped_;
};

}  // namespace detail

/// Forced alignment of transcripts with one loaded acoustic model and dictionary. One aligner
/// decodes one recording at a time; for several at once, give each thread its own aligner, all
/// sharing one dictionary (load it once with PronunciationDictionary::load).
class SpeechAligner {
 public:
  explicit SpeechAligner(SpeechOptions o = {}) : SpeechAligner(std::move(o), nullptr) {}
  /// With a shared dictionary (nullptr: load the model's).
  SpeechAligner(SpeechOptions o, std::shared_ptr<const PronunciationDictionary> dictionary)
      : o_(std::move(o)), dict_(std::move(dictionary)) {
    o_.model.check();
    if (!dict_)
      dict_ =
          std::make_shared<PronunciationDictionary>(PronunciationDictionary::load(o_.model.dict));
    empty_dict_ = "/dev/null";  // the empty dictionary PocketSphinx requires, shared with no one
    decoder_.emplace(std::vector<std::string>{"-hmm",
                                              o_.model.hmm,
                                              "-dict",
                                              empty_dict_.string(),
                                              "-beam",
                                              detail::sci(o_.beam),
                                              "-wbeam",
                                              detail::sci(o_.word_beam),
                                              "-pbeam",
                                              detail::sci(o_.word_beam),
                                              "-bestpath",
                                              "no",
                                              "-fsgusefiller",
                                              "no",
                                              "-maxhmmpf",
                                              "-1",
                                              "-wip",
                                              "1.0",
                                              "-pip",
                                              "1.0",
                                              "-remove_silence",
                                              "no",
                                              "-logfn",
                                              "/dev/null"});
  }

  const PronunciationDictionary& dictionary() const { return *dict_; }

  /// Align `text` (words separated by spaces or punctuation) to the audio. Throws Error naming
  /// an out-of-vocabulary word, or when the transcript does not fit the audio.
  AudioAlignment align(const Audio& audio, const std::string& text) {
    detail::check_rate(audio);
    const auto words = transcript_words(text);
    if (words.empty()) throw OptionError("align: the transcript has no words");
    std::vector<std::string> warnings;
    const Pronunciations prons = pronunciations(words, warnings);
    check_phone_rate(audio, words, prons);
    const detail::AlignGraph graph = alignment_graph(words, prons);
    set_alignment_search(graph);
    decoder_->decode(audio);
    AudioAlignment r = read_alignment(audio, words, graph, warnings);
    check_loud_silence(audio, r, warnings);
    for (const auto& m : warnings)
      if (o_.warn) o_.warn(m);
    r.warnings = std::move(warnings);
    return r;
  }

 private:
  /// Each transcript word's pronunciations (nullptr: unknown, its phones recognized).
  using Pronunciations = std::vector<const std::vector<std::vector<std::string>>*>;

  /// The pronunciations of `words`: the dictionary's, or a number's spelled out; an unknown word
  /// is an Error unless unknown_words_as_phones (then a warning).
  Pronunciations pronunciations(const std::vector<std::string>& words,
                                std::vector<std::string>& warnings) {
    Pronunciations prons;
    for (const auto& w : words) {
      const auto* p = dict_->find(w);
      if (!p) p = spelled(w);
      if (!p && !o_.unknown_words_as_phones)
        throw Error("align: the word '" + w + "' is not in the pronunciation dictionary (" +
                    dict_->source() +
                    "): spell it as it sounds, or add it to a copy of the dictionary");
      if (!p)
        warnings.push_back("'" + w +
                           "' is not in the pronunciation dictionary: its phones are recognized");
      prons.push_back(p);
    }
    return prons;
  }

  /// Error when the words need more phones a second than max_phones_per_second.
  void check_phone_rate(const Audio& audio, const std::vector<std::string>& words,
                        const Pronunciations& prons) const {
    std::size_t phones_needed = 0;
    for (const auto* p : prons) {
      std::size_t fewest = 1;  // an unknown word: one phone at the least
      if (p && !p->empty()) {
        fewest = p->front().size();
        for (const auto& pron : *p) fewest = std::min(fewest, pron.size());
      }
      phones_needed += fewest;
    }
    if (static_cast<double>(phones_needed) > o_.max_phones_per_second * audio.duration()) {
      char m[200];
      std::snprintf(m, sizeof m,
                    "the transcript does not fit the audio: its %zu words need at least %zu "
                    "phones, more than %.0f a second in %.2f s of audio",
                    words.size(), phones_needed, o_.max_phones_per_second, audio.duration());
      throw Error("align: " + audio.source + ": " + m);
    }
  }

  /// Builds the search of one alignment: its words added to the decoder's dictionary as they
  /// are needed, one per phone (named by the utterance's prefix and a count).
  class GraphBuilder {
   public:
    GraphBuilder(ps_decoder_t* ps, std::string prefix, const std::vector<std::string>& words,
                 detail::AlignGraph& g)
        : ps_(ps), lmath_(ps_get_logmath(ps)), prefix_(std::move(prefix)), words_(words), g_(g) {}

    int new_state() { return g_.n_state++; }
    int32 log(double p) const { return logmath_log(lmath_, p); }
    /// A dictionary word of one phone, for transcript word `word` (-1 a silence, -2 inserted).
    std::string add_word(const std::string& phone, int word, bool silence) {
      const std::string name = prefix_ + std::to_string(g_.arcs.size());
      if (ps_add_word(ps_, name.c_str(), phone.c_str(), FALSE) < 0)
        throw Error("align: PocketSphinx does not know the phone '" + phone + "' (word '" +
                    (word >= 0 ? words_[static_cast<std::size_t>(word)] : std::string("sil")) +
                    "')");
      g_.arcs[name] = {word, silence || phone[0] == '+' ? "sil" : phone, phone};
      return name;
    }
    /// The one dictionary word of an inserted phone.
    std::string inserted_phone(const std::string& ph) {
      auto it = inserted_.find(ph);
      if (it == inserted_.end()) it = inserted_.emplace(ph, add_word(ph, -2, false)).first;
      return it->second;
    }
    /// Insertions at boundary b: b -filler-> g -null-> b, and b -noise-> g (-noise-> g)*.
    void insertions(int b, double insert_p, double insertion_continue) {
      const int g = new_state();
      const int32 first = log(insert_p);
      for (const auto& filler : detail::filler_phones()) {
        int from = b;
        for (std::size_t k = 0; k < filler.size(); ++k) {
          const int to = k + 1 == filler.size() ? g : new_state();
          g_.extra_arcs.emplace_back(from, to, inserted_phone(filler[k]), k ? 0 : first);
          from = to;
        }
      }
      g_.extra_arcs.emplace_back(b, g, inserted_phone("+SPN+"), first);
      g_.extra_arcs.emplace_back(g, g, inserted_phone("+SPN+"), log(insertion_continue));
      g_.extra_nulls.emplace_back(g, b, 0);
    }
    /// Word w from state `after` to state `next`: a chain per pronunciation, or for an unknown
    /// word 1 .. n phones, any of them (n from its spelling).
    void word(std::size_t w, const std::vector<std::vector<std::string>>* prons, int after,
              int next) {
      if (!prons) {
        const std::size_t n = std::clamp<std::size_t>(words_[w].size(), 2, 12);
        int s = after;
        for (std::size_t k = 0; k < n; ++k) {
          const int t = k + 1 == n ? next : new_state();
          for (const auto& ph : detail::sphinx_phones())
            g_.loop_arcs.emplace_back(s, t, add_word(ph, static_cast<int>(w), false));
          if (k > 0) {
            g_.nulls.emplace_back(s, next);
            g_.skip_nulls.emplace_back(s, next);
          }
          s = t;
        }
        return;
      }
      for (const auto& pron : *prons) {
        int s = after;
        for (std::size_t k = 0; k < pron.size(); ++k) {
          const int t = k + 1 == pron.size() ? next : new_state();
          g_.trans.emplace_back(s, t, add_word(pron[k], static_cast<int>(w), false));
          s = t;
        }
      }
    }

   private:
    ps_decoder_t* ps_;
    logmath_t* lmath_;
    std::string prefix_;
    const std::vector<std::string>& words_;
    detail::AlignGraph& g_;
    std::unordered_map<std::string, std::string> inserted_;  // phone -> its dictionary word
  };

  /// The search: states b_w (before word w's optional silence) and b'_w (after it), each word's
  /// chains between b'_w and b_(w+1); skips and insertions unless strict.
  detail::AlignGraph alignment_graph(const std::vector<std::string>& words,
                                     const Pronunciations& prons) {
    detail::AlignGraph g;
    GraphBuilder add(decoder_->get(), "u" + std::to_string(utterance_++) + "_", words, g);
    const double skip_p = o_.strict ? 0 : o_.skip_probability;
    const double insert_p = o_.strict ? 0 : o_.insertion_probability;
    int b = add.new_state();
    g.start = b;
    for (std::size_t w = 0; w <= words.size(); ++w) {
      if (insert_p > 0) add.insertions(b, insert_p, o_.insertion_continue);
      const int after = add.new_state();
      g.nulls.emplace_back(b, after);
      g.trans.emplace_back(b, after, add.add_word("SIL", -1, true));
      if (o_.noise) g.trans.emplace_back(b, after, add.add_word("+NSN+", -1, true));
      if (w == words.size()) {
        b = after;
        break;
      }
      const int next = add.new_state();
      if (skip_p > 0) g.extra_nulls.emplace_back(after, next, add.log(skip_p));
      add.word(w, prons[w], after, next);
      b = next;
    }
    g.final = b;
    return g;
  }

  /// The graph as PocketSphinx's finite-state search, made the decoder's current search.
  void set_alignment_search(const detail::AlignGraph& g) {
    ps_decoder_t* ps = decoder_->get();
    logmath_t* lmath = ps_get_logmath(ps);
    fsg_model_t* fsg = fsg_model_init("coart_align", lmath, 1.0f, g.n_state);
    fsg->start_state = g.start;
    fsg->final_state = g.final;
    const int32 sil_logp = logmath_log(lmath, o_.silence_penalty);
    const int32 skip_logp = logmath_log(lmath, 1 - o_.silence_penalty);
    for (auto& [from, to, name] : g.trans) {
      const bool sil = g.arcs.at(name).word < 0;
      fsg_model_trans_add(fsg, from, to, sil ? sil_logp : 0, fsg_model_word_add(fsg, name.c_str()));
    }
    const int32 loop_logp = logmath_log(lmath, 0.02);
    for (auto& [from, to, name] : g.loop_arcs)
      fsg_model_trans_add(fsg, from, to, loop_logp, fsg_model_word_add(fsg, name.c_str()));
    for (auto& [from, to, name, logp] : g.extra_arcs)
      fsg_model_trans_add(fsg, from, to, logp, fsg_model_word_add(fsg, name.c_str()));
    for (auto [from, to] : g.nulls) {
      const bool one = std::find(g.skip_nulls.begin(), g.skip_nulls.end(), std::pair{from, to}) !=
                       g.skip_nulls.end();
      fsg_model_null_trans_add(fsg, from, to, one ? 0 : skip_logp);
    }
    for (auto [from, to, logp] : g.extra_nulls) fsg_model_null_trans_add(fsg, from, to, logp);
    glist_free(fsg_model_null_trans_closure(fsg, nullptr));
    const int set = ps_set_fsg(ps, "coart_align", fsg);
    fsg_model_free(fsg);
    if (set < 0 || ps_set_search(ps, "coart_align") < 0)
      throw Error("align: PocketSphinx cannot build the alignment search");
  }

  /// The decoded segments as words and phones: insertions and skipped words as warnings;
  /// Error when the transcript does not fit the audio.
  AudioAlignment read_alignment(const Audio& audio, const std::vector<std::string>& words,
                                const detail::AlignGraph& g, std::vector<std::string>& warnings) {
    const auto segs = decoder_->segments();
    const double fr = decoder_->frame_rate();
    const int n_frames = ps_get_n_frames(decoder_->get());
    AudioAlignment r;
    r.duration = audio.duration();
    std::vector<LabelInterval> phones;
    detail::AlignmentNotes notes(words, warnings);
    for (const auto& s : segs) {
      auto it = g.arcs.find(s.word);
      if (it == g.arcs.end()) continue;  // <s>, </s>
      // the first frame starts at 0 and the last ends with the audio, shifted or not
      const double t0 = s.start == 0 ? 0.0 : std::min(r.duration, s.start / fr + o_.boundary_shift);
      const double t1 =
          s.end >= n_frames ? r.duration : std::min(r.duration, s.end / fr + o_.boundary_shift);
      phones.push_back({t0, t1, it->second.label, 0});
      const int w = it->second.word;
      if (w == -2) {
        notes.inserted(t0, t1, it->second.phone);
      } else if (w >= 0) {
        if (w != notes.last_word) {
          if (w < notes.last_word) break;
          notes.end_insertion(w);
          notes.skip_to(w, t0);
          r.words.push_back({t0, t1, words[static_cast<std::size_t>(w)], 0});
          notes.last_word = w;
        } else {
          r.words.back().end = t1;
        }
      }
    }
    notes.end_insertion(-1);
    const double skip_p = o_.strict ? 0 : o_.skip_probability;
    if (skip_p > 0 && !phones.empty() && notes.last_word >= 0) {
      notes.skip_to(static_cast<int>(words.size()), phones.back().end);
      notes.last_word = static_cast<int>(words.size()) - 1;
    }
    notes.check_fits(audio.source, !phones.empty());
    if (phones.back().end < r.duration) phones.push_back({phones.back().end, r.duration, "sil", 0});
    r.score_per_frame = decoder_->score_per_frame();
    r.phones = detail::finish_phones(std::move(phones), audio.source, "PocketSphinx alignment");
    return r;
  }

  /// A warning, or with strict an Error, when a long silence is as loud as speech (share of
  /// loud frames >= loud_silence_share).
  void check_loud_silence(const Audio& audio, const AudioAlignment& r,
                          std::vector<std::string>& warnings) const {
    if (!(o_.loud_silence_share > 0)) return;
    double share = 0;
    const auto [t0, t1] = detail::loud_silence(audio, r.phones, &share);
    if (!(share >= o_.loud_silence_share)) return;
    char m[160];
    std::snprintf(m, sizeof m,
                  "%.2f s aligned as silence at %.2f..%.2f s is as loud as speech: words "
                  "missing from the transcript?",
                  t1 - t0, t0, t1);
    if (o_.strict)
      throw Error("align: " + audio.source + ": the transcript does not fit the audio: " + m +
                  " (SpeechOptions::strict)");
    warnings.push_back(m);
  }

  /// The pronunciations of a number token, spelled out (cached), or nullptr.
  const std::vector<std::vector<std::string>>* spelled(const std::string& token) {
    if (auto it = spelled_.find(token); it != spelled_.end()) return &it->second;
    const auto ws = number_words(token);
    if (ws.empty()) return nullptr;
    std::vector<std::vector<std::string>> prons{{}};
    for (const auto& w : ws) {
      const auto* p = dict_->find(w);
      if (!p) return nullptr;
      std::vector<std::vector<std::string>> next;
      for (const auto& head : prons)
        for (const auto& tail : *p)
          if (next.size() < 8) {
            next.push_back(head);
            next.back().insert(next.back().end(), tail.begin(), tail.end());
          }
      prons = std::move(next);
    }
    return &(spelled_[token] = std::move(prons));
  }

  SpeechOptions o_;
  std::shared_ptr<const PronunciationDictionary> dict_;
  std::unordered_map<std::string, std::vector<std::vector<std::string>>> spelled_;
  std::filesystem::path empty_dict_;
  std::optional<detail::SphinxDecoder> decoder_;
  int utterance_ = 0;
};

/// Phone recognition without a transcript: PocketSphinx's allphone search with the model's phone
/// language model. The result is marked `recognized`.
class PhoneRecognizer {
 public:
  explicit PhoneRecognizer(SpeechOptions o = {}) : o_(std::move(o)) {
    o_.model.check();
    decoder_.emplace(detail::recognizer_args(o_, false));
  }

  /// The phones of `audio`, recognized a piece of at most SpeechOptions::recognition_piece
  /// seconds at a time (cut in pauses), so memory stays that of one piece however long the audio;
  /// `progress(seconds_done, seconds_total)` is told after each piece.
  AudioAlignment recognize(const Audio& audio,
                           const std::function<void(double, double)>& progress = {}) {
    detail::check_rate(audio);
    std::vector<LabelInterval> phones;
    double score = 0;
    long frames = 0;
    detail::for_each_piece(audio, o_.recognition_piece, [&](const Audio& piece, double offset) {
      decoder_->decode(piece);
      const int n = ps_get_n_frames(decoder_->get());
      detail::append_recognized(*decoder_, o_, n, piece.duration(), offset, phones);
      score += decoder_->score_per_frame() * n;
      frames += n;
      if (progress) progress(offset + piece.duration(), audio.duration());
    });
    AudioAlignment r = detail::recognized_result(std::move(phones), audio);
    r.score_per_frame = frames > 0 ? score / static_cast<double>(frames) : 0;
    return r;
  }
  /// Total acoustic + phone-LM score per frame of the last recognize() (natural log).
  detail::SphinxDecoder& decoder() { return *decoder_; }

 private:
  SpeechOptions o_;
  std::optional<detail::SphinxDecoder> decoder_;
};

namespace detail {

/// The word recognizer's configuration: PocketSphinx's tree search only (its flat second pass
/// and a larger HMM budget cost twice the time for 2-3 points of phone error rate on the bundled
/// takes), two Gaussians per frame, phone lookahead over 10 frames.
inline std::vector<std::string> word_recognizer_args(const SpeechOptions& o) {
  return {"-hmm",    o.model.hmm,  "-lm",        o.model.lm,
          "-dict",   o.model.dict, "-maxhmmpf",  std::to_string(o.word_recognition_hmms),
          "-maxwpf", "5",          "-pl_window", "10",
          "-topn",   "2",          "-fwdflat",   "no",
          "-logfn",  "/dev/null"};
}

/// A recognized word as a dictionary word: "read(2)" -> "read"; "" for <s>, </s>, <sil> and
/// fillers ([NOISE], +SMACK+, ...).
inline std::string recognized_word(const std::string& w) {
  if (w.empty() || w[0] == '<' || w[0] == '[' || w[0] == '+') return "";
  const auto p = w.find('(');
  return p == std::string::npos || p == 0 ? w : w.substr(0, p);
}

}  // namespace detail

/// Recognition without a transcript (SpeechOptions::recognition). With `words`, the default:
/// PocketSphinx recognizes the words of each piece of the audio (at most
/// SpeechOptions::recognition_piece seconds, cut in pauses) with the word language model, then
/// the phones of the recognized words are force-aligned to the piece by a SpeechAligner, as a
/// transcript's would be, so the phones follow real pronunciations instead of a phone language
/// model. A piece where no word is recognized, or whose words do not align, is recognized as
/// phones (PhoneRecognizer, allphone), with a warning when its words did not align; so is
/// everything when the model has no word language model (a warning). With `phones`: allphone
/// only. The result is marked `recognized`; with words, `words` holds the recognized words.
///
///     coart::SpeechRecognizer rec;   // the installed en-us model
///     coart::AudioAlignment r = rec.recognize(coart::read_audio("take.wav"));
class SpeechRecognizer {
 public:
  explicit SpeechRecognizer(SpeechOptions o = {},
                            std::shared_ptr<const PronunciationDictionary> dictionary = nullptr)
      : o_(std::move(o)), dict_(std::move(dictionary)) {
    o_.model.check();
    if (o_.recognition == SpeechOptions::Recognition::words) {
      if (std::filesystem::exists(o_.model.lm)) {
        words_.emplace(detail::word_recognizer_args(o_));
        SpeechOptions a = o_;
        a.warn = nullptr;
        a.loud_silence_share = 0;  // the words are the recognizer's: none is missing
        a.strict = false;
        a.unknown_words_as_phones = true;
        a.skip_probability = a.insertion_probability = 0;  // (measured so; twice as fast)
        aligner_.emplace(a, dict_);
      } else {
        no_lm_ = "no word language model (" + o_.model.lm + "): phones recognized instead";
      }
    }
  }

  /// The phones (and, recognizing words, the words) of `audio`; `progress(seconds_done,
  /// seconds_total)` is told after each piece.
  AudioAlignment recognize(const Audio& audio,
                           const std::function<void(double, double)>& progress = {}) {
    detail::check_rate(audio);
    if (!words_) {
      AudioAlignment r = phones().recognize(audio, progress);
      if (!no_lm_.empty()) warn(r.warnings, no_lm_);
      return r;
    }
    std::vector<LabelInterval> phones_out, words_out;
    std::vector<std::string> warnings;
    double score = 0, frames = 0;
    detail::for_each_piece(audio, o_.recognition_piece, [&](const Audio& piece, double offset) {
      words_->decode(piece);
      std::string text;
      for (const auto& s : words_->segments())
        if (const auto w = detail::recognized_word(s.word); !w.empty()) text += w + ' ';
      std::optional<AudioAlignment> r;
      if (!text.empty()) {
        try {
          r = aligner_->align(piece, text);
        } catch (const Error&) {
          char m[160];
          std::snprintf(m, sizeof m,
                        "the words recognized at %.2f..%.2f s do not align: phones recognized "
                        "there instead",
                        offset, offset + piece.duration());
          warn(warnings, m);
        }
      }
      if (!r) r = phones().recognize(piece);
      for (const auto& p : r->phones.phones)
        phones_out.push_back({offset + p.start, offset + p.end, p.label, 0});
      for (const auto& w : r->words)
        words_out.push_back({offset + w.start, offset + w.end, w.label, 0});
      score += r->score_per_frame * piece.duration();
      frames += piece.duration();
      if (progress) progress(offset + piece.duration(), audio.duration());
    });
    AudioAlignment r = detail::recognized_result(std::move(phones_out), audio);
    r.words = std::move(words_out);
    r.score_per_frame = frames > 0 ? score / frames : 0;
    r.warnings = std::move(warnings);
    return r;
  }

 private:
  PhoneRecognizer& phones() {
    if (!phones_) phones_.emplace(o_);
    return *phones_;
  }
  void warn(std::vector<std::string>& to, const std::string& m) const {
    to.push_back(m);
    if (o_.warn) o_.warn(m);
  }

  SpeechOptions o_;
  std::shared_ptr<const PronunciationDictionary> dict_;
  std::optional<detail::SphinxDecoder> words_;
  std::optional<SpeechAligner> aligner_;
  std::optional<PhoneRecognizer> phones_;
  std::string no_lm_;
};

/// Streaming phone recognition: feed audio chunks as they arrive (16 kHz mono), get each phone
/// once it is final. A phone is final when it ends at least `lag` seconds before the last audio
/// fed (the recognizer rarely revises its best path that far back); once given out it is never
/// revised, and the next phone starts where it ended. Latency per phone (audio fed when it was
/// given out, minus its end) is at least `lag` plus up to one chunk; latency() reports it.
/// finish() ends the utterance and gives out the rest. A long stream is decoded as utterances of
/// about SpeechOptions::stream_utterance seconds, each ended in a silence. The phones can go
/// straight to coart::Stream::push (coart/synth/stream.hpp), or use coart::LiveAnimator
/// (coart/audio/live.hpp).
///
///     coart::PhoneStream ps;
///     for (auto chunk : chunks) for (const auto& p : ps.feed(chunk)) stream.push(p, sink);
///     for (const auto& p : ps.finish()) stream.push(p, sink);
class PhoneStream {
 public:
  explicit PhoneStream(SpeechOptions o = {}, double lag = 0.3) : o_(std::move(o)), lag_(lag) {
    if (!(lag >= 0)) throw OptionError("phone stream: lag must be >= 0 s");
    if (!(o_.stream_utterance >= 1))
      throw OptionError("phone stream: stream_utterance must be >= 1 s");
    o_.model.check();
    decoder_.emplace(detail::recognizer_args(o_, true));
    frame_rate_ = decoder_->frame_rate();
  }
  PhoneStream(const PhoneStream&) = delete;
  PhoneStream& operator=(const PhoneStream&) = delete;

  /// Feed `n` samples; returns the phones that became final.
  std::vector<TimedPhone> feed(const float* samples, std::size_t n) {
    if (finished_) throw OptionError("phone stream: feed after finish");
    if (!started_) {
      if (ps_start_utt(decoder_->get()) < 0) throw Error("PocketSphinx: cannot start");
      started_ = true;
      utterance_start_ = fed_;
      emitted_ = 0;
    }
    const auto pcm = to_pcm16(samples, n);
    if (ps_process_raw(decoder_->get(), pcm.data(), pcm.size(), FALSE, FALSE) < 0)
      throw Error("PocketSphinx: decoding failed");
    fed_ += n;
    const int frames = ps_get_n_frames(decoder_->get());
    const int final_frames = frames - static_cast<int>(std::lround(lag_ * frame_rate_));
    std::vector<TimedPhone> out = take(final_frames, false);
    // a long utterance ends in a silence given out (or, twice as long, anywhere)
    const double length = frames / frame_rate_;
    const bool in_silence = !out.empty() && out.back().id == PhoneSet::silence();
    if ((length >= o_.stream_utterance && in_silence) || length >= 2 * o_.stream_utterance) {
      if (ps_end_utt(decoder_->get()) < 0) throw Error("PocketSphinx: decoding failed");
      started_ = false;
      append(out, take(std::numeric_limits<int>::max(), true));
      ++utterances_;
    }
    return out;
  }
  std::vector<TimedPhone> feed(const std::vector<float>& chunk) {
    return feed(chunk.data(), chunk.size());
  }

  /// No more audio: the remaining phones, through the end of what was fed.
  std::vector<TimedPhone> finish() {
    if (finished_) return {};
    finished_ = true;
    if (!started_) return tail();
    if (ps_end_utt(decoder_->get()) < 0) throw Error("PocketSphinx: decoding failed");
    started_ = false;
    ++utterances_;
    return take(std::numeric_limits<int>::max(), true);
  }

  /// Seconds of audio fed so far.
  double fed() const { return static_cast<double>(fed_) / 16000.0; }
  /// Latency of the phones given out so far (seconds): the largest, and the mean.
  double max_latency() const { return max_latency_; }
  double mean_latency() const { return count_ ? sum_latency_ / static_cast<double>(count_) : 0; }
  std::size_t phones() const { return count_; }
  /// Utterances decoded to their end so far.
  int utterances() const { return utterances_; }

 private:
  /// `more` appended to `out`, adjacent silences merged.
  static void append(std::vector<TimedPhone>& out, std::vector<TimedPhone> more) {
    for (auto& p : more) {
      if (!out.empty() && out.back().id == p.id && p.id == PhoneSet::silence())
        out.back().end = p.end;
      else
        out.push_back(std::move(p));
    }
  }

  /// Silence through the end of what was fed, when it goes past the phones given out.
  std::vector<TimedPhone> tail() {
    std::vector<TimedPhone> out;
    if (emitted_end_ < fed()) {
      TimedPhone p;
      p.label = "sil";
      p.start = emitted_end_;
      p.end = fed();
      out.push_back(std::move(p));
      count(out);
    }
    return out;
  }

  void count(const std::vector<TimedPhone>& out) {
    for (const auto& p : out) {
      const double latency = std::max(0.0, fed() - p.end);
      max_latency_ = std::max(max_latency_, latency);
      sum_latency_ += latency;
      ++count_;
    }
    if (!out.empty()) emitted_end_ = out.back().end;
  }

  std::vector<TimedPhone> take(int final_frames, bool last) {
    std::vector<TimedPhone> out;
    auto segs = decoder_->segments();
    // during an utterance after the first, PocketSphinx (5prealpha) numbers the segments' frames
    // from an earlier start: the first segment starts the utterance
    if (!segs.empty() && segs.front().start != 0) {
      const int base = segs.front().start;
      for (auto& g : segs) g.start -= base, g.end -= base;
    }
    const int n_frames = ps_get_n_frames(decoder_->get());
    const double offset = static_cast<double>(utterance_start_) / 16000.0;
    for (const auto& s : segs) {
      if (s.end <= emitted_) continue;
      const int start = std::max(s.start, emitted_);
      if (s.end <= start) continue;
      TimedPhone p;
      p.label = detail::arpabet_label(s.word);
      p.id = PhoneSet::arpabet().map(p.label);
      if (s.end > final_frames) {
        // a silence still going on is given out to the final frames a piece at a time, so that
        // frames keep coming while nobody speaks
        const int piece = static_cast<int>(std::lround(o_.stream_silence_piece * frame_rate_));
        if (!last && p.id == PhoneSet::silence() && final_frames - start >= std::max(piece, 1)) {
          p.start = out.empty() ? emitted_end_ : out.back().end;
          p.end = std::min(fed(), offset + final_frames / frame_rate_ + o_.boundary_shift);
          if (p.end > p.start) {
            last_label_ = p.label;
            append(out, {std::move(p)});
            emitted_ = final_frames;
          }
        }
        break;
      }
      if (s.start < emitted_ && p.label == last_label_ && p.id != PhoneSet::silence()) {
        // the best path now has the phone given out last ending later: the next phone takes
        // the difference (what is given out is never revised, and a phone is not split in two;
        // a silence is, so that speech never starts early)
        emitted_ = s.end;
        continue;
      }
      // each phone starts where the last one given out ended (the first at 0)
      p.start = out.empty() ? emitted_end_ : out.back().end;
      p.end = last && s.end >= n_frames
                  ? fed()
                  : std::min(fed(), offset + s.end / frame_rate_ + o_.boundary_shift);
      if (p.end <= p.start) continue;
      last_label_ = p.label;
      append(out, {std::move(p)});
      emitted_ = s.end;
    }
    if (last && (out.empty() ? emitted_end_ : out.back().end) < fed()) {
      TimedPhone p;
      p.label = "sil";
      p.start = out.empty() ? emitted_end_ : out.back().end;
      p.end = fed();
      out.push_back(std::move(p));
    }
    count(out);
    return out;
  }

  SpeechOptions o_;
  double lag_;
  std::optional<detail::SphinxDecoder> decoder_;
  double frame_rate_ = 100;
  bool started_ = false, finished_ = false;
  std::size_t fed_ = 0;
  std::size_t utterance_start_ = 0;  ///< samples fed before the utterance began
  int emitted_ = 0;                  ///< frames of the utterance given out
  int utterances_ = 0;
  double emitted_end_ = 0;
  std::string last_label_;  ///< of the phone given out last
  double max_latency_ = 0, sum_latency_ = 0;
  std::size_t count_ = 0;
};

}  // namespace coart
