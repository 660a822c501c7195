// synth/stream.hpp: streaming synthesis, one type for every key shape (Stream is the stream of
// channel vectors); on the model learned from the bundled BEAT take, against synthesize().
#include <coart/synth/stream.hpp>

#include "beat_model.hpp"

#include <doctest/doctest.h>

#include <utility>
#include <vector>

static_assert(std::is_same_v<coart::Stream<coart::TriphoneModel>,
                             coart::StreamOf<Eigen::VectorXd, coart::TriphoneModel>>);

TEST_CASE("Stream: the offline frames bit for bit, with overrides, across a move") {
  const auto& b = coart_test::beat_model();
  const auto keys = coart::KeySet::from_model(b.model.info, coart::KeySet::Kind::means);
  REQUIRE(keys.frame_rules().weights);  // ARKit weights: every frame clamped and ruled
  const auto phones = coart_test::held_out_phones();
  coart::SynthOptions o;
  o.start = phones.start();
  Eigen::VectorXd wide = Eigen::VectorXd::Constant(keys.origin.size(), NAN);
  wide[0] = 0.9;  // one channel of occurrence 5 replaced
  const std::vector<coart::KeyOverride> ov{{3, {}, 1.5}, {5, wide, 1.0}};
  const coart::Animation offline = coart::synthesize(b.model, phones, keys, o, ov);
  // the overrides are copied: a temporary is fine
  coart::Stream<coart::TriphoneModel> stream(b.model, keys, o, {},
                                             std::vector<coart::KeyOverride>(ov));
  std::vector<double> times;
  Eigen::MatrixXd frames(static_cast<Eigen::Index>(offline.times.size()), keys.origin.size());
  auto sink = [&](double t, const Eigen::VectorXd& f) {
    REQUIRE(times.size() < offline.times.size());
    frames.row(static_cast<Eigen::Index>(times.size())) = f.transpose();
    times.push_back(t);
  };
  const std::size_t half = phones.size() / 2;
  for (std::size_t i = 0; i < half; ++i) stream.push(phones.phones[i], sink);
  CHECK(stream.frames_emitted() == times.size());
  CHECK(times.size() > 0);
  auto moved = std::move(stream);  // the samples keep pointing into their own keys
  for (std::size_t i = half; i < phones.size(); ++i) moved.push(phones.phones[i], sink);
  moved.finish(sink);
  REQUIRE(times.size() == offline.times.size());
  CHECK(times == offline.times);
  CHECK(frames == offline.values);  // bit for bit
  CHECK(moved.frames_emitted() == offline.times.size());
  CHECK(moved.plan().times.size() == phones.size());
  // the overrides acted: without them the frames differ
  const coart::Animation plain = coart::synthesize(b.model, phones, keys, o);
  CHECK(plain.values != offline.values);
}

TEST_CASE("Stream: finish(end) stops at the given end; bad input is refused with its place") {
  const auto& b = coart_test::beat_model();
  const auto keys = coart::KeySet::from_model(b.model.info, coart::KeySet::Kind::means);
  const auto phones = coart_test::held_out_phones();
  coart::SynthOptions o;
  o.fps = 50;
  o.start = phones.start();
  coart::Stream<coart::TriphoneModel> s(b.model, keys, o);
  std::size_t n = 0;
  auto count = [&](double, const Eigen::VectorXd&) { ++n; };
  for (std::size_t i = 0; i < 10; ++i) s.push(phones.phones[i], count);
  const double end = phones.phones[9].end + 1.0;  // a second of the last pose past the phones
  s.finish(count, end);
  CHECK(n == coart::detail::frame_count(o.start, end, o.fps));
  CHECK(s.frames_emitted() == n);

  CHECK_THROWS_AS(coart::Stream<coart::TriphoneModel>(b.model, keys, o, {-1}), coart::OptionError);
  coart::Stream<coart::TriphoneModel> t(b.model, keys, o);
  t.push(phones.phones[5], count);
  CHECK_THROWS_WITH_AS(t.push(phones.phones[2], count),
                       doctest::Contains("phones must come in time order"), coart::OptionError);
  coart::TimedPhone unknown = phones.phones[6];
  unknown.id = static_cast<coart::PhoneId>(keys.size() + 3);
  CHECK_THROWS_AS(t.push(unknown, count), coart::DimensionError);
  auto fewer = keys;
  fewer.phone_keys.conservativeResize(3, Eigen::NoChange);
  CHECK_THROWS_WITH_AS(coart::Stream<coart::TriphoneModel>(b.model, fewer, o),
                       doctest::Contains("3 key shapes for the model's"), coart::DimensionError);
}
