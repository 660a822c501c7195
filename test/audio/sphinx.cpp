// coart/audio/sphinx.hpp on real speech: forced alignment against the Montreal Forced Aligner and
// MOCHA hand labels (thresholds from measured figures, with margin), recognition, streaming into
// coart::Stream, and the errors.
#include <coart/audio/sphinx.hpp>
#include <coart/io/label_file.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/model/model_file.hpp>
#include <coart/phone/compare.hpp>
#include <coart/synth/stream.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <string>

namespace {
const std::string data = COART_TEST_DATA;
const std::string mocha_wav = data + "/mocha-fsew0-001/fsew0_001.wav";
const std::string mocha_lab = data + "/mocha-fsew0-001/fsew0_001.lab";
const std::string beat = data + "/beat2-scott-2/2_scott_0_2_2_cut";

/// The words tier of a TextGrid as one transcript.
std::string words_of(const std::string& textgrid) {
  coart::TextGridOptions o;
  o.tier = "words";
  o.alignment.unknown = coart::UnknownLabelPolicy::map_to(0);
  std::string text;
  for (const auto& w : coart::read_textgrid(textgrid, o).phones)
    if (!w.label.empty()) text += w.label + " ";
  return text;
}

coart::SpeechAligner& aligner() {
  static coart::SpeechAligner a;
  return a;
}

std::string align_error(const coart::Audio& a, const std::string& text) {
  try {
    aligner().align(a, text);
  } catch (const coart::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("transcript words: lower case, punctuation dropped, apostrophes kept; numbers") {
  CHECK(coart::transcript_words("This was easy, for 'us'. Don't!") ==
        std::vector<std::string>{"this", "was", "easy", "for", "us", "don't"});
  CHECK(coart::number_words("5") == std::vector<std::string>{"five"});
  CHECK(coart::number_words("1984") ==
        std::vector<std::string>{"one", "thousand", "nine", "hundred", "eighty", "four"});
  CHECK(coart::number_words("5a").empty());
}

TEST_CASE("align: MOCHA fsew0_001 against its hand labels") {
  const coart::Audio a = coart::read_audio(mocha_wav);
  const coart::AudioAlignment r = aligner().align(a, "This was easy for us.");
  CHECK_FALSE(r.recognized);
  REQUIRE(r.words.size() == 5);
  CHECK(r.words[2].label == "easy");
  CHECK(r.phones.phones.front().start == 0);
  CHECK(r.phones.phones.back().end == doctest::Approx(a.duration()));
  CHECK(r.phones.phones.front().label == "sil");
  const auto c = coart::compare_alignments(coart::read_label_file(mocha_lab), r.phones);
  // measured: 14 of 14 phones, 1 substitution, median 0 ms, 88% within 20 ms, 100% within 50 ms
  CHECK(c.phone_error_rate() <= 0.15);
  CHECK(c.median() <= 0.015);
  CHECK(c.within(0.05) >= 0.95);
}

TEST_CASE("align: 13.8 s of BEAT2 speech against the Montreal Forced Aligner") {
  const coart::Audio a = coart::read_audio(beat + ".wav");
  const coart::AudioAlignment r = aligner().align(a, words_of(beat + ".TextGrid"));
  const auto c = coart::compare_alignments(coart::read_textgrid(beat + ".TextGrid"), r.phones);
  // measured: PER 3.6%, median 10 ms, 85.9% within 20 ms, 97.3% within 50 ms, bias +0.5 ms
  CHECK(c.phone_error_rate() <= 0.08);
  CHECK(c.median() <= 0.015);
  CHECK(c.within(0.02) >= 0.78);
  CHECK(c.within(0.05) >= 0.92);
  CHECK(std::abs(c.bias()) <= 0.01);
  // the words tier follows the reference words too
  CHECK(r.words.size() == 41);
}

TEST_CASE("align: unknown words, and transcripts that do not fit the audio") {
  const coart::Audio a = coart::read_audio(mocha_wav);
  CHECK(align_error(a, "This was eezee for us").find("the word 'eezee' is not in the") !=
        std::string::npos);
  CHECK(align_error(a, "   ...  ").find("no words") != std::string::npos);
  SUBCASE("fallback: the unknown word's phones are recognized, with a warning") {
    std::vector<std::string> warnings;
    coart::SpeechOptions o;
    o.unknown_words_as_phones = true;
    o.warn = [&](const std::string& m) { warnings.push_back(m); };
    coart::SpeechAligner lenient(o);
    const auto r = lenient.align(a, "This was eezee for us");
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].find("'eezee'") != std::string::npos);
    REQUIRE(r.words.size() == 5);
    CHECK(r.words[2].label == "eezee");
    CHECK(r.words[2].start == doctest::Approx(0.75).epsilon(0.1));
  }
  // far more words than 2.2 s can hold: no path reaches the grammar's end
  CHECK(align_error(a,
                    "well then I think we need to go home now and get some milk and a cat and "
                    "then we can watch the news")
            .find("the transcript does not fit the audio") != std::string::npos);
  // far more phones than the audio can hold at any speech rate: refused before decoding, at once
  std::string many;
  for (int i = 0; i < 20000; ++i) many += "this was easy for us ";
  const auto t0 = std::chrono::steady_clock::now();
  const std::string too_long = align_error(a, many);
  CHECK(too_long.find("its 100000 words need at least") != std::string::npos);
  CHECK(too_long.find("fsew0_001.wav") != std::string::npos);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10));
  // words missing: their speech would have to be silence; --strict refuses
  coart::SpeechOptions strict;
  strict.strict = true;
  coart::SpeechAligner strict_aligner(strict);
  try {
    strict_aligner.align(a, "this was");
    FAIL("a loud silence aligned under strict");
  } catch (const coart::Error& e) {
    CHECK(std::string(e.what()).find("does not fit the audio") != std::string::npos);
  }
}

