#include <coart/eval/bootstrap.hpp>

#include "../synthetic_tracks.hpp"

#include <doctest/doctest.h>

#include <random>

namespace {

using coart::Metric;

using coart::test::arkit_aperture;
using coart::test::arkit_track;
using coart::test::noisy;

}  // namespace

TEST_CASE("truth + noise of sigma: the RMSE interval covers sigma and narrows as 1/sqrt(F)") {
  // iid noise: short blocks (0.25 s) give many blocks, so the interval's width is itself well
  // estimated; averaged over three noise draws
  const double sigma = 0.05;
  coart::BootstrapOptions o;
  o.block_seconds = 0.25;
  double width[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const Eigen::Index F = i == 0 ? 600 : 2400;
    std::vector<Eigen::Index> rows;
    const Eigen::MatrixXd t = arkit_track(F, 8, 60, &rows);
    for (std::uint64_t seed : {11u, 12u, 13u}) {
      const auto b = coart::bootstrap(t, {noisy(t, sigma, seed)}, 60, rows, arkit_aperture(), o);
      const auto& r = b.at(0, Metric::rmse);
      CAPTURE(F);
      CAPTURE(seed);
      CHECK(r.lo < sigma);
      CHECK(r.hi > sigma);
      CHECK(r.lo < r.estimate);
      CHECK(r.estimate < r.hi);
      CHECK(r.valid == 2000);
      CHECK(b.block_frames == 15);
      CHECK(b.blocks == static_cast<std::size_t>(F / 15));
      width[i] += (r.hi - r.lo) / 3;
    }
  }
  MESSAGE("RMSE interval width: F 600 " << width[0] << ", F 2400 " << width[1]);
  CHECK(width[0] / width[1] > 1.6);  // 2 expected
  CHECK(width[0] / width[1] < 2.5);
  // the default 1 s blocks: 11 blocks of 60 frames, the last one 50
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(650, 4, 60, &rows);
  const auto b = coart::bootstrap(t, {noisy(t, sigma, 1)}, 60, rows, arkit_aperture());
  CHECK(b.block_frames == 60);
  CHECK(b.blocks == 11);
  CHECK(b.at(0, Metric::rmse).lo < b.at(0, Metric::rmse).estimate);
  CHECK(b.at(0, Metric::rmse).hi > b.at(0, Metric::rmse).estimate);
}

TEST_CASE("the point estimates are compute_metrics'; identical methods differ by exactly 0") {
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(480, 6, 60, &rows);
  const Eigen::MatrixXd p = noisy(t, 0.05, 3);
  const auto b = coart::bootstrap(t, {p, p}, 60, rows, arkit_aperture());
  const auto m = coart::compute_metrics(p, t, 60, rows, arkit_aperture());
  CHECK(b.at(0, Metric::rmse).estimate == m.overall.rmse);
  CHECK(b.at(0, Metric::corr).estimate == m.overall.corr);
  CHECK(b.at(0, Metric::range_ratio).estimate == m.overall.range_ratio);
  CHECK(b.at(0, Metric::closure_hit_rate).estimate == m.closure.hit_rate);
  CHECK(b.at(0, Metric::aperture_error).estimate == m.closure.aperture_rmse);
  CHECK(b.at(0, Metric::jerk_ratio).estimate == m.overall.jerk_ratio);
  CHECK(b.closure_level == m.closure.level);
  for (std::size_t k = 0; k < coart::metric_count; ++k) {
    const auto metric = static_cast<Metric>(k);
    CAPTURE(coart::metric_name(metric));
    const auto& i = b.at(0, metric);
    CHECK(i.lo <= i.estimate);
    CHECK(i.estimate <= i.hi);
    for (auto [x, y] : {std::pair<int, int>{0, 1}, {1, 0}, {0, 0}}) {
      const auto& d = b.diff(x, y, metric);
      CHECK(d.estimate == 0);
      CHECK(d.lo == 0);
      CHECK(d.hi == 0);
      CHECK(d.valid == 2000);
    }
  }
}

TEST_CASE("a clearly better method: the difference's interval excludes 0, with the sign") {
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(650, 10, 60, &rows);
  const double sigma = 0.05;
  const auto b = coart::bootstrap(t, {noisy(t, 0.5 * sigma, 1), noisy(t, sigma, 2)}, 60, rows,
                                  arkit_aperture());
  const auto& d = b.diff(0, 1, Metric::rmse);
  CHECK(d.estimate == doctest::Approx(-0.5 * sigma).epsilon(0.05));
  CHECK(d.hi < 0);
  CHECK(d.lo < d.estimate);
  const auto& e = b.diff(1, 0, Metric::rmse);
  CHECK(e.lo == doctest::Approx(-d.hi).epsilon(1e-12));
  CHECK(e.hi == doctest::Approx(-d.lo).epsilon(1e-12));
  CHECK(b.diff(0, 1, Metric::corr).lo > 0);        // less noise: higher correlation
  CHECK(b.diff(0, 1, Metric::jerk_ratio).hi < 0);  // and less jerk
  // both are noisier than the smooth truth; the difference's interval is narrower than either's
  CHECK(b.at(1, Metric::jerk_ratio).lo > 1);
  const auto& r0 = b.at(0, Metric::rmse);
  CHECK(d.hi - d.lo < r0.hi - r0.lo + (b.at(1, Metric::rmse).hi - b.at(1, Metric::rmse).lo));
}

