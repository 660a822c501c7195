#include <coart/eval/channel_metrics.hpp>

#include "../synthetic_tracks.hpp"

#include <doctest/doctest.h>

#include <numbers>
#include <random>

namespace {

using coart::test::arkit_aperture;
using coart::test::arkit_track;

}  // namespace

TEST_CASE("the truth itself: rmse 0, corr 1, range ratio 1, jerk ratio 1, every closure hit") {
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(300, 6, 60, &rows);
  const auto m = coart::compute_metrics(t, t, 60, rows, arkit_aperture());
  CHECK(m.frames == 300);
  CHECK(m.per_channel.size() == 6);
  CHECK(m.constant_channels == 0);
  CHECK(m.overall.rmse == 0);
  CHECK(m.overall.corr == doctest::Approx(1).epsilon(1e-12));
  CHECK(m.overall.range_ratio == doctest::Approx(1).epsilon(1e-12));
  CHECK(m.overall.jerk_ratio == doctest::Approx(1).epsilon(1e-12));
  CHECK(m.overall.jerk > 0);
  CHECK(m.overall.jerk == m.overall.jerk_truth);
  for (const auto& c : m.per_channel) {
    CHECK(c.rmse == 0);
    CHECK(c.corr == doctest::Approx(1).epsilon(1e-12));
    CHECK(c.range_ratio == doctest::Approx(1).epsilon(1e-12));
    CHECK(c.jerk_ratio == doctest::Approx(1).epsilon(1e-12));
  }
  CHECK(m.closure.rows == rows.size());
  CHECK(m.closure.hits == rows.size());
  CHECK(m.closure.hit_rate == 1);
  CHECK(m.closure.truth_closed == rows.size());  // the rows are the capture's closures
  CHECK(m.closure.aperture_rmse == 0);
  CHECK(m.closure.level >= 0);
  CHECK(m.closure.level < 0.05);
}

