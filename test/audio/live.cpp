// coart/audio/live.hpp: real speech fed in 10 ms chunks -> frames, in order, one per frame time,
// most while the audio is still coming and within a bounded audio time of their own; long
// streams as several utterances; the latency statistics on known values.
#include <coart/audio/live.hpp>
#include <coart/model/model_file.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {
const std::string data = COART_TEST_DATA;
const std::string mocha_wav = data + "/mocha-fsew0-001/fsew0_001.wav";
}  // namespace

TEST_CASE("LatencyStats: nearest-rank median, 95th percentile and max") {
  coart::LatencyStats s;
  CHECK(std::isnan(s.median()));
  for (int i = 100; i >= 1; --i) s.add(i / 100.0);
  CHECK(s.size() == 100);
  CHECK(s.median() == doctest::Approx(0.50));
  CHECK(s.quantile(0.95) == doctest::Approx(0.95));
  CHECK(s.quantile(0) == doctest::Approx(0.01));
  CHECK(s.quantile(1) == doctest::Approx(1.00));
  CHECK(s.max() == doctest::Approx(1.00));
  s.add(7);
  CHECK(s.max() == 7);
}

TEST_CASE(
    "LiveAnimator: 10 ms chunks of real speech -> every frame, in order, soon after its audio") {
  const coart::Audio a = coart::read_audio(mocha_wav);
  const std::string model_path = COART_MODEL;
  const std::string bytes = coart::detail::read_file(model_path);
  const auto model = coart::model_from_bytes<coart::TriphoneModel>(bytes, model_path);
  const auto keys = coart::KeySet::from_model(model.info);
  coart::LiveAnimator<coart::TriphoneModel> live(model, keys, {.fps = 60});
  std::vector<double> times, behind;  // frame times; audio fed past each frame when it came
  auto sink = [&](double t, const Eigen::VectorXd& f) {
    CHECK(f.size() == static_cast<Eigen::Index>(keys.channels.size()));
    CHECK(f.allFinite());
    times.push_back(t);
    behind.push_back(live.fed() - t);
  };
  for (std::size_t i = 0; i < a.samples.size(); i += 160)
    live.feed(a.samples.data() + i, std::min<std::size_t>(160, a.samples.size() - i), sink);
  const std::size_t before_end = times.size();
  live.finish(sink);
  REQUIRE(times.size() == coart::detail::frame_count(0, a.duration(), 60));
  for (std::size_t i = 0; i < times.size(); ++i)
    CHECK(times[i] == doctest::Approx(static_cast<double>(i) / 60.0));
  CHECK(live.frames_emitted() == times.size());
  CHECK(live.phones().back().end == doctest::Approx(a.duration()));
  // most frames come while the audio is still fed; how far behind the audio they are
  CHECK(before_end >= times.size() * 3 / 4);
  std::vector<double> early(behind.begin(), behind.begin() + static_cast<long>(before_end));
  coart::LatencyStats s;
  for (double b : early) s.add(b);
  MESSAGE("audio behind a frame: median ", s.median(), " s, 95th percentile ", s.quantile(0.95),
          " s, max ", s.max(), " s over ", s.size(), " frames");
  // measured: median 0.32 s, 95th percentile 0.52 s (the recognizer's lag, the rest of the frame's
  // phone and the next one: the planner waits for the sample after the frame); all of the audio
  // at once would be 1.1 s
  CHECK(s.median() <= 0.38);
  CHECK(s.quantile(0.95) <= 0.60);
}

TEST_CASE("PhoneStream: a long stream as several utterances, each ended in a silence") {
  coart::Audio a = coart::read_audio(mocha_wav);
  const std::size_t n = a.samples.size();
  a.samples.resize(3 * n);  // the recording three times
  std::copy(a.samples.begin(), a.samples.begin() + static_cast<long>(n),
            a.samples.begin() + static_cast<long>(n));
  std::copy(a.samples.begin(), a.samples.begin() + static_cast<long>(n),
            a.samples.begin() + static_cast<long>(2 * n));
  coart::SpeechOptions o;
  o.stream_utterance = 1.5;
  coart::PhoneStream ps(o, 0.1);
  std::vector<coart::TimedPhone> phones;
  for (std::size_t i = 0; i < a.samples.size(); i += 160)
    for (auto& p : ps.feed(a.samples.data() + i, std::min<std::size_t>(160, a.samples.size() - i)))
      phones.push_back(p);
  for (auto& p : ps.finish()) phones.push_back(p);
  CHECK(ps.utterances() >= 3);
  REQUIRE(!phones.empty());
  CHECK(phones.front().start == 0);
  CHECK(phones.back().end == doctest::Approx(a.duration()));
  for (std::size_t i = 1; i < phones.size(); ++i) {
    CHECK(phones[i].start == phones[i - 1].end);
    CHECK(phones[i].end > phones[i].start);
  }
  std::size_t speech = 0;  // phones that are not silence: the speech of all three copies
  for (const auto& p : phones) speech += p.id != coart::PhoneSet::silence();
  CHECK(speech >= 3 * 10);  // 13 in each copy (measured)
  coart::SpeechOptions zero;
  zero.stream_utterance = 0;
  CHECK_THROWS_AS([&] { coart::PhoneStream refused(zero); }(), coart::OptionError);
}
