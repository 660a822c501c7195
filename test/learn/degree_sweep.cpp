#include <coart/io/beat_json.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/learn/degree_sweep.hpp>

#include "../io/malformed.hpp"
#include "synthetic.hpp"

#include <doctest/doctest.h>

TEST_CASE("C(D) on the bundled BEAT take: D = 1..8, non-increasing") {
  const std::string b = coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head");
  const auto ds = coart::build_dataset(
      {{coart::read_beat_json(b + ".json"), coart::read_textgrid(b + ".TextGrid")}});
  const auto rows = coart::degree_sweep<3>(ds.utterances(0.15));
  REQUIRE(rows.size() == 8);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CAPTURE(rows[i].degree);
    CHECK(rows[i].degree == static_cast<int>(i) + 1);
    CHECK(rows[i].diphones == rows[0].diphones);
    if (i > 0) CHECK(rows[i].total_error <= rows[i - 1].total_error * (1 + 1e-9));
    MESSAGE("C(" << rows[i].degree << ") = " << rows[i].total_error);
  }
  CHECK(rows[7].total_error < rows[0].total_error);
}

TEST_CASE(
    "C(D) on synthetic quadratic curves: 0 from D = 2, the runtime order as the compile-time") {
  // noise-free motion made by diphone curves of degree 2 (synthetic.hpp): a line cannot fit them,
  // every degree from 2 does, exactly
  const auto s = coart_test::make_synthetic(5, 300, 4, 0.0, 7);
  const std::vector<coart::Utterance> us{s.utterance};
  const auto rows = coart::degree_sweep<coart::ModelTypes<1, 3, 2, 2>>(us, 2, 1, 3);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].degree == 1);
  CHECK(rows[0].total_error > 1e-3);
  CHECK(rows[1].total_error < 1e-9);
  CHECK(rows[2].total_error < 1e-9);
  CHECK(rows[0].triphones == 0);  // order 2
  CHECK(rows[0].bytes == 0);      // no hook
  const auto same = coart::degree_sweep<2>(us, {}, 1, 3);
  REQUIRE(same.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(same[i].degree == rows[i].degree);
    CHECK(same[i].total_error == rows[i].total_error);
    CHECK(same[i].mean_point_error == rows[i].mean_point_error);
    CHECK(same[i].diphones == rows[i].diphones);
  }
  // one row, with the caller's measurement of its model
  using M = coart::Model<coart::Degree<2>, coart::MaxOrder<2>>;
  const coart::SweepRow row = coart::sweep_row<M>(
      us, {}, [](coart::SweepRow& r, const M& m) { r.bytes = m.table<2>().size() * 1000; });
  CHECK(row.degree == 2);
  CHECK(row.total_error == rows[1].total_error);
  CHECK(row.bytes == row.diphones * 1000);
  CHECK(row.diphones > 10);
  CHECK_THROWS_WITH_AS((coart::degree_sweep<coart::ModelTypes<1, 3, 2, 2>>(us, 2, 1, 4)),
                       "coart: the degree must be 1..3, not 4", coart::OptionError);
  CHECK_THROWS_WITH_AS((coart::degree_sweep<coart::ModelTypes<1, 3, 2, 2>>(us, 3, 1, 2)),
                       "coart: the order must be 2..2, not 3", coart::OptionError);
  CHECK_THROWS_AS((coart::degree_sweep<coart::ModelTypes<1, 3, 2, 2>>(us, 2, 3, 1)),
                  coart::OptionError);
}
