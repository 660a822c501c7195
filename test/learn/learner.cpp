#include <coart/learn/learner.hpp>

#include "synthetic.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <doctest/doctest.h>

TEST_CASE("noise-free synthetic data: learning recovers the diphone curves to 1e-6") {
  const auto s = coart_test::make_synthetic(6, 400, 6, 0.0, 11);
  const auto m = coart::learn<coart::Model<coart::Degree<3>, coart::MaxOrder<2>>>({s.utterance});
  CHECK(m.table<2>().size() == s.a.size());
  double worst = 0;
  for (const auto& [key, a] : s.a) {
    const auto* e = m.table<2>().find(key);
    REQUIRE(e != nullptr);
    worst = std::max(worst, (e->curves[0].coeffs() - coart_test::Synthetic::starting(a).coeffs())
                                .cwiseAbs()
                                .maxCoeff());
    worst = std::max(
        worst,
        (e->curves[1].coeffs() - coart_test::Synthetic::ending(a).coeffs()).cwiseAbs().maxCoeff());
    CHECK(e->error < 1e-20);
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("noisy synthetic data: curve errors within the derived bound") {
  // Frames carry N(0, sigma^2) noise per dimension, samples too. NNLS weights then err by about
  // sigma_w = sigma * sqrt(lambda_max((A^T A)^-1)) per frame (A = the pair's two key shapes).
  // The least-squares curve over m points with D + 1 = 4 coefficients averages the per-frame part
  // to sigma_w^2 (D + 1) / m; the sample noise is shared by all frames of an occurrence and
  // averages only over the `count` occurrences: about 2 sigma_w^2 / count (two samples).
  // Bound checked: RMS over t of |F - F_true| <= 4 sigma_w sqrt((D + 1) / m + 2 / count).
  const double sigma = 0.01;
  const auto s = coart_test::make_synthetic(5, 600, 6, sigma, 3);
  const auto m = coart::learn<coart::Model<coart::Degree<3>, coart::MaxOrder<2>>>({s.utterance});
  int checked = 0;
  for (const auto& [key, a] : s.a) {
    const auto* e = m.table<2>().find(key);
    REQUIRE(e != nullptr);
    Eigen::Matrix<double, Eigen::Dynamic, 2> ab(s.keys.cols(), 2);
    ab.col(0) = s.keys.row(key[0]).transpose();
    ab.col(1) = s.keys.row(key[1]).transpose();
    const Eigen::Matrix2d inv = (ab.transpose() * ab).inverse();
    const double sigma_w = sigma * std::sqrt(inv.eigenvalues().real().maxCoeff());
    double se = 0;
    for (int i = 0; i <= 100; ++i) {
      const double t = i / 100.0;
      se += std::pow(e->curves[1](t) - coart_test::Synthetic::ending(a)(t), 2) / 101;
    }
    const double bound = 4 * sigma_w * std::sqrt(4.0 / e->points + 2.0 / e->count);
    CAPTURE(e->points);
    CAPTURE(e->count);
    CHECK(std::sqrt(se) <= bound);
    ++checked;
  }
  CHECK(checked >= 15);
}

TEST_CASE("orders 2..4 compile and run; class tables and pooled curves are filled") {
  const auto s = coart_test::make_synthetic(6, 300, 6, 0.0, 5);
  const auto m = coart::learn<coart::Model<coart::MaxOrder<4>, coart::Degree<2>>>({s.utterance});
  CHECK(m.table<2>().size() > 0);
  CHECK(m.table<3>().size() > 0);
  CHECK(m.table<4>().size() > 0);
  CHECK(m.class_table<3>().size() > 0);
  CHECK(m.class_table<3>().size() <= m.table<3>().size());
  CHECK(m.pooled<4>().points > 0);
  // the pooled diphone curve of these data is a decay for the starting phone
  CHECK(m.pooled<2>().curves[0](0.05) > m.pooled<2>().curves[0](0.95));
  CHECK(m.counts() ==
        std::vector<std::size_t>{m.table<2>().size(), m.table<3>().size(), m.table<4>().size()});
  static_assert(decltype(m)::degree == 2 && decltype(m)::max_order == 4);
}

TEST_CASE("shrinkage pulls rare n-grams toward their parents, and lambda = 0 is the paper") {
  const auto s = coart_test::make_synthetic(8, 120, 6, 0.02, 9);
  const auto plain = coart::learn<coart::DiphoneModel>({s.utterance});
  coart::LearnOptions o;
  o.shrink = 1e6;
  const auto shrunk = coart::learn<coart::DiphoneModel>({s.utterance}, o);
  int moved = 0;
  for (const auto& [k, e] : shrunk.table<2>()) {
    coart::NgramKey<2> ck{coart::VisemeMap::oculus15().of(k[0]),
                          coart::VisemeMap::oculus15().of(k[1])};
    const auto* parent = shrunk.class_table<2>().find(ck);
    REQUIRE(parent != nullptr);
    // with a huge lambda each curve equals its parent's
    CHECK((e.curves[1].coeffs() - parent->curves[1].coeffs()).cwiseAbs().maxCoeff() < 1e-3);
    if ((plain.table<2>().find(k)->curves[1].coeffs() - e.curves[1].coeffs()).norm() > 1e-3)
      ++moved;
  }
  CHECK(moved > 0);
  CHECK(coart::total_fitting_error(shrunk) >= coart::total_fitting_error(plain));
  o.shrink = -1;
  CHECK_THROWS_AS(coart::learn<coart::DiphoneModel>({s.utterance}, o), coart::OptionError);
}

TEST_CASE("phone samples are the middle frames") {
  const auto s = coart_test::make_synthetic(4, 20, 3, 0.0, 2);
  const auto samples = coart::phone_samples(s.utterance.times, s.utterance.phones);
  REQUIRE(samples.size() == 20);
  for (const auto& p : samples) {
    CHECK(p.time == doctest::Approx(s.utterance.phones.phones[p.phone].mid()));
    CHECK((s.utterance.coeffs.row(p.frame) - s.keys.row(p.id)).norm() < 1e-12);
  }
}
