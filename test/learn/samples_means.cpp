// learn/dataset.hpp (pieces, utterances and the lag), learn/relations.hpp (phone samples, phone
// means), learn/key_shapes.hpp, learn/blend_keys.hpp and learn/fit_dominance.hpp, on small
// hand-made takes with known answers.
#include <coart/learn/fit_dominance.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/model/midpoint_samples.hpp>

#include "synthetic.hpp"

#include <doctest/doctest.h>

#include <cmath>

namespace {
using coart_test::phone;

// 100 fps, 0..1 s; jawOpen = t, mouthClose = 2 t; a gap of missing frames 0.5..0.7 s (longer
// than max_gap) splits the take; an unselected channel "eyeBlink"
coart::MotionTrack take() {
  coart::MotionTrack m;
  m.channels = {"jawOpen", "eyeBlink", "mouthClose"};
  m.rate = 100;
  m.source = "take";
  m.values.resize(101, 3);
  for (int f = 0; f <= 100; ++f) {
    const double t = f / 100.0;
    m.times.push_back(t);
    m.values.row(f) << t, 0.5, 2 * t;
    if (t > 0.5 && t < 0.7) m.values(f, 0) = m.values(f, 2) = NAN;
  }
  return m;
}
coart::DatasetOptions mouth() {
  coart::DatasetOptions o;
  o.channels = "jaw*,mouth*";
  return o;
}
coart::PhoneSequence take_phones() {
  coart::PhoneSequence s;
  s.phones = {phone(1, 0.0, 0.2), phone(2, 0.2, 0.4), phone(1, 0.4, 0.5), phone(3, 0.7, 0.8),
              phone(2, 0.8, 1.0)};
  return s;
}
}  // namespace

TEST_CASE("build_dataset: selected channels, pieces split at long gaps, phones in range") {
  coart::TakeInput in{take(), take_phones()};
  const coart::Dataset ds = coart::build_dataset({in}, mouth());
  CHECK(ds.channels == std::vector<std::string>{"jawOpen", "mouthClose"});
  REQUIRE(ds.pieces.size() == 2);
  CHECK(ds.pieces[0].times.front() == 0);
  CHECK(ds.pieces[0].times.back() == doctest::Approx(0.5));
  CHECK(ds.pieces[1].times.front() == doctest::Approx(0.7));
  CHECK(ds.frames() == ds.pieces[0].coeffs.rows() + ds.pieces[1].coeffs.rows());
  // the data lie on a line: one PCA dimension, and it reconstructs the channels
  CHECK(ds.pca.dims() == 1);
  const Eigen::MatrixXd back =
      (ds.pieces[1].coeffs * ds.pca.basis.transpose()).rowwise() + ds.pca.mean.transpose();
  CHECK((back - ds.pieces[1].channels).norm() < 1e-9);
  // a range keeps the phones inside it
  coart::TakeInput ranged{take(), take_phones(), 0.15, 0.9};
  const coart::Dataset r = coart::build_dataset({ranged}, mouth());
  REQUIRE(r.pieces.size() == 2);
  for (const auto& p : r.pieces) {  // each piece lists the take's phones inside the range
    REQUIRE(p.phones.size() == 3);
    CHECK(p.phones.phones[0].start == doctest::Approx(0.2));
    CHECK(p.phones.phones[2].end == doctest::Approx(0.8));
  }
  CHECK_THROWS_AS(coart::build_dataset({}), coart::OptionError);
  coart::TakeInput other{take(), take_phones()};
  other.motion.channels[2] = "mouthFunnel";
  CHECK_THROWS_AS(coart::build_dataset({in, other}, mouth()), coart::DimensionError);
}

TEST_CASE("Dataset::utterances(lag) moves the phones by +lag into motion time") {
  const coart::Dataset ds =
      coart::build_dataset({coart::TakeInput{take(), take_phones()}}, mouth());
  const auto us = ds.utterances(0.05);
  REQUIRE(us.size() == 2);
  CHECK(us[0].phones.phones[1].start == doctest::Approx(0.25));
  CHECK(us[0].phones.phones[1].end == doctest::Approx(0.45));
  CHECK(us[0].coeffs == ds.pieces[0].coeffs);
  CHECK(us[1].times == ds.pieces[1].times);
}

