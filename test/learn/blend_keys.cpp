// learn/blend_keys.hpp: blend pieces of a small hand-made take, and key shapes solved for a known
// blend.
#include <coart/learn/blend_keys.hpp>
#include <coart/learn/fit_dominance.hpp>

#include "small_take.hpp"

#include <doctest/doctest.h>

namespace {
using coart_test::mouth;
using coart_test::phone;
using coart_test::take;
using coart_test::take_phones;
}  // namespace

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

TEST_CASE("take_frames_between_samples: the frames from the first to the last sample") {
  coart::BlendPiece b;
  b.sample_times = {0.1, 0.3};
  std::vector<double> times;
  Eigen::MatrixXd frames(6, 1);
  for (int f = 0; f < 6; ++f) times.push_back(f / 10.0), frames(f, 0) = 10.0 * f;
  coart::take_frames_between_samples(times, frames, b);
  CHECK(b.times == std::vector<double>{0.1, 0.2, 0.3});
  REQUIRE(b.frames.rows() == 3);
  CHECK(b.frames(0, 0) == 10);
  CHECK(b.frames(2, 0) == 30);
}

TEST_CASE("solve_blend_keys: the ridge pulls a phone toward its prior, more for a larger ridge") {
  // one piece, two phones held alternately: frames equal the key of the sample they sit on
  coart::BlendPiece p;
  p.sample_times = {0.0, 1.0};
  p.phones = {1, 2};
  p.durations = {1, 1};
  p.times = {0.0, 1.0};
  p.frames.resize(2, 1);
  p.frames << 2, 4;
  coart::BlendMatrix w;  // frame 0: sample 0; frame 1: sample 1
  w.add(0, 1.0), w.end_row();
  w.add(1, 1.0), w.end_row();
  const Eigen::MatrixXd prior = Eigen::MatrixXd::Zero(3, 1);
  const Eigen::VectorXd origin = Eigen::VectorXd::Zero(1);
  // one frame per phone: K = y / (1 + ridge)
  const Eigen::MatrixXd k1 = coart::solve_blend_keys({p}, {w}, prior, origin, 1.0);
  CHECK(k1(1, 0) == doctest::Approx(1.0));
  CHECK(k1(2, 0) == doctest::Approx(2.0));
  CHECK(k1(0, 0) == 0);  // unseen: the prior
  const Eigen::MatrixXd k3 = coart::solve_blend_keys({p}, {w}, prior, origin, 3.0);
  CHECK(k3(1, 0) == doctest::Approx(0.5));
  CHECK_THROWS_AS(coart::solve_blend_keys({p}, {w}, prior, Eigen::VectorXd::Zero(2), 1.0),
                  coart::DimensionError);
}
