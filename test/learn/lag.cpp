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
