#include <coart/synth/stream.hpp>
#include <coart/synth/synthesize.hpp>

#include "beat_model.hpp"

#include <doctest/doctest.h>
#include <boost/hana/define_struct.hpp>

#include <algorithm>
#include <random>

namespace {
struct Jaw {
  BOOST_HANA_DEFINE_STRUCT(Jaw, (float, mouthClose), (float, jawOpen));
};
struct Tongue {
  BOOST_HANA_DEFINE_STRUCT(Tongue, (double, jawOpen), (double, tongueOut));
};

// A model with no curves: paper planning blends every diphone linearly, a known answer.
coart::TriphoneModel linear_model() { return coart::learn<coart::TriphoneModel>({}); }

coart::KeySet two_channel_keys(const coart::TriphoneModel& m) {
  coart::KeySet k;
  k.channels = {"a", "b"};
  k.phones = m.info.phones;
  k.phone_keys = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m.info.phones.size()), 2);
  for (Eigen::Index p = 0; p < k.phone_keys.rows(); ++p)
    k.phone_keys.row(p) << 0.1 * static_cast<double>(p), -0.05 * static_cast<double>(p);
  k.origin = Eigen::Vector2d(0.5, 0.25);
  k.gain.assign(m.info.phones.size(), 1.0);
  k.source = "test keys";
  return k;
}

// Paper planning at 100 frames per second: frame 30 is AA's midpoint in three_phones.
coart::SynthOptions paper_100fps() {
  coart::SynthOptions o;
  o.fps = 100;
  o.plan = coart::PlanOptions::paper();
  return o;
}

coart::PhoneSequence three_phones(const coart::TriphoneModel& m) {
  coart::PhoneSequence s;
  auto id = [&](const char* n) {
    for (std::size_t p = 0; p < m.info.phones.size(); ++p)
      if (m.info.phones[p] == n) return static_cast<coart::PhoneId>(p);
    return coart::PhoneId{0};
  };
  s.phones = {{id("sil"), 0.0, 0.2, "sil"}, {id("AA"), 0.2, 0.4, "AA"}, {id("M"), 0.4, 0.8, "M"}};
  return s;
}
}  // namespace

TEST_CASE("synthesis with linear segments: keys at the sample times, straight lines between") {
  const auto m = linear_model();
  const auto keys = two_channel_keys(m);
  const auto phones = three_phones(m);
  coart::SynthOptions o = paper_100fps();
  const auto a = coart::synthesize(m, phones, keys, o);
  REQUIRE(a.times.size() == 81);  // 0 .. 0.8 s at 100 fps
  CHECK(a.coverage[3] == 1.0);
  auto at = [&](double t) { return a.values.row(static_cast<Eigen::Index>(std::lround(t * 100))); };
  const Eigen::RowVectorXd sil = keys.phone_keys.row(phones.phones[0].id),
                           aa = keys.phone_keys.row(phones.phones[1].id),
                           mm = keys.phone_keys.row(phones.phones[2].id);
  CHECK((at(0.1) - sil).norm() < 1e-12);  // the first sample
  CHECK((at(0.3) - aa).norm() < 1e-12);
  CHECK((at(0.6) - mm).norm() < 1e-12);
  CHECK((at(0.2) - 0.5 * (sil + aa)).norm() < 1e-12);  // halfway between samples
  CHECK((at(0.45) - (0.5 * aa + 0.5 * mm)).norm() < 1e-12);
  CHECK((at(0.0) - sil).norm() < 1e-12);  // silence held before the first sample
  CHECK((at(0.8) - sil).norm() < 1e-12);  // and after the last
  // the sparse weights say the same
  for (std::size_t f = 0; f < a.times.size(); ++f) {
    Eigen::RowVectorXd v = keys.origin.transpose();
    if (a.weight_begin[f] == a.weight_begin[f + 1]) v = sil;
    for (auto k = a.weight_begin[f]; k < a.weight_begin[f + 1]; ++k)
      v +=
          a.weights[k].weight * (keys.phone_keys.row(a.weights[k].phone) - keys.origin.transpose());
    CHECK((v - a.values.row(static_cast<Eigen::Index>(f))).norm() < 1e-6);
  }
}

