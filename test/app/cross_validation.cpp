#include <coart/app/cross_validation.hpp>

#include "../learn/synthetic.hpp"

#include <doctest/doctest.h>

#include <cmath>

namespace {
using coart_test::phone;

// A take of `n` phones of 1 s each from `start`, its motion one channel at 10 fps.
coart::TakeInput take(double start, int n, const std::string& name) {
  coart::TakeInput t;
  t.phones.source = name + ".lab";
  for (int i = 0; i < n; ++i)
    t.phones.phones.push_back(
        phone(static_cast<coart::PhoneId>(1 + i % 3), start + i, start + i + 1));
  t.motion.channels = {"jawOpen"};
  t.motion.rate = 10;
  t.motion.source = name + ".csv";
  const int frames = static_cast<int>((start + n) * 10) + 1;
  t.motion.values = Eigen::MatrixXd::Zero(frames, 1);
  for (int f = 0; f < frames; ++f) t.motion.times.push_back(f / 10.0);
  return t;
}
}  // namespace

TEST_CASE("phone_spans: the phones inside each take's range; a take with none is refused") {
  std::vector<coart::TakeInput> takes = {take(0, 4, "a"), take(2, 6, "b")};
  takes[1].range_start = 3;
  takes[1].range_end = 6.5;
  const auto span = coart::phone_spans(takes);
  REQUIRE(span.size() == 2);
  CHECK(span[0] == std::pair(0.0, 4.0));
  CHECK(span[1] == std::pair(3.0, 6.0));  // the phone 6-7 s ends outside the range
  takes[1].range_start = 3.2;
  takes[1].range_end = 3.8;
  CHECK_THROWS_WITH_AS(coart::phone_spans(takes),
                       doctest::Contains("b.lab: no phones inside the range"), coart::OptionError);
}

TEST_CASE("time blocks: fold f holds out the f-th of k equal blocks of every take") {
  const std::vector<coart::TakeInput> takes = {take(0, 6, "a"), take(0, 3, "b")};
  const auto span = coart::phone_spans(takes);
  const auto middle = coart::cross_validation_fold(takes, span, 1, 3, false);
  REQUIRE(middle.tests.size() == 2);  // one block of each take
  REQUIRE(middle.where.size() == 2);
  CHECK(middle.where[0].fold == 1);
  CHECK(middle.where[0].takes == std::vector<std::size_t>{0});
  CHECK(middle.where[0].start == doctest::Approx(2));
  CHECK(middle.where[0].end == doctest::Approx(4));
  CHECK(middle.where[1].takes == std::vector<std::size_t>{1});
  CHECK(middle.where[1].start == doctest::Approx(1));
  CHECK(middle.where[1].end == doctest::Approx(2));
  CHECK(middle.tests[0][0].range_start == doctest::Approx(2));
  CHECK(middle.tests[0][0].range_end == doctest::Approx(4));
  // a middle block leaves two training parts of each take, before and after it
  REQUIRE(middle.train.size() == 4);
  CHECK(middle.train[0].range_end == doctest::Approx(2));
  CHECK(middle.train[1].range_start == doctest::Approx(4));
  CHECK(middle.train[1].range_end == doctest::Approx(6));
  // the first block: one training part a take, after it
  const auto first = coart::cross_validation_fold(takes, span, 0, 3, false);
  REQUIRE(first.train.size() == 2);
  CHECK(first.train[0].range_start == doctest::Approx(2));
  CHECK(std::isnan(first.where[0].start) == false);
}

TEST_CASE("by take: take i in fold i % k, held out whole as one set") {
  std::vector<coart::TakeInput> takes;
  for (int i = 0; i < 5; ++i) takes.push_back(take(0, 2 + i, "t" + std::to_string(i)));
  const auto span = coart::phone_spans(takes);
  coart::CrossValidateOptions o;
  o.by_take = true;
  o.folds = 2;
  CHECK(coart::cross_validation_fold_count(takes, o) == 2);
  o.folds = 10;
  CHECK(coart::cross_validation_fold_count(takes, o) == 5);  // at most one a take
  const auto f = coart::cross_validation_fold(takes, span, 1, 2, true);
  REQUIRE(f.tests.size() == 1);
  CHECK(f.where[0].takes == std::vector<std::size_t>{1, 3});
  CHECK(std::isnan(f.where[0].start));
  REQUIRE(f.tests[0].size() == 2);
  CHECK(f.tests[0][1].phones.source == "t3.lab");
  CHECK(f.tests[0][1].range_end == doctest::Approx(5));  // its phones' span, 0-5 s
  REQUIRE(f.train.size() == 3);
  CHECK(f.train[2].phones.source == "t4.lab");
  coart::CrossValidateOptions blocks;
  blocks.folds = 7;
  CHECK(coart::cross_validation_fold_count(takes, blocks) == 7);
}

TEST_CASE("pooling: frame-weighted mean squared error and correlation, methods sorted") {
  coart::CrossValidation cv;
  auto block = [](std::size_t frames, double rmse_a, double corr_a) {
    coart::HeldOutScores b;
    b.frames = frames;
    coart::Scores s;
    s.rmse = rmse_a;
    s.corr = corr_a;
    b.methods.push_back({"zeta", s});
    b.methods.push_back({"alpha", s});
    return b;
  };
  cv.blocks = {block(100, 1.0, 0.5), block(300, 3.0, 0.9)};
  coart::detail::pool_scores(cv);
  REQUIRE(cv.pooled.size() == 2);
  CHECK(cv.pooled[0].method == "alpha");
  CHECK(cv.pooled[1].method == "zeta");
  // sqrt((1 * 100 + 9 * 300) / 400)
  CHECK(cv.pooled[0].rmse == doctest::Approx(std::sqrt(2800.0 / 400)));
  CHECK(cv.pooled[0].corr == doctest::Approx((0.5 * 100 + 0.9 * 300) / 400));
  CHECK(cv.pooled[0].frames == 400);
  CHECK(cv.method("zeta") == &cv.pooled[1]);
  CHECK(cv.method("none") == nullptr);
  CHECK(cv.blocks[0].method("alpha")->rmse == 1.0);
  CHECK(cv.blocks[0].method("none") == nullptr);
}