TEST_CASE("a prediction with half the spread: range ratio 0.5, corr 1, jerk ratio 0.25") {
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(240, 5, 60, &rows);
  const Eigen::RowVectorXd mean = t.colwise().mean();
  const Eigen::MatrixXd p = (0.5 * (t.rowwise() - mean)).rowwise() + mean;
  const auto m = coart::compute_metrics(p, t, 60, rows, arkit_aperture());
  CHECK(m.overall.range_ratio == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(m.overall.corr == doctest::Approx(1).epsilon(1e-12));
  CHECK(m.overall.jerk_ratio == doctest::Approx(0.25).epsilon(1e-12));
  for (Eigen::Index c = 0; c < 5; ++c) {
    const auto& pc = m.per_channel[static_cast<std::size_t>(c)];
    CHECK(pc.range_ratio == doctest::Approx(0.5).epsilon(1e-12));
    // rmse = 0.5 * std(t)
    const double sd = std::sqrt((t.col(c).array() - mean[c]).square().mean());
    CHECK(pc.rmse == doctest::Approx(0.5 * sd).epsilon(1e-12));
  }
  // half-way closures: the aperture is half the truth's plus half its mean, above the level
  CHECK(m.closure.hit_rate < 0.2);
}

TEST_CASE("a constant (mean) prediction: corr 0, range ratio 0, no jerk, closures missed") {
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(300, 4, 60, &rows);
  const Eigen::MatrixXd p = t.colwise().mean().replicate(t.rows(), 1);
  const auto m = coart::compute_metrics(p, t, 60, rows, arkit_aperture());
  CHECK(m.overall.corr == doctest::Approx(0).epsilon(1e-9));
  CHECK(m.overall.range_ratio == doctest::Approx(0).scale(1).epsilon(1e-9));
  CHECK(m.overall.jerk == doctest::Approx(0).scale(1).epsilon(1e-9));
  CHECK(m.overall.jerk_ratio == doctest::Approx(0).scale(1).epsilon(1e-9));
  CHECK(m.closure.hits == 0);
  CHECK(m.closure.hit_rate == 0);
  // the mean aperture is 0.2, the truth's 0 at the rows
  CHECK(m.closure.aperture_rmse == doctest::Approx(0.2).epsilon(1e-3));
}

TEST_CASE("jerk: the third difference times fps^3, of x = t^3 is 6 (mean square 36)") {
  const double fps = 4;  // a power of two: every step is exact
  Eigen::MatrixXd t(20, 2), p(20, 2);
  for (Eigen::Index f = 0; f < 20; ++f) {
    const double s = static_cast<double>(f) / fps;
    t(f, 0) = s * s * s;
    t(f, 1) = 2 * s * s * s - s * s + 3;  // 2 t^3 + lower orders: j = 12
    p(f, 0) = s * s;                      // no jerk
    p(f, 1) = t(f, 1);
  }
  const auto m = coart::compute_metrics(p, t, fps, {}, arkit_aperture());
  CHECK(m.per_channel[0].jerk_truth == 36);
  CHECK(m.per_channel[1].jerk_truth == 144);
  CHECK(m.per_channel[0].jerk == 0);
  CHECK(m.per_channel[0].jerk_ratio == 0);
  CHECK(m.per_channel[1].jerk_ratio == 1);
  CHECK(m.overall.jerk_truth == (36 + 144) / 2.0);
  CHECK(m.overall.jerk == 144 / 2.0);
  CHECK(m.overall.jerk_ratio == doctest::Approx(144.0 / 180));
  // fewer than 4 frames: no jerk window
  const auto short3 = coart::compute_metrics(p.topRows(3), t.topRows(3), fps, {}, arkit_aperture());
  CHECK(short3.overall.jerk_truth == 0);
  CHECK(std::isnan(short3.overall.jerk_ratio));
  // no rows: no hit rate, aperture error 0 as in Scores
  CHECK(std::isnan(m.closure.hit_rate));
  CHECK(m.closure.rows == 0);
  CHECK(m.closure.aperture_rmse == 0);
}

TEST_CASE("a channel with constant truth has no correlation or range ratio and is left out") {
  Eigen::MatrixXd t = arkit_track(120, 4, 60);
  t.col(3).setConstant(0.7);
  Eigen::MatrixXd p = t;
  p.col(3) = t.col(2);  // anything
  const auto m = coart::compute_metrics(p, t, 60, {}, arkit_aperture(), {},
                                        {"jawOpen", "mouthClose", "a", "b"});
  CHECK(m.constant_channels == 1);
  CHECK(std::isnan(m.per_channel[3].corr));
  CHECK(std::isnan(m.per_channel[3].range_ratio));
  CHECK(m.overall.corr == doctest::Approx(1).epsilon(1e-12));
  CHECK(m.overall.range_ratio == doctest::Approx(1).epsilon(1e-12));
  CHECK(m.per_channel[3].rmse > 0);
  CHECK(m.channels[3] == "b");
  // every channel constant: corr 0 (as score()), range ratio NaN
  const Eigen::MatrixXd flat = Eigen::MatrixXd::Constant(10, 2, 0.3);
  const auto f = coart::compute_metrics(flat, flat, 60, {}, arkit_aperture());
  CHECK(f.constant_channels == 2);
  CHECK(f.overall.corr == 0);
  CHECK(std::isnan(f.overall.range_ratio));
}

TEST_CASE("scores() gives exactly what score() gives over the same frames") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, 0.1);
  std::vector<Eigen::Index> rows;
  const Eigen::MatrixXd t = arkit_track(200, 7, 60, &rows);
  Eigen::MatrixXd p = t;
  for (Eigen::Index i = 0; i < p.size(); ++i) p.data()[i] += g(rng);
  p.col(4).setConstant(0.1);  // a constant prediction channel
  const auto a = coart::compute_metrics(p, t, 60, rows, arkit_aperture()).scores();
  const auto b = coart::score(p, t, 0, t.rows() - 1, rows, arkit_aperture());
  CHECK(a.rmse == b.rmse);
  CHECK(a.corr == doctest::Approx(b.corr).epsilon(1e-14));
  CHECK(a.bilabial == b.bilabial);
  CHECK(a.frames == b.frames);
  CHECK(a.bilabials == b.bilabials);
}

