#include <coart/app/cross_validation_json.hpp>

#include <doctest/doctest.h>

namespace {
coart::HeldOutScores held_out(int fold, std::vector<std::size_t> takes, double start, double end) {
  coart::HeldOutScores b;
  b.fold = fold;
  b.lag = 0.04;
  b.frames = 250;
  b.takes = std::move(takes);
  b.start = start;
  b.end = end;
  coart::Scores s;
  s.rmse = 0.25;
  s.corr = 0.5;
  b.methods.push_back({"linear", s});
  return b;
}
}  // namespace

TEST_CASE("a time block: its take and span; the pooled means with their frames and labels") {
  coart::CrossValidation cv;
  cv.folds = 2;
  cv.blocks = {held_out(0, {0}, 0.5, 12.5), held_out(1, {0}, 12.5, 24.5)};
  cv.pooled = {{"linear", 0.25, 0.5, 500}};
  cv.frames = 500;
  const nlohmann::json j = coart::cross_validation_json(cv, false);
  CHECK(j["by_take"] == false);
  REQUIRE(j["folds"].size() == 2);
  const auto& row = j["folds"][1];
  CHECK(row["fold"] == 1);
  CHECK(row["lag"] == 0.04);
  CHECK(row["frames"] == 250.0);
  CHECK(row["take"] == 0);
  CHECK(row["start"] == 12.5);
  CHECK(row["end"] == 24.5);
  CHECK_FALSE(row.contains("takes"));
  CHECK(row["methods"]["linear"]["rmse"] == 0.25);
  CHECK(row["methods"]["linear"]["corr"] == 0.5);
  const auto& mean = j["mean"]["linear"];
  CHECK(mean["frames"] == 500.0);
  CHECK(mean["label"] == coart::method_label("linear"));
  CHECK(mean["rmse"] == 0.25);
}

TEST_CASE("whole takes: each fold lists its takes, no time block") {
  coart::CrossValidation cv;
  cv.folds = 1;
  cv.blocks = {held_out(0, {1, 3}, NAN, NAN)};
  const nlohmann::json j = coart::cross_validation_json(cv, true);
  CHECK(j["by_take"] == true);
  const auto& row = j["folds"][0];
  CHECK(row["takes"] == nlohmann::json({1, 3}));
  CHECK_FALSE(row.contains("start"));
  CHECK_FALSE(row.contains("take"));
  CHECK(j["mean"].empty());
}