TEST_CASE("emphasis gains and per-occurrence overrides") {
  const auto m = linear_model();
  auto keys = two_channel_keys(m);
  const auto phones = three_phones(m);
  coart::SynthOptions o = paper_100fps();
  const coart::PhoneId aa = phones.phones[1].id, mm = phones.phones[2].id;
  keys.gain[aa] = 2;  // exaggerate AA about the origin
  coart::KeyOverride ov;
  ov.index = 2;  // the M occurrence: channel b set, a kept, then halved
  ov.values = Eigen::Vector2d(std::nan(""), 0.9);
  ov.gain = 0.5;
  const std::vector<coart::KeyOverride> overrides{ov};
  const auto a = coart::synthesize(m, phones, keys, o, overrides);
  const Eigen::RowVectorXd origin = keys.origin.transpose();
  CHECK((a.values.row(30) - (origin + 2 * (keys.phone_keys.row(aa) - origin))).norm() < 1e-12);
  const Eigen::RowVectorXd m_key(Eigen::RowVector2d(keys.phone_keys(mm, 0), 0.9));
  CHECK((a.values.row(60) - (origin + 0.5 * (m_key - origin))).norm() < 1e-12);
  // bad input: phones out of order, a wrong override size, fps 0
  auto bad = phones;
  std::swap(bad.phones[1], bad.phones[2]);
  CHECK_THROWS_WITH_AS(coart::synthesize(m, bad, keys, o),
                       doctest::Contains("phones must come in time order"), coart::OptionError);
  std::vector<coart::KeyOverride> wrong{ov};
  wrong[0].values = Eigen::Vector3d(1, 2, 3);
  CHECK_THROWS_AS(coart::synthesize(m, phones, keys, o, wrong), coart::DimensionError);
  o.fps = 0;
  CHECK_THROWS_AS(coart::synthesize(m, phones, keys, o), coart::OptionError);
  // an override past the phones, once ignored silently
  std::vector<coart::KeyOverride> beyond{ov};
  beyond[0].index = 3;
  o.fps = 100;
  CHECK_THROWS_WITH_AS(coart::synthesize(m, phones, keys, o, beyond),
                       doctest::Contains("a key override for phone index 3, but"),
                       coart::OptionError);
}

TEST_CASE("articulation scales about the origin, frames stay in the key set's range, rest holds") {
  const auto m = linear_model();
  auto keys = two_channel_keys(m);
  const auto phones = three_phones(m);
  coart::SynthOptions o = paper_100fps();
  const coart::PhoneId aa = phones.phones[1].id;
  const Eigen::Vector2d g(3, 1);
  keys.articulate(g);
  keys.lo = Eigen::Vector2d(0.3, -1);
  keys.hi = Eigen::Vector2d(1, 1);
  const auto a = coart::synthesize(m, phones, keys, o);
  const Eigen::RowVectorXd expect = keys.phone_keys.row(aa);  // already articulated
  const Eigen::RowVectorXd origin = keys.origin.transpose();
  CHECK(expect[0] == doctest::Approx(0.5 + 3 * (0.1 * aa - 0.5)));
  CHECK(a.values(30, 0) == doctest::Approx(std::clamp(expect[0], 0.3, 1.0)));
  CHECK(a.values(30, 1) == doctest::Approx(expect[1]));
  for (Eigen::Index f = 0; f < a.values.rows(); ++f) CHECK(a.values(f, 0) >= 0.3);
  // the rig's neutral at rest, kept by the range though it lies outside it
  keys.set_rest(Eigen::Vector2d::Zero());
  CHECK(keys.lo[0] == 0);
  const auto r = coart::synthesize(m, phones, keys, o);
  CHECK(r.values.row(10).norm() < 1e-12);
  CHECK(r.values(30, 0) == doctest::Approx(std::clamp(expect[0], 0.0, 1.0)));  // the wider range
  CHECK_THROWS_AS(keys.set_rest(Eigen::Vector3d::Zero()), coart::DimensionError);
  CHECK_THROWS_AS(keys.articulate(Eigen::Vector2d(-1, 1)), coart::OptionError);
}

