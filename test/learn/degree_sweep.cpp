#include <coart/io/beat_json.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/learn/degree_sweep.hpp>

#include "../io/malformed.hpp"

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
