// learn/key_shapes.hpp: phone-mean key shapes of a small hand-made take with known answers.
#include <coart/learn/key_shapes.hpp>

#include "small_take.hpp"

#include <doctest/doctest.h>

#include <cmath>

namespace {
using coart_test::mouth;
using coart_test::phone;
using coart_test::take;
using coart_test::take_phones;
}  // namespace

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

TEST_CASE("phone_mean_key_shapes: the lag moves the samples into motion time") {
  const coart::Dataset ds =
      coart::build_dataset({coart::TakeInput{take(), take_phones()}}, mouth());
  const auto ks = coart::phone_mean_key_shapes(ds, 0.02, 4);
  // phone 1: mids 0.12 and 0.47; phone 2: 0.32 and 0.92; phone 3: 0.77 (jawOpen = t)
  CHECK(ks.counts == std::vector<std::uint32_t>{0, 2, 2, 1});
  CHECK(ks.means(1, 0) == doctest::Approx(0.295));
  CHECK(ks.means(2, 0) == doctest::Approx(0.62));
  CHECK(ks.means(3, 0) == doctest::Approx(0.77));
  CHECK(ks.means(3, 1) == doctest::Approx(1.54));  // mouthClose = 2 t
  CHECK(std::isnan(ks.means(0, 1)));               // silence never sampled
  CHECK(ks.pca_mean == ds.pca.mean);
}