TEST_CASE("closure level: the truth aperture's quantile; tolerance widens a hit") {
  // aperture 0, 1, ..., 100 over 101 frames: the 10th percentile is 10
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(101, 2);
  for (Eigen::Index f = 0; f < 101; ++f) t(f, 0) = static_cast<double>(100 - f);
  const std::vector<Eigen::Index> rows = {100, 95, 90, 50};  // truth apertures 0, 5, 10, 50
  Eigen::MatrixXd p = t;
  p.col(0).setConstant(10.5);  // closes to 10.5 everywhere
  const auto m = coart::compute_metrics(p, t, 60, rows, arkit_aperture());
  CHECK(m.closure.level == doctest::Approx(10));
  CHECK(m.closure.truth_closed == 3);
  CHECK(m.closure.hits == 1);  // only at the open row (50), where the truth is wider
  coart::MetricOptions o;
  o.closure_tolerance = 0.5;
  CHECK(coart::compute_metrics(p, t, 60, rows, arkit_aperture(), o).closure.hits == 4);
  o.closure_tolerance = 0;
  o.closure_quantile = 0.2;  // level 20
  CHECK(coart::compute_metrics(p, t, 60, rows, arkit_aperture(), o).closure.level ==
        doctest::Approx(20));
  CHECK(coart::compute_metrics(p, t, 60, rows, arkit_aperture(), o).closure.hits == 4);
}

TEST_CASE("lip-marker distance: the truth scores every closure, the mean face none") {
  // ul.x ul.y ll.x ll.y: the lower lip drops by 1 + cos (closed: 4 mm apart, the lips' thickness)
  const double pi = std::numbers::pi;
  Eigen::MatrixXd t(240, 4);
  std::vector<Eigen::Index> rows;
  for (Eigen::Index f = 0; f < 240; ++f) {
    const double s = static_cast<double>(f) / 60;
    t.row(f) << 0.1 * std::sin(s), 10, 0.1 * std::sin(s), 6 - 5 * (1 - std::cos(2 * pi * 2 * s));
    if (f % 30 == 0) rows.push_back(f);
  }
  const auto ap = coart::Aperture::for_channels({"ul.x", "ul.y", "ll.x", "ll.y"});
  REQUIRE(ap.kind == coart::Aperture::distance);
  const auto self = coart::compute_metrics(t, t, 60, rows, ap);
  CHECK(self.closure.hit_rate == 1);
  CHECK(self.closure.truth_closed == rows.size());
  CHECK(self.closure.level > 4);
  CHECK(self.closure.level < 5);
  const Eigen::MatrixXd mean = t.colwise().mean().replicate(t.rows(), 1);
  CHECK(coart::compute_metrics(mean, t, 60, rows, ap).closure.hit_rate == 0);
}

TEST_CASE("compute_metrics rejects bad input") {
  const Eigen::MatrixXd t = arkit_track(50, 3, 60);
  const auto ap = arkit_aperture();
  CHECK_THROWS_AS(coart::compute_metrics(t.leftCols(2), t, 60, {}, ap), coart::DimensionError);
  CHECK_THROWS_AS(coart::compute_metrics(t.topRows(40), t, 60, {}, ap), coart::DimensionError);
  CHECK_THROWS_AS(coart::compute_metrics(t.topRows(0), t.topRows(0), 60, {}, ap),
                  coart::DimensionError);
  CHECK_THROWS_AS(coart::compute_metrics(t, t, 60, {50}, ap), coart::DimensionError);
  CHECK_THROWS_AS(coart::compute_metrics(t, t, 60, {-1}, ap), coart::DimensionError);
  CHECK_THROWS_AS(coart::compute_metrics(t, t, 60, {}, ap, {}, {"a"}), coart::DimensionError);
  CHECK_THROWS_AS(coart::compute_metrics(t, t, 0, {}, ap), coart::OptionError);
  coart::MetricOptions o;
  o.closure_quantile = 1.5;
  CHECK_THROWS_AS(coart::compute_metrics(t, t, 60, {}, ap, o), coart::OptionError);
  o.closure_quantile = 0.1;
  o.closure_tolerance = -1;
  CHECK_THROWS_AS(coart::compute_metrics(t, t, 60, {}, ap, o), coart::OptionError);
  Eigen::MatrixXd bad = t;
  bad(3, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(coart::compute_metrics(bad, t, 60, {}, ap), coart::NumericError);
}