TEST_CASE("one resample is the metrics of the drawn blocks, concatenated") {
  std::vector<Eigen::Index> rows;
  const double fps = 50;
  const Eigen::MatrixXd t =
      arkit_track(230, 5, fps, &rows);  // blocks of 50: 5 per resample, last 30
  Eigen::MatrixXd p = noisy(t, 0.04, 5);
  p.col(3) = 0.8 * p.col(3).array() + 0.1;
  const auto ap = arkit_aperture();
  const auto full = coart::compute_metrics(p, t, fps, rows, ap);
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    CAPTURE(seed);
    coart::BootstrapOptions o;
    o.resamples = 1;
    o.seed = seed;
    const auto b = coart::bootstrap(t, {p}, fps, rows, ap, o);
    // the same draws
    std::mt19937_64 rng(seed);
    Eigen::MatrixXd rt(230, 5), rp(230, 5);
    double hits = 0, n_rows = 0, se = 0, jp = 0, jt = 0;
    Eigen::Index at = 0;
    for (int k = 0; k < 5; ++k) {
      const auto s = static_cast<Eigen::Index>(coart::detail::uniform_below(rng, 230 - 50 + 1));
      const Eigen::Index len = k < 4 ? 50 : 30;
      rt.middleRows(at, len) = t.middleRows(s, len);
      rp.middleRows(at, len) = p.middleRows(s, len);
      for (auto r : rows)
        if (r >= s && r < s + len) {
          const double pa = ap(p.row(r)), ta = ap(t.row(r));
          hits += pa <= std::max(full.closure.level, ta);
          se += (pa - ta) * (pa - ta);
          ++n_rows;
        }
      const auto one =
          coart::compute_metrics(p.middleRows(s, len), t.middleRows(s, len), fps, {}, ap);
      jp += one.overall.jerk * static_cast<double>(len - 3);
      jt += one.overall.jerk_truth * static_cast<double>(len - 3);
      at += len;
    }
    const auto m = coart::compute_metrics(rp, rt, fps, {}, ap);
    auto one = [&](Metric k) {
      const auto& i = b.at(0, k);
      CHECK(i.lo == i.hi);
      return i.lo;
    };
    CHECK(one(Metric::rmse) == doctest::Approx(m.overall.rmse).epsilon(1e-12));
    CHECK(one(Metric::corr) == doctest::Approx(m.overall.corr).epsilon(1e-10));
    CHECK(one(Metric::range_ratio) == doctest::Approx(m.overall.range_ratio).epsilon(1e-10));
    CHECK(one(Metric::jerk_ratio) == doctest::Approx(jp / jt).epsilon(1e-10));
    if (n_rows > 0) {
      CHECK(one(Metric::closure_hit_rate) == doctest::Approx(hits / n_rows).epsilon(1e-12));
      CHECK(one(Metric::aperture_error) == doctest::Approx(std::sqrt(se / n_rows)).epsilon(1e-10));
    }
  }
}

TEST_CASE("deterministic for a seed; another seed draws other blocks") {
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(400, 4, 60, &rows);
  const std::vector<Eigen::MatrixXd> ps = {noisy(t, 0.05, 1), noisy(t, 0.08, 2)};
  coart::BootstrapOptions o;
  o.resamples = 300;
  o.seed = 42;
  const auto a = coart::bootstrap(t, ps, 60, rows, arkit_aperture(), o);
  const auto b = coart::bootstrap(t, ps, 60, rows, arkit_aperture(), o);
  o.seed = 43;
  const auto c = coart::bootstrap(t, ps, 60, rows, arkit_aperture(), o);
  for (std::size_t k = 0; k < coart::metric_count; ++k) {
    const auto metric = static_cast<Metric>(k);
    CAPTURE(coart::metric_name(metric));
    CHECK(a.at(1, metric).lo == b.at(1, metric).lo);
    CHECK(a.at(1, metric).hi == b.at(1, metric).hi);
    CHECK(a.diff(0, 1, metric).lo == b.diff(0, 1, metric).lo);
  }
  CHECK(a.at(0, Metric::rmse).lo != c.at(0, Metric::rmse).lo);
  CHECK(a.at(0, Metric::rmse).estimate == c.at(0, Metric::rmse).estimate);
}

TEST_CASE("no bilabial rows: the closure metrics are NaN, the others defined") {
  const Eigen::MatrixXd t = arkit_track(300, 4, 60);
  const auto b = coart::bootstrap(t, {noisy(t, 0.05, 1)}, 60, {}, arkit_aperture());
  CHECK(std::isnan(b.at(0, Metric::closure_hit_rate).estimate));
  CHECK(std::isnan(b.at(0, Metric::closure_hit_rate).lo));
  CHECK(b.at(0, Metric::closure_hit_rate).valid == 0);
  CHECK(std::isnan(b.at(0, Metric::aperture_error).hi));
  CHECK(b.at(0, Metric::rmse).valid == 2000);
}

