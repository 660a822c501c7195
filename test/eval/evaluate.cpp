#include <coart/eval/evaluate.hpp>
#include <coart/io/beat_json.hpp>
#include <coart/io/est.hpp>
#include <coart/io/label_file.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/learn/fit_blends.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/learner.hpp>

#include "../io/malformed.hpp"

#include <doctest/doctest.h>

namespace {
struct Split {
  coart::MotionTrack motion;
  coart::PhoneSequence phones;
  coart::TriphoneModel model;
};
Split train(double lag, double shrink) {
  const std::string b = coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head");
  Split s{coart::read_beat_json(b + ".json"), coart::read_textgrid(b + ".TextGrid"), {}};
  coart::TakeInput take{s.motion, s.phones, -INFINITY, 39.9};
  const auto ds = coart::build_dataset({take});
  const auto us = ds.utterances(lag);
  coart::LearnOptions lo;
  lo.shrink = shrink;
  s.model = coart::learn<coart::TriphoneModel>(us, lo);
  s.model.info.lag = lag;
  s.model.info.key_shapes = coart::phone_mean_key_shapes(ds, lag, s.model.info.phones.size());
  std::vector<Eigen::MatrixXd> ch;
  for (const auto& p : ds.pieces) ch.push_back(p.channels);
  const auto cm = coart::fit_cohen_massaro(ch, us, coart::data_key_shapes(s.model.info));
  s.model.info.cm_theta = cm.theta;
  s.model.info.cm_c = cm.c;
  return s;
}
}  // namespace

TEST_CASE("paper-faithful settings reproduce DESIGN.md's reference figures within 3%") {
  // Reference (independent prototype): train 0-39.9 s, test 39.9-51 s, K = 9, degree 3, orders
  // 2-3, phone-mean keys, unseen diphones linear. Lag 0.15: learned 0.0694, linear 0.0685,
  // Cohen-Massaro 0.0683 (theta 20/s). Lag 0: 0.0819, 0.0813, 0.0810.
  for (auto [lag, learned, linear, cm] : {std::array<double, 4>{0.15, 0.0694, 0.0685, 0.0683},
                                          std::array<double, 4>{0.0, 0.0819, 0.0813, 0.0810}}) {
    const double shown_lag = lag;  // CAPTURE cannot take a structured binding on clang 14
    CAPTURE(shown_lag);
    const auto s = train(lag, 0);
    coart::EvalOptions o;
    o.range_start = 39.9;
    o.plan = coart::PlanOptions::paper();
    const auto r = coart::evaluate(s.model, s.motion, s.phones, o);
    CHECK(r.learned.rmse == doctest::Approx(learned).epsilon(0.03));
    CHECK(r.linear.rmse == doctest::Approx(linear).epsilon(0.03));
    CHECK(r.cohen_massaro.rmse == doctest::Approx(cm).epsilon(0.03));
    CHECK(r.coverage[1] == 0);  // no class back-off in the paper
    CHECK(r.coverage[2] == 0);
    CHECK(r.phones > 100);
    MESSAGE("lag " << lag << ": learned " << r.learned.rmse << ", linear " << r.linear.rmse
                   << ", CM " << r.cohen_massaro.rmse << " (theta " << s.model.info.cm_theta
                   << ", c " << s.model.info.cm_c << ")");
  }
}

TEST_CASE("oracle keys isolate co-articulation: every method's error drops") {
  const auto s = train(0.15, 0);
  coart::EvalOptions o;
  o.range_start = 39.9;
  const auto data = coart::evaluate(s.model, s.motion, s.phones, o);
  o.keys = coart::KeySource::oracle;
  const auto oracle = coart::evaluate(s.model, s.motion, s.phones, o);
  CHECK(oracle.learned.rmse < data.learned.rmse);
  CHECK(oracle.linear.rmse < data.linear.rmse);
  CHECK(oracle.cohen_massaro.rmse < data.cohen_massaro.rmse);
  CHECK(oracle.learned.corr > data.learned.corr);
}

