#include <coart/learn/context_keys.hpp>

#include <doctest/doctest.h>

#include <random>

namespace {
/// Pieces of phones 1..4, each 10 frames at 100 fps, one channel: the frame is the phone's level
/// (phone p: p) plus `effect` when phone 2 follows phone 3, plus noise.
coart::Dataset data_set(double effect, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(1, 4);
  std::normal_distribution<double> g(0, noise);
  coart::Dataset ds;
  ds.channels = {"c"};
  for (int u = 0; u < 60; ++u) {
    coart::DatasetPiece piece;
    std::vector<int> ids;
    for (int i = 0; i < 12; ++i) ids.push_back(pick(rng));
    piece.channels.resize(12 * 10, 1);
    for (int i = 0; i < 12; ++i) {
      piece.phones.phones.push_back({static_cast<coart::PhoneId>(ids[static_cast<std::size_t>(i)]),
                                     0.1 * i, 0.1 * (i + 1), ""});
      const double level =
          ids[static_cast<std::size_t>(i)] + (i > 0 && ids[static_cast<std::size_t>(i)] == 2 &&
                                                      ids[static_cast<std::size_t>(i) - 1] == 3
                                                  ? effect
                                                  : 0);
      for (int f = 0; f < 10; ++f) piece.channels(10 * i + f, 0) = level + g(rng);
    }
    for (int f = 0; f < 120; ++f) piece.times.push_back(0.01 * f + 0.005);
    piece.coeffs = piece.channels;
    ds.pieces.push_back(std::move(piece));
  }
  return ds;
}
}  // namespace

TEST_CASE("context keys: a neighbour's effect is learned, shrunk by its count") {
  const coart::Dataset ds = data_set(0.5, 0.05, 1);
  std::vector<std::pair<double, double>> errors;
  const double lambda = coart::choose_context_shrink(ds, 0, 5, {}, &errors);
  CHECK(std::isfinite(lambda));
  CHECK(errors.size() == coart::ContextKeyOptions{}.shrink_grid.size() + 1);
  CHECK(errors.back().second > errors.front().second);  // phone means alone predict worse
  const coart::ContextKeys ck = coart::learn_context_keys(ds, 0, 5, lambda);
  const Eigen::Index i = ck.find({3, 2, coart::ContextKeys::any});
  REQUIRE(i >= 0);
  const double n = ck.counts[static_cast<std::size_t>(i)];
  // the phone mean of 2 absorbs the effect's share n / count(2): the offset is the rest
  CHECK(n > 20);
  Eigen::MatrixXd o = ck.sample_offsets({3, 2});
  Eigen::MatrixXd o1 = ck.sample_offsets({1, 2});
  CHECK(o(1, 0) - o1(1, 0) == doctest::Approx(0.5).epsilon(0.15));
}

TEST_CASE("context keys: no effect, no offsets worth keeping") {
  const coart::Dataset ds = data_set(0, 0.3, 2);
  CHECK(coart::choose_context_shrink(ds, 0, 5) >= 50);
}