TEST_CASE("phone_samples: the frame nearest each midpoint inside the track") {
  const std::vector<double> times{0, 0.1, 0.2, 0.3};
  coart::PhoneSequence s;
  s.phones = {phone(1, -0.2, 0.0), phone(2, 0.0, 0.14), phone(3, 0.14, 0.3), phone(4, 0.3, 0.5)};
  const auto samples = coart::phone_samples(times, s);
  // mids -0.1 (outside), 0.07 (-> 0.1), 0.22 (-> 0.2), 0.4 (outside)
  REQUIRE(samples.size() == 2);
  CHECK(samples[0].id == 2);
  CHECK(samples[0].frame == 1);
  CHECK(samples[0].phone == 1);
  CHECK(samples[1].frame == 2);
  CHECK(samples[1].time == 0.2);
  CHECK(coart::phone_samples({}, s).empty());
}

TEST_CASE("phone_means: per-phone means of the sample frames over every utterance") {
  Eigen::MatrixXd a(3, 2), b(2, 2);
  a << 1, 2, 3, 4, 5, 6;
  b << 10, 20, 30, 40;
  const std::vector<const Eigen::MatrixXd*> frames{&a, &b};
  const std::vector<std::vector<coart::PhoneSample>> samples{
      {{1, 0, 0, 0}, {2, 1, 0, 1}, {1, 2, 0, 2}}, {{2, 1, 0, 0}}};
  const auto m = coart::phone_means(
      samples, [&](std::size_t u) -> const Eigen::MatrixXd& { return *frames[u]; }, 4, 2);
  CHECK(m.counts == std::vector<std::uint32_t>{0, 2, 2, 0});
  CHECK(m.means.row(1) == Eigen::RowVector2d(3, 4));      // (1,2) and (5,6)
  CHECK(m.means.row(2) == Eigen::RowVector2d(16.5, 22));  // (3,4) and (30,40)
  CHECK(m.means.row(0).isZero());
  CHECK(m.means.row(3).isZero());
}

TEST_CASE("phone_mean_key_shapes: the means of the sample frames, NaN for unseen phones") {
  const coart::Dataset ds =
      coart::build_dataset({coart::TakeInput{take(), take_phones()}}, mouth());
  const auto ks = coart::phone_mean_key_shapes(ds, 0.0, 5);
  // phone 1: mids 0.1 and 0.45 -> jawOpen 0.1, 0.45; phone 2: 0.3 and 0.9; phone 3: 0.75
  CHECK(ks.counts == std::vector<std::uint32_t>{0, 2, 2, 1, 0});
  CHECK(ks.means(1, 0) == doctest::Approx(0.275));
  CHECK(ks.means(1, 1) == doctest::Approx(0.55));
  CHECK(ks.means(2, 0) == doctest::Approx(0.6));
  CHECK(ks.means(3, 0) == doctest::Approx(0.75));
  CHECK(std::isnan(ks.means(4, 0)));
  CHECK(ks.lo == Eigen::Vector2d(0, 0));
  CHECK(ks.hi == Eigen::Vector2d(1, 2));
  CHECK(ks.channels == ds.channels);
  CHECK(ks.pca_basis == ds.pca.basis);
}

