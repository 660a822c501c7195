// learn/fit_dominance.hpp: dominance parameters recovered from frames a known dominance made.
#include <coart/learn/fit_dominance.hpp>

#include <doctest/doctest.h>

#include <cmath>

namespace {
// Three phones and silence, one viseme class besides silence.
coart::ModelInfo three_phones() {
  coart::ModelInfo info;
  info.phones = {"sil", "AA", "B", "IY"};
  info.classes = {"sil", "v"};
  info.class_of = {0, 1, 1, 1};
  return info;
}

// 40 phones of 0.1 s cycling through the three, frames at 100 fps (no frames yet).
coart::BlendPiece cycling_piece() {
  coart::BlendPiece p;
  for (int i = 0; i < 40; ++i) {
    p.sample_times.push_back(0.05 + 0.1 * i);
    p.phones.push_back(static_cast<coart::PhoneId>(1 + i % 3));
    p.durations.push_back(0.1);
  }
  for (int f = 5; f <= 395; ++f) p.times.push_back(f / 100.0);
  return p;
}
}  // namespace

TEST_CASE("fit_dominance: a shared dominance is recovered from frames it made") {
  // 40 phones of 0.1 s cycling through 3 phones, frames at 100 fps, blended by theta 12, c 1
  const coart::ModelInfo info = three_phones();
  coart::BlendPiece p = cycling_piece();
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

TEST_CASE("dominance_samples: classes and vowel flags from the model's phones") {
  coart::ModelInfo info;
  info.phones = {"sil", "AA", "B", "IY"};
  info.classes = {"sil", "open", "PP"};
  info.class_of = {0, 1, 2, 1};
  coart::BlendPiece p;
  p.sample_times = {0.05, 0.15, 0.3};
  p.phones = {1, 2, 3};
  p.durations = {0.1, 0.1, 0.2};
  const coart::DominanceSamples s = coart::dominance_samples(p, info);
  CHECK(s.mids == p.sample_times);
  CHECK(s.durations == p.durations);
  CHECK(s.classes == std::vector<coart::VisemeId>{1, 2, 1});
  CHECK(s.vowel == std::vector<std::uint8_t>{1, 0, 1});
  info.class_of.clear();  // no classes: one for all
  CHECK(coart::dominance_samples(p, info).classes == std::vector<coart::VisemeId>{0, 0, 0});
  p.phones[2] = 4;  // outside the phone set
  CHECK_THROWS_AS(coart::dominance_samples(p, info), coart::DimensionError);
  p.phones.pop_back();
  CHECK_THROWS_AS(coart::dominance_samples(p, info), coart::DimensionError);
}

TEST_CASE(
    "fit_dominance with key_ridge: keys solved with the parameters fit frames wrong keys miss") {
  const coart::ModelInfo info = three_phones();
  coart::BlendPiece p = cycling_piece();
  Eigen::MatrixXd truth(4, 2);
  truth << 0, 0, 1, 0, 0, 1, -1, -1;
  const Eigen::VectorXd origin = Eigen::Vector2d::Zero();
  coart::Dominance d;
  d.theta = {20};
  d.c = {1};
  p.frames = d.blend(coart::dominance_samples(p, info), p.times)
                 .apply(coart::detail::sample_keys(p, truth), origin);
  Eigen::MatrixXd wrong = truth;
  wrong.bottomRows(3).array() += 0.4;
  coart::DominanceFitOptions o;
  o.per_class = false;
  o.iterations = 30;
  const auto given = coart::fit_dominance({p}, info, wrong, origin, o);
  CHECK(given.keys == wrong);
  o.key_ridge = 1e-6;
  const auto solved = coart::fit_dominance({p}, info, wrong, origin, o);
  CHECK(solved.rmse < 0.1 * given.rmse);
  // keys and rate trade off (a slower rate with keys further out blends alike): the keys move
  // toward the truth, not onto it
  CHECK((solved.keys - truth).norm() < 0.6 * (wrong - truth).norm());
  CHECK(solved.keys.row(0) == wrong.row(0));  // silence is never sampled: its prior
}