TEST_CASE("align: a correct transcript is never refused; a loud silence is a warning") {
  const coart::Audio a = coart::read_audio(mocha_wav);
  std::vector<std::string> told;
  coart::SpeechOptions o;
  o.warn = [&](const std::string& m) { told.push_back(m); };
  coart::SpeechAligner lenient(o);
  // "easy for us" left out: aligned all the same, the warning names the stretch they fill: as
  // speech not in the transcript (the default) ...
  const auto h = lenient.align(a, "this was");
  REQUIRE(h.words.size() == 2);
  REQUIRE(h.warnings.size() == 1);
  CHECK(told == h.warnings);
  CHECK(h.warnings[0].find("after 'was' is not in the transcript") != std::string::npos);
  told.clear();
  // ... or, with no speech inserted, as a silence as loud as speech
  o.insertion_probability = 0;
  const auto r = coart::SpeechAligner(o).align(a, "this was");
  REQUIRE(r.words.size() == 2);
  REQUIRE(r.warnings.size() == 1);
  CHECK(told == r.warnings);
  CHECK(r.warnings[0].find("as loud as speech") != std::string::npos);
  CHECK(r.warnings[0].find(" at 0.") != std::string::npos);
  // the whole transcript: no warning
  CHECK(lenient.align(a, "This was easy for us.").warnings.empty());
}

TEST_CASE("align: a transcript only roughly right, a word deleted and one inserted, aligns") {
  // the cut's words with "internet" (said at 4.08..4.50 s) left out and "really" added after
  // "kill" (3.18 s)
  const std::string text =
      "so when i have time to kill really i like to play on the and play close attention to new "
      "fashion events such as the new york fashion week the paris fashion week the london "
      "fashion week and milan fashion week";
  const coart::Audio a = coart::read_audio(beat + ".wav");
  std::vector<std::string> told;
  coart::SpeechOptions o;
  o.warn = [&](const std::string& m) { told.push_back(m); };
  coart::SpeechAligner hint(o);
  const auto r = hint.align(a, text);
  // measured: 'really' skipped at 3.27 s; 0.15 s at 4.13..4.28 s between 'the' and 'and'
  REQUIRE(r.warnings.size() == 2);
  CHECK(told == r.warnings);
  CHECK(r.warnings[0].find("'really' (word 8 of 41) is not in the audio: skipped at 3.") !=
        std::string::npos);
  CHECK(r.warnings[1].find("between 'the' and 'and' is not in the transcript") !=
        std::string::npos);
  double t0 = 0, t1 = 0;
  REQUIRE(std::sscanf(r.warnings[1].c_str(), "%*f s at %lf..%lf", &t0, &t1) == 2);
  CHECK(t0 >= 4.0);
  CHECK(t1 <= 4.5);
  REQUIRE(r.words.size() == 40);
  for (const auto& w : r.words) CHECK(w.label != "really");
  // the words that remain keep their boundaries: within 50 ms of MFA's as often as with the
  // exact words (measured: phones 96.4% within 50 ms)
  const auto c = coart::compare_alignments(coart::read_textgrid(beat + ".TextGrid"), r.phones);
  CHECK(c.within(0.05) >= 0.92);
  // exact: no skip, no insertion, no warning; "really" gets phones of its own
  coart::SpeechOptions exact;
  exact.skip_probability = exact.insertion_probability = 0;
  const auto e = coart::SpeechAligner(exact).align(a, text);
  CHECK(e.warnings.empty());
  CHECK(e.words.size() == 41);
  // the correct words: no warning either way
  CHECK(hint.align(a, words_of(beat + ".TextGrid")).warnings.empty());
}

