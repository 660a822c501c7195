#include <coart/io/beat_json.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/learn/lag.hpp>

#include "../io/malformed.hpp"

#include <doctest/doctest.h>

TEST_CASE("the bundled BEAT take: PCA to 97.5%, and the lag found is about 0.15 s") {
  const std::string b = coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head");
  const coart::TakeInput take{coart::read_beat_json(b + ".json"),
                              coart::read_textgrid(b + ".TextGrid")};
  const auto ds = coart::build_dataset({take});
  CHECK(ds.channels.size() == 28);  // jaw*, mouth*, cheekPuff
  CHECK(ds.pca.dims() == 9);        // 97.9% (DESIGN.md: K = 9)
  CHECK(ds.pca.covered() >= 0.975);
  const auto search = coart::estimate_lag<coart::TriphoneModel>(ds);
  CHECK(search.best >= 0.10);
  CHECK(search.best <= 0.20);
  MESSAGE("estimated lag " << search.best << " s");
}

TEST_CASE("ranges split a take into training and test parts") {
  const std::string b = coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head");
  coart::TakeInput take{coart::read_beat_json(b + ".json"), coart::read_textgrid(b + ".TextGrid")};
  take.range_end = 39.9;
  const auto ds = coart::build_dataset({take});
  REQUIRE(ds.pieces.size() == 1);
  CHECK(ds.pieces[0].phones.end() <= 39.9);
  CHECK(ds.pieces[0].times.back() <= 39.9 + 0.31);
}

TEST_CASE("estimate_lag: any model type, picked at compile time or at run time") {
  const std::string b = coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head");
  coart::TakeInput take{coart::read_beat_json(b + ".json"), coart::read_textgrid(b + ".TextGrid")};
  take.range_end = 39.9;
  const auto ds = coart::build_dataset({take});
  coart::LagOptions o;
  o.min = 0.05;
  o.max = 0.25;
  o.step = 0.05;
  o.learn.shrink = 5;
  const auto by_default = coart::estimate_lag(ds, o);  // LagSearchModel: cubic diphones
  const auto cubic = coart::estimate_lag<coart::Model<coart::Degree<3>, coart::MaxOrder<2>>>(ds, o);
  REQUIRE(by_default.lags.size() == 5);
  CHECK(by_default.scores == cubic.scores);
  CHECK(by_default.best == doctest::Approx(0.15));
  // the same search with the degree and order at run time
  using Parts = coart::ModelTypes<2, 3, 2, 3>;
  const auto runtime = coart::estimate_lag<Parts>(ds, 3, 2, o);
  CHECK(runtime.scores == cubic.scores);
  // another type: the criterion reads the pooled diphone curve, so triphones change nothing,
  // and a quadratic finds the same lag
  const auto with_triphones = coart::estimate_lag<Parts>(ds, 3, 3, o);
  for (std::size_t i = 0; i < cubic.scores.size(); ++i)
    CHECK(with_triphones.scores[i] == doctest::Approx(cubic.scores[i]).epsilon(1e-12));
  const auto quadratic = coart::estimate_lag<Parts>(ds, 2, 2, o);
  CHECK(quadratic.scores != cubic.scores);
  CHECK(quadratic.best == doctest::Approx(0.15));
  CHECK_THROWS_WITH_AS(coart::estimate_lag<Parts>(ds, 4, 2, o),
                       "coart: the degree must be 2..3, not 4", coart::OptionError);
}