TEST_CASE("an animation longer than max_frames is refused before anything is allocated") {
  const auto m = linear_model();
  const auto keys = two_channel_keys(m);
  auto phones = three_phones(m);
  coart::SynthOptions o;
  o.max_frames = 40;
  CHECK_THROWS_WITH_AS(coart::synthesize(m, phones, keys, o),
                       doctest::Contains("49 frames (0.8 s at 60 fps), more than the limit of 40"),
                       coart::OptionError);
  o.max_frames = coart::default_max_frames;
  for (double end : {1e5, 1e300}) {  // 6 million frames; a count no size_t holds
    phones.phones.back().end = end;
    CHECK_THROWS_WITH_AS(coart::synthesize(m, phones, keys, o),
                         doctest::Contains("more than the limit of 1000000"), coart::OptionError);
  }
}

TEST_CASE("streaming gives the offline frames exactly; a bounded lookahead stays close") {
  const auto& b = coart_test::beat_model();
  const auto keys = coart::KeySet::from_model(b.model.info, coart::KeySet::Kind::means);
  const auto phones = coart_test::held_out_phones();
  REQUIRE(phones.size() > 100);
  coart::SynthOptions o;
  o.start = phones.start();
  const auto offline = coart::synthesize(b.model, phones, keys, o);
  CHECK(offline.coverage[0] > 0.5);  // mostly exact n-grams
  for (int lookahead : {0, 1, 3}) {
    CAPTURE(lookahead);
    coart::Stream<coart::TriphoneModel> stream(b.model, keys, o, {lookahead});
    std::vector<double> times;
    std::vector<Eigen::RowVectorXd> frames;
    double worst_latency = 0;  // how far the newest frame trails the newest phone's end
    int worst_samples = 0;     // samples pushed past the last committed one
    auto sink = [&](double t, const Eigen::VectorXd& f) {
      times.push_back(t);
      frames.push_back(f);
    };
    for (const auto& p : phones.phones) {
      stream.push(p, sink);
      CHECK(stream.frames_emitted() == times.size());
      if (!times.empty()) worst_latency = std::max(worst_latency, p.end - times.back());
      const auto& plan = stream.plan();
      if (!plan.segments.empty())
        worst_samples = std::max(worst_samples,
                                 static_cast<int>(plan.times.size()) - 1 -
                                     (plan.segments.back().first + plan.segments.back().order - 1));
    }
    stream.finish(sink);
    CHECK(stream.frames_emitted() == frames.size());
    REQUIRE(frames.size() == offline.times.size());
    double max_diff = 0;
    std::size_t differing = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      CHECK(times[f] == offline.times[f]);
      const double d =
          (frames[f] - offline.values.row(static_cast<Eigen::Index>(f))).cwiseAbs().maxCoeff();
      max_diff = std::max(max_diff, d);
      differing += d > 1e-9;
    }
    MESSAGE("lookahead " << lookahead << ": " << differing << " of " << frames.size()
                         << " frames differ (max " << max_diff << "), worst latency "
                         << worst_latency << " s, " << worst_samples << " samples");
    if (lookahead == 0) CHECK(max_diff < 1e-12);
    if (lookahead > 0) CHECK(worst_samples <= lookahead + 1);  // + the longest span - 1
    CHECK(static_cast<double>(differing) < 0.2 * static_cast<double>(frames.size()));
  }
}

