// learn/dataset.hpp: build_dataset (channels, gaps, ranges, PCA) and Dataset::utterances, on a
// small hand-made take with known answers.
#include <coart/learn/dataset.hpp>

#include "small_take.hpp"

#include <doctest/doctest.h>

namespace {
using coart_test::mouth;
using coart_test::phone;
using coart_test::take;
using coart_test::take_phones;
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

TEST_CASE("build_dataset: a longer max_gap fills the gap; a range with no motion is refused") {
  coart::DatasetOptions o = mouth();
  o.max_gap = 0.5;  // the 0.19 s gap is filled: one piece, interpolated on the line
  const coart::Dataset ds = coart::build_dataset({coart::TakeInput{take(), take_phones()}}, o);
  REQUIRE(ds.pieces.size() == 1);
  REQUIRE(ds.pieces[0].channels.rows() == 101);
  CHECK(ds.pieces[0].channels(60, 0) == doctest::Approx(0.6));
  CHECK(ds.pieces[0].channels(60, 1) == doctest::Approx(1.2));
  CHECK(ds.pieces[0].phones.size() == 5);
  // the utterances share the dataset's PCA coefficients, frame for frame
  CHECK(ds.utterances(0)[0].coeffs.rows() == 101);
  coart::TakeInput outside{take(), take_phones(), 5.0, 6.0};
  CHECK_THROWS_AS(coart::build_dataset({outside}, mouth()), coart::OptionError);
}

TEST_CASE("default_channels: landmarks, FLAME parameters or the ARKit mouth") {
  coart::MotionTrack t;
  t.channels = {"jawOpen", "mouthClose"};
  CHECK(coart::default_channels(t) == std::string(coart::arkit_mouth_channels));
  t.channels = {"expr0", "expr1", "jaw.x", "jaw.y"};
  CHECK(coart::default_channels(t) == std::string(coart::flame_channels));
  t.channels = {"lip48.x", "lip48.y"};
  CHECK(coart::default_channels(t) == std::string(coart::landmark_mouth_channels));
}