TEST_CASE("recognize: phones without a transcript, marked as recognized") {
  const coart::Audio a = coart::read_audio(mocha_wav);
  coart::PhoneRecognizer rec;
  const coart::AudioAlignment r = rec.recognize(a);
  CHECK(r.recognized);
  CHECK(r.words.empty());
  CHECK(r.phones.phones.back().end == doctest::Approx(a.duration()));
  const auto c = coart::compare_alignments(coart::read_label_file(mocha_lab), r.phones);
  // measured: PER 43%, 8 phones matched, median 10 ms, 100% within 50 ms
  CHECK(c.phone_error_rate() <= 0.6);
  CHECK(c.matched >= 6);
  CHECK(c.within(0.05) >= 0.8);
}

TEST_CASE("recognize: words, then their phones aligned, on 13.8 s of BEAT2 speech") {
  const coart::Audio a = coart::read_audio(beat + ".wav");
  coart::SpeechRecognizer rec;
  const coart::AudioAlignment r = rec.recognize(a);
  CHECK(r.recognized);
  CHECK(r.warnings.empty());
  const auto c = coart::compare_alignments(coart::read_textgrid(beat + ".TextGrid"), r.phones);
  // measured: PER 25.4% (allphone: 56% on the whole take), 94.1% of matched boundaries within
  // 50 ms; the reference has 41 words
  CHECK(c.phone_error_rate() <= 0.35);
  CHECK(c.within(0.05) >= 0.9);
  CHECK(r.words.size() >= 30);
  CHECK(r.words.size() <= 50);
  for (std::size_t i = 1; i < r.words.size(); ++i) CHECK(r.words[i].start >= r.words[i - 1].end);
  CHECK(r.phones.phones.front().start == 0);
  CHECK(r.phones.phones.back().end == doctest::Approx(a.duration()));
}

TEST_CASE("recognize: allphone on request, and the fallbacks to it") {
  const coart::Audio a = coart::read_audio(mocha_wav);
  SUBCASE("--recognize phones: no words") {
    coart::SpeechOptions o;
    o.recognition = coart::SpeechOptions::Recognition::phones;
    const auto r = coart::SpeechRecognizer(o).recognize(a);
    CHECK(r.recognized);
    CHECK(r.words.empty());
    CHECK(r.warnings.empty());
  }
  SUBCASE("words recognized: 'this was easy for us'") {
    const auto r = coart::SpeechRecognizer().recognize(a);
    REQUIRE(r.words.size() >= 4);
    const auto c = coart::compare_alignments(coart::read_label_file(mocha_lab), r.phones);
    CHECK(c.phone_error_rate() <= 0.35);
  }
  SUBCASE("no word language model: phones, with a warning naming the file") {
    coart::SpeechOptions o;
    o.model.lm = data + "/no-such-lm.bin";
    std::vector<std::string> told;
    o.warn = [&](const std::string& m) { told.push_back(m); };
    const auto r = coart::SpeechRecognizer(o).recognize(a);
    CHECK(r.words.empty());
    REQUIRE(r.warnings.size() == 1);
    CHECK(told == r.warnings);
    CHECK(r.warnings[0].find("no-such-lm.bin") != std::string::npos);
  }
  SUBCASE("recognized words that do not align: that piece's phones, with a warning") {
    coart::SpeechOptions o;
    o.max_phones_per_second = 1;  // the aligner refuses the words of 2.2 s
    const auto r = coart::SpeechRecognizer(o).recognize(a);
    CHECK(r.words.empty());
    REQUIRE(r.warnings.size() == 1);
    CHECK(r.warnings[0].find("do not align") != std::string::npos);
    CHECK(r.warnings[0].find("0.00..2.") != std::string::npos);
    CHECK(r.phones.phones.back().end == doctest::Approx(a.duration()));
  }
}