TEST_CASE("mesh key shapes through a rig render what the channel curves do on the rig") {
  using Mesh = Eigen::Matrix<float, Eigen::Dynamic, 3>;
  const auto& b = coart_test::beat_model();
  auto keys = coart::KeySet::from_model(b.model.info, coart::KeySet::Kind::means);
  keys.weights = false;  // the rules of blendshape weights have no mesh counterpart either
  // a random rig: 50 vertices, one shape per channel but the last
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0, 1);
  const Mesh neutral = Mesh::NullaryExpr(50, 3, [&] { return g(rng); });
  std::vector<std::string> names(keys.channels.begin(), keys.channels.end() - 1);
  std::vector<Mesh> shapes;
  for (std::size_t i = 0; i < names.size(); ++i)
    shapes.push_back(neutral + Mesh::NullaryExpr(50, 3, [&] { return 0.1f * g(rng); }));
  std::vector<std::string> missing;
  const auto mesh_keys = coart::mesh_key_set(keys, neutral, names, shapes, &missing);
  CHECK(missing == std::vector<std::string>{keys.channels.back()});
  CHECK(mesh_keys.origin == neutral);
  // channel frames of a short phrase, and the same phrase rendered as meshes
  auto phones = coart_test::held_out_phones();
  phones.phones.resize(12);
  coart::SynthOptions o;
  o.start = phones.start();
  const coart::Animation a = coart::synthesize(b.model, phones, keys, o);
  const coart::AnimationOf<Mesh> m = coart::synthesize(b.model, phones, mesh_keys, o);
  REQUIRE(m.frames.size() == a.times.size());
  CHECK(m.times == a.times);
  CHECK(m.weights.size() == a.weights.size());
  double worst = 0;
  for (std::size_t f = 0; f < a.times.size(); ++f) {
    Mesh rig = neutral;  // the channel frame applied to the rig
    for (std::size_t c = 0; c < names.size(); ++c)
      rig +=
          static_cast<float>(a.values(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(c)) -
                             keys.origin[static_cast<Eigen::Index>(c)]) *
          (shapes[c] - neutral);
    worst = std::max(worst, static_cast<double>((m.frames[f] - rig).cwiseAbs().maxCoeff()));
  }
  // the deltas about the neutral, for code that blends them itself
  const auto deltas = coart::mesh_key_shapes(keys, neutral, names, shapes);
  REQUIRE(deltas.size() == mesh_keys.phone_keys.size());
  CHECK((deltas[3] + neutral - mesh_keys.phone_keys[3]).cwiseAbs().maxCoeff() < 1e-5f);
  CHECK(worst < 1e-4);
}