TEST_CASE("bootstrap rejects bad input") {
  const Eigen::MatrixXd t = arkit_track(200, 3, 60);
  const auto ap = arkit_aperture();
  CHECK_THROWS_AS(coart::bootstrap(t, {t, t.leftCols(2)}, 60, {}, ap), coart::DimensionError);
  CHECK_THROWS_AS(coart::bootstrap(t, {t.topRows(150)}, 60, {}, ap), coart::DimensionError);
  CHECK_THROWS_AS(coart::bootstrap(t, {}, 60, {}, ap), coart::OptionError);
  CHECK_THROWS_AS(coart::bootstrap(t, {t}, 60, {200}, ap), coart::DimensionError);
  coart::BootstrapOptions o;
  o.block_seconds = 0;
  CHECK_THROWS_AS(coart::bootstrap(t, {t}, 60, {}, ap, o), coart::OptionError);
  o.block_seconds = -1;
  CHECK_THROWS_AS(coart::bootstrap(t, {t}, 60, {}, ap, o), coart::OptionError);
  o.block_seconds = 2;  // 120 frames: 200 hold 1 whole block
  CHECK_THROWS_AS(coart::bootstrap(t, {t}, 60, {}, ap, o), coart::OptionError);
  o.block_seconds = 200.0 / 120;  // 100 frames: 2 blocks
  CHECK_NOTHROW(coart::bootstrap(t, {t}, 60, {}, ap, o));
  o.block_seconds = 1;
  o.resamples = 0;
  CHECK_THROWS_AS(coart::bootstrap(t, {t}, 60, {}, ap, o), coart::OptionError);
  o.resamples = 10;
  o.level = 1;
  CHECK_THROWS_AS(coart::bootstrap(t, {t}, 60, {}, ap, o), coart::OptionError);
  CHECK_THROWS_AS(coart::bootstrap(t, {t}, 0, {}, ap), coart::OptionError);
}

TEST_CASE("2000 resamples of 650 x 28 frames and 4 methods: the worst method is reliably worse") {
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(650, 28, 60, &rows);
  const std::vector<Eigen::MatrixXd> ps = {noisy(t, 0.02, 1), noisy(t, 0.03, 2), noisy(t, 0.04, 3),
                                           noisy(t, 0.05, 4)};
  const auto b = coart::bootstrap(t, ps, 60, rows, arkit_aperture());
  CHECK(b.methods() == 4);
  CHECK(b.diff(0, 3, Metric::rmse).hi < 0);
}

TEST_CASE("bootstrap by segments: whole recordings resampled, their count kept") {
  // 12 recordings of 90 frames; method 0 errs by 0.05 in every frame, method 1 by 0.02 in the
  // first six recordings and 0.08 in the last six
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(12 * 90, 4, 60, &rows);
  Eigen::MatrixXd a = t.array() + 0.05, b = t;
  b.topRows(6 * 90).array() += 0.02;
  b.bottomRows(6 * 90).array() += 0.08;
  coart::BootstrapOptions o;
  for (Eigen::Index s = 0; s < 12; ++s) o.segments.push_back(90 * s);
  const auto r = coart::bootstrap(t, {a, b}, 60, rows, arkit_aperture(), o);
  CHECK(r.blocks == 12);
  CHECK(r.block_frames == 0);
  // every recording of method 0 is alike: any resample has its RMSE
  CHECK(r.at(0, Metric::rmse).lo == doctest::Approx(0.05));
  CHECK(r.at(0, Metric::rmse).hi == doctest::Approx(0.05));
  // method 1: RMSE sqrt((0.02^2 + 0.08^2) / 2) = 0.0583, its interval from the mix of
  // recordings drawn (all easy: 0.02, all hard: 0.08)
  const auto& m1 = r.at(1, Metric::rmse);
  CHECK(m1.estimate == doctest::Approx(std::sqrt((0.02 * 0.02 + 0.08 * 0.08) / 2)));
  CHECK(m1.lo > 0.02);
  CHECK(m1.lo < 0.05);
  CHECK(m1.hi > 0.065);
  CHECK(m1.hi < 0.08);
  // the difference covers 0 (method 1 wins half the recordings, loses the other half)
  CHECK(r.diff(1, 0, Metric::rmse).lo < 0);
  CHECK(r.diff(1, 0, Metric::rmse).hi > 0);
  o.segments = {0, 500, 400};
  CHECK_THROWS_AS(coart::bootstrap(t, {a, b}, 60, rows, arkit_aperture(), o), coart::OptionError);
  o.segments = {0};
  CHECK_THROWS_AS(coart::bootstrap(t, {a, b}, 60, rows, arkit_aperture(), o), coart::OptionError);
}