TEST_CASE("PhoneStream: 100 ms chunks of real speech -> final phones -> coart::Stream frames") {
  const coart::Audio a = coart::read_audio(mocha_wav);
  const std::string model_path = COART_MODEL;
  const std::string bytes = coart::detail::read_file(model_path);
  const auto h = coart::peek_model_file(bytes, model_path);
  REQUIRE(h.degree == 3);
  REQUIRE(h.max_order == 3);
  const auto model = coart::model_from_bytes<coart::TriphoneModel>(bytes, model_path);
  const auto keys = coart::KeySet::from_model(model.info);
  coart::Stream<coart::TriphoneModel> stream(model, keys, {.fps = 60});
  std::size_t frames = 0;
  double last_t = -1;
  auto sink = [&](double t, const Eigen::VectorXd& f) {
    CHECK(t > last_t);
    CHECK(f.allFinite());
    last_t = t;
    ++frames;
  };
  const double lag = 0.3;
  coart::PhoneStream ps({}, lag);
  std::vector<coart::TimedPhone> phones;
  std::size_t before_end = 0;  // phones final before the audio ended
  for (std::size_t i = 0; i < a.samples.size(); i += 1600) {
    for (const auto& p :
         ps.feed(a.samples.data() + i, std::min<std::size_t>(1600, a.samples.size() - i))) {
      CHECK(p.end <= ps.fed() - lag + 1e-9 + 0.011);  // final only `lag` behind (+ the shift)
      if (!phones.empty()) CHECK(p.start == doctest::Approx(phones.back().end));
      phones.push_back(p);
      stream.push(p, sink);
    }
  }
  before_end = phones.size();
  for (const auto& p : ps.finish()) {
    phones.push_back(p);
    stream.push(p, sink);
  }
  stream.finish(sink);
  CHECK(before_end >= 8);  // most of the utterance was final while it was still being fed
  CHECK(phones.back().end == doctest::Approx(a.duration()));
  // measured: at most 0.42 s, mean 0.35 s (revisions of the best path add to lag + chunk)
  CHECK(ps.max_latency() <= 0.6);
  CHECK(ps.mean_latency() <= 0.45);
  CHECK(frames == coart::detail::frame_count(0, a.duration(), 60));
  coart::PhoneSequence seq;
  seq.phones = phones;
  const auto c = coart::compare_alignments(coart::read_label_file(mocha_lab), seq);
  CHECK(c.phone_error_rate() <= 0.7);
}

TEST_CASE("recognize: long audio a piece at a time, cut in pauses, with progress") {
  // pieces: a tone with a silent 50 ms at 2.5 s is cut there, not at the piece's 3 s
  coart::Audio tone;
  tone.rate = 16000;
  tone.samples.resize(16000 * 7);
  for (std::size_t i = 0; i < tone.samples.size(); ++i)
    tone.samples[i] = i >= 40000 && i < 40800 ? 0.0f : 0.3f * std::sin(0.05f * float(i));
  const auto pieces = coart::detail::recognition_pieces(tone, 3);
  REQUIRE(pieces.size() == 3);
  CHECK(pieces[0].first == 0);
  CHECK(pieces[0].second > 40000);
  CHECK(pieces[0].second < 40800);
  CHECK(pieces[1].first == pieces[0].second);
  CHECK(pieces.back().second == tone.samples.size());  // no piece shorter than a second
  // the recording in pieces of about a second: every piece reported, the phones still tile it
  const coart::Audio a = coart::read_audio(mocha_wav);
  coart::SpeechOptions o;
  o.recognition_piece = 1;
  coart::PhoneRecognizer rec(o);
  std::vector<double> done;
  const coart::AudioAlignment r = rec.recognize(a, [&](double d, double total) {
    done.push_back(d);
    CHECK(total == a.duration());
  });
  REQUIRE(done.size() >= 2);
  CHECK(std::is_sorted(done.begin(), done.end()));
  CHECK(done.back() == doctest::Approx(a.duration()));
  CHECK(r.phones.phones.front().start == 0);
  CHECK(r.phones.phones.back().end == doctest::Approx(a.duration()));
  for (std::size_t i = 1; i < r.phones.phones.size(); ++i)
    CHECK(r.phones.phones[i].start == doctest::Approx(r.phones.phones[i - 1].end));
  CHECK(std::isfinite(r.score_per_frame));
}