TEST_CASE("key shapes of a struct, by channel name: the channel frames, offline and streaming") {
  const auto& b = coart_test::beat_model();
  auto keys = coart::KeySet::from_model(b.model.info, coart::KeySet::Kind::means);
  keys.set_gain("AA", 1.5, b.model.info);  // the channel set's controls come along
  auto phones = coart_test::held_out_phones();
  phones.phones.resize(40);
  coart::SynthOptions o;
  o.start = phones.start();
  const auto jaw = coart::key_set_of<Jaw>(keys);
  CHECK(jaw.channels == std::vector<std::string>{"mouthClose", "jawOpen"});
  REQUIRE(jaw.lo);
  const coart::Animation a = coart::synthesize(b.model, phones, keys, o);
  const coart::AnimationOf<Jaw> j = coart::synthesize(b.model, phones, jaw, o);
  const auto col = [&](std::string_view n) {
    return static_cast<Eigen::Index>(std::find(keys.channels.begin(), keys.channels.end(), n) -
                                     keys.channels.begin());
  };
  REQUIRE(j.frames.size() == a.times.size());
  CHECK(j.weights.size() == a.weights.size());
  double worst = 0;
  for (std::size_t f = 0; f < j.frames.size(); ++f) {
    const auto row = static_cast<Eigen::Index>(f);
    worst = std::max({worst, std::abs(j.frames[f].jawOpen - a.values(row, col("jawOpen"))),
                      std::abs(j.frames[f].mouthClose - a.values(row, col("mouthClose")))});
  }
  CHECK(worst < 1e-5);
  // the stream of the same key set gives the offline frames
  coart::StreamOf<Jaw, coart::TriphoneModel> stream(b.model, jaw, o);
  std::vector<Jaw> streamed;
  auto sink = [&](double, const Jaw& f) { streamed.push_back(f); };
  for (const auto& p : phones.phones) stream.push(p, sink);
  stream.finish(sink);
  REQUIRE(streamed.size() == j.frames.size());
  for (std::size_t f = 0; f < streamed.size(); ++f)
    CHECK((streamed[f].jawOpen == j.frames[f].jawOpen &&
           streamed[f].mouthClose == j.frames[f].mouthClose));
  // an override of one occurrence, in K: the jaw of phone 5 held shut, its closure kept
  coart::KeyOverrideOf<Jaw> ov{5, Jaw{std::nanf(""), 0.0f}, 1.0};
  const auto shut = coart::synthesize(b.model, phones, jaw, o, std::span(&ov, 1));
  const auto at = static_cast<std::size_t>(std::lround((phones.phones[5].mid() - o.start) * o.fps));
  CHECK(shut.frames[at].jawOpen < j.frames[at].jawOpen);
  // a stream copies its overrides: a temporary vector of them, gone before the first phone, still
  // holds the jaw shut (ASan would see a stream that kept the span)
  coart::StreamOf<Jaw, coart::TriphoneModel> held(b.model, jaw, o, {},
                                                  std::vector<coart::KeyOverrideOf<Jaw>>{ov});
  std::vector<Jaw> held_frames;
  auto held_sink = [&](double, const Jaw& f) { held_frames.push_back(f); };
  for (const auto& p : phones.phones) held.push(p, held_sink);
  held.finish(held_sink);
  REQUIRE(held_frames.size() == shut.frames.size());
  for (std::size_t f = 0; f < held_frames.size(); ++f)
    CHECK((held_frames[f].jawOpen == shut.frames[f].jawOpen &&
           held_frames[f].mouthClose == shut.frames[f].mouthClose));
  // a member with no channel: refused with its name, or reported and left at 0
  CHECK_THROWS_WITH_AS(coart::key_set_of<Tongue>(keys), doctest::Contains("member 'tongueOut'"),
                       coart::OptionError);
  std::vector<std::string> missing;
  const auto tongue = coart::key_set_of<Tongue>(keys, &missing);
  CHECK(missing == std::vector<std::string>{"tongueOut"});
  const auto t = coart::synthesize(b.model, phones, tongue, o);
  for (std::size_t f = 0; f < t.frames.size(); ++f) CHECK(t.frames[f].tongueOut == 0);
}