TEST_CASE("blend_pieces and solve_blend_keys: keys solved for a blend give its frames back") {
  const coart::Dataset ds =
      coart::build_dataset({coart::TakeInput{take(), take_phones()}}, mouth());
  const auto pieces = coart::blend_pieces(ds, 0.0);
  // piece 0: mids 0.1, 0.3, 0.45 (frames 0.1..0.45); piece 1: 0.75, 0.9
  REQUIRE(pieces.size() == 2);
  CHECK(pieces[0].phones == std::vector<coart::PhoneId>{1, 2, 1});
  CHECK(pieces[0].times.front() == doctest::Approx(0.1));
  CHECK(pieces[0].times.back() == doctest::Approx(0.45));
  CHECK(pieces[0].frames.rows() == static_cast<Eigen::Index>(pieces[0].times.size()));
  CHECK(pieces[1].phones == std::vector<coart::PhoneId>{3, 2});
  CHECK(pieces[1].durations[0] == doctest::Approx(0.1));
  CHECK(pieces[1].durations[1] == doctest::Approx(0.2));
  // frames made by linear blending of known keys: the solve gives those keys back
  Eigen::MatrixXd truth(4, 2);
  truth << 0, 0, 1, -1, 2, 3, -2, 0.5;
  const Eigen::VectorXd origin = Eigen::Vector2d(0.5, 0.5);
  std::vector<coart::BlendPiece> made = pieces;
  std::vector<coart::BlendMatrix> blends;
  for (auto& p : made) {
    blends.push_back(coart::linear_blend(p.sample_times, p.times));
    p.frames = blends.back().apply(coart::detail::sample_keys(p, truth), origin);
  }
  const Eigen::MatrixXd prior = Eigen::MatrixXd::Zero(4, 2);
  const Eigen::MatrixXd k = coart::solve_blend_keys(made, blends, prior, origin, 1e-9);
  CHECK((k.bottomRows(3) - truth.bottomRows(3)).norm() < 1e-6);
  CHECK(k.row(0).norm() < 1e-6);  // never sampled: at the prior
  CHECK_THROWS_AS(coart::solve_blend_keys(made, blends, prior, origin, 0), coart::OptionError);
  blends.pop_back();
  CHECK_THROWS_AS(coart::solve_blend_keys(made, blends, prior, origin, 1), coart::DimensionError);
}

TEST_CASE("fit_dominance: a shared dominance is recovered from frames it made") {
  // 40 phones of 0.1 s cycling through 3 phones, frames at 100 fps, blended by theta 12, c 1
  coart::ModelInfo info;
  info.phones = {"sil", "AA", "B", "IY"};
  info.classes = {"sil", "v"};
  info.class_of = {0, 1, 1, 1};
  coart::BlendPiece p;
  for (int i = 0; i < 40; ++i) {
    p.sample_times.push_back(0.05 + 0.1 * i);
    p.phones.push_back(static_cast<coart::PhoneId>(1 + i % 3));
    p.durations.push_back(0.1);
  }
  for (int f = 5; f <= 395; ++f) p.times.push_back(f / 100.0);
  Eigen::MatrixXd keys(4, 2);
  keys << 0, 0, 1, 0, 0, 1, -1, -1;
  const Eigen::VectorXd origin = Eigen::Vector2d::Zero();
  coart::Dominance truth;
  truth.theta = {12};
  truth.c = {1};
  p.frames = truth.blend(coart::dominance_samples(p, info), p.times)
                 .apply(coart::detail::sample_keys(p, keys), origin);
  coart::DominanceFitOptions o;
  o.per_class = false;
  o.iterations = 40;
  const auto r = coart::fit_dominance({p}, info, keys, origin, o);
  CHECK(r.rmse < 1e-3);
  CHECK(r.dominance.shared());
  CHECK(r.dominance.theta[0] == doctest::Approx(12).epsilon(0.05));
  CHECK(r.keys == keys);  // key_ridge 0: the given keys
  CHECK_THROWS_AS(coart::fit_dominance({}, info, keys, origin, o), coart::OptionError);
}

TEST_CASE("Model: one table per order, the info it carries") {
  using M = coart::Model<coart::MaxOrder<4>, coart::Degree<2>>;
  static_assert(M::degree == 2 && M::max_order == 4);
  static_assert(coart::TriphoneModel::degree == 3 && coart::TriphoneModel::max_order == 3);
  M m;
  CHECK(m.table<2>().size() == 0);
  CHECK(m.table<4>().size() == 0);
  CHECK(m.class_table<3>().size() == 0);
  int orders = 0;
  m.for_each_order([&](auto n) { orders += decltype(n)::value; });
  CHECK(orders == 2 + 3 + 4);
  m.info.phones = {"sil", "AA"};
  m.info.class_of = {0, 1};
  CHECK(m.info.class_of_phone(1) == 1);
  CHECK(m.info.blend(coart::BlendMethod::linear) == nullptr);
  m.info.blends.push_back({});
  m.info.blends.back().method = coart::BlendMethod::linear;
  CHECK(m.info.blend(coart::BlendMethod::linear) == &m.info.blends.back());
}