TEST_CASE("every method is scored on its own: no score depends on which other methods ran") {
  auto s = train(0.15, 5);
  coart::EvalOptions o;
  o.range_start = 39.9;
  o.bootstrap = false;
  const auto before = coart::evaluate(s.model, s.motion, s.phones, o);
  CHECK(before.method("dominance") == nullptr);  // a model without blends: the classic rows
  CHECK(before.method("cohen_massaro")->scores.rmse == before.cohen_massaro.rmse);
  // add the fitted blends (a few optimizer steps are enough for this check)
  const auto ds = coart::build_dataset({coart::TakeInput{s.motion, s.phones, -INFINITY, 39.9}});
  coart::BlendFitOptions bo;
  bo.iterations = 2;
  bo.ridge = 300;
  s.model.info.blends = coart::fit_blends(ds, 0.15, s.model.info, bo).blends;
  const auto after = coart::evaluate(s.model, s.motion, s.phones, o);
  REQUIRE(after.methods.size() == 5);
  CHECK(after.learned.rmse == before.learned.rmse);
  CHECK(after.linear.rmse == before.linear.rmse);  // data keys: the blends' keys are not used
  CHECK(after.method("cohen_massaro_shared")->scores.rmse == before.cohen_massaro.rmse);
  o.keys = coart::KeySource::oracle;
  const auto oracle = coart::evaluate(s.model, s.motion, s.phones, o);
  for (const auto& m : oracle.methods) {
    CAPTURE(m.name);
    CHECK(m.keys == "oracle");
    CHECK(m.scores.rmse < after.method(m.name)->scores.rmse);
  }
}

TEST_CASE(
    "eval intervals: each method's interval holds its estimate; identical methods differ by "
    "exactly zero") {
  const auto s = train(0.15, 5);
  coart::EvalOptions o;
  o.range_start = 39.9;
  o.boot.resamples = 400;
  const auto r = coart::evaluate(s.model, s.motion, s.phones, o);
  REQUIRE(r.bootstrap);
  CHECK(r.fps == doctest::Approx(60).epsilon(1e-6));
  for (std::size_t i = 0; i < r.methods.size(); ++i) {
    CAPTURE(r.methods[i].name);
    const auto& ci = r.bootstrap->at(i, coart::Metric::rmse);
    CHECK(ci.lo <= r.methods[i].scores.rmse);
    CHECK(ci.hi >= r.methods[i].scores.rmse);
    CHECK(ci.hi - ci.lo > 0);
    CHECK(r.methods[i].metrics.overall.rmse == doctest::Approx(r.methods[i].scores.rmse));
    const auto& self = r.bootstrap->diff(i, i, coart::Metric::rmse);
    CHECK(self.lo == 0);
    CHECK(self.hi == 0);
  }
}

TEST_CASE("a recording with other sensor offsets scores like the training one (real EMA)") {
  const std::string b = coart_test::data_path("mocha-fsew0-001/fsew0_001");
  const coart::MotionTrack a = coart::read_est(b + ".ema");
  const coart::PhoneSequence ph = coart::read_label_file(b + ".lab");
  coart::MotionTrack other = a;  // another session: every sensor elsewhere, by 1-3 of its std
  for (Eigen::Index c = 0; c < other.channel_count(); ++c) {
    const Eigen::ArrayXd v = a.values.col(c).array();
    const double sd = std::sqrt((v - v.mean()).square().mean());
    other.values.col(c).array() += (1 + static_cast<double>(c % 3)) * sd;
  }
  auto model_for = [&](coart::Centre centre) {
    coart::DatasetOptions o;
    o.channels = "";
    o.normalize.centre = centre;
    const auto ds = coart::build_dataset({coart::TakeInput{a, ph}}, o);
    auto m = coart::learn<coart::TriphoneModel>(ds.utterances(0));
    m.info.key_shapes = coart::phone_mean_key_shapes(ds, 0, m.info.phones.size());
    return m;
  };
  auto rmse = [](const coart::EvalResult& r) { return r.methods.front().scores.rmse; };
  coart::EvalOptions eo;
  eo.keys = coart::KeySource::data;
  eo.bootstrap = false;
  const auto centred = model_for(coart::Centre::automatic);  // EMA: the mean
  REQUIRE(centred.info.key_shapes->frame.centre == coart::Centre::mean);
  const double same = rmse(coart::evaluate(centred, a, ph, eo));
  const double moved = rmse(coart::evaluate(centred, other, ph, eo));
  MESSAGE("EMA RMSE: the training session " << same << ", another session " << moved);
  CHECK(moved == doctest::Approx(same).epsilon(1e-9));
  // without normalization the offsets are what gets scored
  const auto raw = model_for(coart::Centre::none);
  CHECK(raw.info.key_shapes->frame.empty());
  CHECK(rmse(coart::evaluate(raw, a, ph, eo)) == doctest::Approx(same).epsilon(1e-6));
  CHECK(rmse(coart::evaluate(raw, other, ph, eo)) > 1.5 * same);
}