TEST_CASE("blendshape weights stay in [0, 1], mouthClose at most jawOpen; other channels do not") {
  CHECK(coart::blendshape_weight_channels({"jawOpen", "mouthClose", "cheekPuff", "TongueOut"}));
  CHECK(coart::blendshape_weight_channels({"eyeBlinkLeft", "browInnerUp", "noseSneerLeft"}));
  CHECK_FALSE(coart::blendshape_weight_channels({}));
  CHECK_FALSE(coart::blendshape_weight_channels({"jawOpen", "jaw.x"}));         // a marker
  CHECK_FALSE(coart::blendshape_weight_channels({"jaw.0", "jaw.1", "expr0"}));  // FLAME
  CHECK_FALSE(coart::blendshape_weight_channels({"pc0", "pc1"}));               // PCA
  CHECK_FALSE(coart::blendshape_weight_channels({"mouth12", "mouth13"}));       // landmarks
  CHECK_FALSE(coart::blendshape_weight_channels({"ul_x", "ll_y"}));             // EMA coils
  const auto m = linear_model();
  const auto phones = three_phones(m);
  auto keys = two_channel_keys(m);
  keys.channels = {"jawOpen", "mouthClose", "mouthPucker"};
  keys.phone_keys = Eigen::MatrixXd::Zero(keys.phone_keys.rows(), 3);
  keys.origin = Eigen::Vector3d::Zero();
  const auto aa = phones.phones[1].id, mm = phones.phones[2].id;
  keys.phone_keys.row(aa) << 0.9, 0.3, -0.2;  // times the gain 2: the jaw at 1.8
  keys.phone_keys.row(mm) << 0.1, 0.6, 1.4;   // lips closed harder than the jaw opens
  keys.gain[aa] = 2;
  const coart::SynthOptions o = paper_100fps();
  auto check_rules = [](const Eigen::MatrixXd& v) {
    CHECK(v.minCoeff() >= 0);
    CHECK(v.maxCoeff() <= 1);
    CHECK((v.col(1).array() <= v.col(0).array()).all());
  };
  const auto a = coart::synthesize(m, phones, keys, o);
  check_rules(a.values);
  CHECK(a.values(30, 0) == doctest::Approx(1));    // AA: the jaw at most 1
  CHECK(a.values(30, 2) == doctest::Approx(0));    // a negative weight is 0
  CHECK(a.values(60, 1) == doctest::Approx(0.1));  // M: mouthClose down to jawOpen
  CHECK(a.values(60, 2) == doctest::Approx(1));
  // the same rules for key shapes of a struct (mouthClose before jawOpen)
  const auto jaw = coart::key_set_of<Jaw>(keys);
  const auto b = coart::synthesize(m, phones, jaw, o);
  for (std::size_t f = 0; f < b.frames.size(); ++f) {
    CHECK(b.frames[f].mouthClose == doctest::Approx(a.values(static_cast<Eigen::Index>(f), 1)));
    CHECK(b.frames[f].jawOpen == doctest::Approx(a.values(static_cast<Eigen::Index>(f), 0)));
  }
  // marker coordinates are not weights: no clamp; nor where the key set says so
  keys.channels = {"jaw.x", "lip.y", "lip.z"};
  const auto c = coart::synthesize(m, phones, keys, o);
  CHECK(c.values(30, 0) == doctest::Approx(1.8));
  CHECK(c.values(60, 2) == doctest::Approx(1.4));
  keys.channels = {"jawOpen", "mouthClose", "mouthPucker"};
  keys.weights = false;
  const auto d = coart::synthesize(m, phones, keys, o);
  CHECK(d.values(30, 0) == doctest::Approx(1.8));
  CHECK(d.values(60, 1) == doctest::Approx(0.6));
}

TEST_CASE("one synthesize: the channel case is the generic one; model or planner, the same") {
  static_assert(std::is_same_v<coart::Animation, coart::AnimationOf<Eigen::VectorXd>>);
  const auto& b = coart_test::beat_model();
  const auto keys = coart::KeySet::from_model(b.model.info, coart::KeySet::Kind::means);
  auto phones = coart_test::held_out_phones();
  phones.phones.resize(40);
  coart::SynthOptions o;
  o.start = phones.start();
  const coart::Animation by_model = coart::synthesize(b.model, phones, keys, o);
  coart::Planner<coart::TriphoneModel> planner(b.model, o.plan);
  const coart::Animation by_planner = coart::synthesize(planner, phones, keys, o);
  CHECK(by_model.values == by_planner.values);
  CHECK(by_model.weights.size() == by_planner.weights.size());
  // key_set_of<VectorXd> is the key set itself: the same animation
  CHECK(coart::synthesize(b.model, phones, coart::key_set_of<Eigen::VectorXd>(keys), o).values ==
        by_model.values);
  // a struct of two of its channels: channel_animation() gives those columns
  const auto mj = coart::key_set_of<Jaw>(keys);
  const coart::AnimationOf<Jaw> a = coart::synthesize(planner, phones, mj, o);
  const coart::Animation c = coart::channel_animation(a);
  CHECK(c.channels == std::vector<std::string>{"mouthClose", "jawOpen"});
  REQUIRE(c.values.rows() == by_model.values.rows());
  const auto jc =
      std::find(keys.channels.begin(), keys.channels.end(), "jawOpen") - keys.channels.begin();
  for (Eigen::Index f = 0; f < c.values.rows(); ++f)
    CHECK(c.values(f, 1) == doctest::Approx(by_model.values(f, jc)).epsilon(1e-5));
  CHECK(c.times == by_model.times);
  CHECK(c.weight_begin == by_model.weight_begin);
}
