#include <coart/model/dominance.hpp>

#include <doctest/doctest.h>

#include <cmath>

namespace {
coart::DominanceSamples three() {
  coart::DominanceSamples s;
  s.mids = {0.0, 0.1, 0.2};
  s.durations = {0.1, 0.1, 0.05};
  s.classes = {0, 1, 0};
  s.vowel = {1, 0, 1};
  return s;
}
}  // namespace

TEST_CASE("dominance weights are the normalized Cohen-Massaro dominances") {
  coart::Dominance d;
  d.theta = {20, 40};
  d.alpha = {1, 2};
  const auto s = three();
  const std::vector<double> t = {0.05};
  const coart::BlendMatrix w = d.blend(s, t);
  REQUIRE(w.rows() == 1);
  const double d0 = std::exp(-20 * 0.05), d1 = 2 * std::exp(-40 * 0.05), d2 = std::exp(-20 * 0.15);
  const double sum = d0 + d1 + d2;
  REQUIRE(w.sample.size() == 3);
  CHECK(w.weight[0] == doctest::Approx(d0 / sum));
  CHECK(w.weight[1] == doctest::Approx(d1 / sum));
  CHECK(w.weight[2] == doctest::Approx(d2 / sum));
  CHECK(d.shared() == false);
  CHECK(coart::Dominance{}.shared());
}

TEST_CASE("target timing moves a sample inside its phone; undershoot scales short phones") {
  coart::Dominance d;
  d.timing = {0.9, 0.5};
  const auto s = three();
  CHECK(d.target(s, 0) == doctest::Approx(0.04));  // 0 + (0.9 - 0.5) * 0.1
  CHECK(d.target(s, 1) == doctest::Approx(0.1));
  d.undershoot = {0.5, 0.0};
  CHECK(d.gain(s, 2) == doctest::Approx(std::sqrt(0.5)));  // a 50 ms vowel, gamma 0.5
  CHECK(d.gain(s, 1) == doctest::Approx(1.0));
  const coart::BlendMatrix w = d.blend(s, std::vector<double>{0.2});
  double sum = 0;
  for (double x : w.weight) sum += x;
  CHECK(sum < 1.0);  // the short vowel reaches less of its key
}

TEST_CASE("far from every sample the nearest target is held; bad parameters are refused") {
  coart::Dominance d;
  d.window = 0.05;
  const auto s = three();
  const coart::BlendMatrix w = d.blend(s, std::vector<double>{5.0});
  REQUIRE(w.sample.size() == 1);
  CHECK(w.sample[0] == 2);
  CHECK(w.weight[0] == 1.0);
  CHECK_NOTHROW(d.validate(2, "test"));
  d.theta = {1, 2, 3};
  CHECK_THROWS_AS(d.validate(2, "test"), coart::OptionError);
  d.theta = {NAN};
  CHECK_THROWS_AS(d.validate(2, "test"), coart::OptionError);
  d.theta = {20};
  d.timing = {1.5};
  CHECK_THROWS_AS(d.validate(2, "test"), coart::OptionError);
}

TEST_CASE("dominance_samples: the one builder of the samples a dominance blend needs") {
  const std::vector<double> mids{0.1, 0.2}, durations{0.05, 0.15};
  const std::vector<coart::PhoneId> phones{2, 1};
  const std::vector<std::string> names{"sil", "OW", "M"};
  const std::vector<std::uint8_t> class_of{0, 3, 5};
  const coart::DominanceSamples s =
      coart::dominance_samples(mids, durations, phones, names, class_of);
  CHECK(s.size() == 2);
  CHECK(s.mids == mids);
  CHECK(s.durations == durations);
  CHECK(s.classes == std::vector<coart::VisemeId>{5, 3});
  CHECK(s.vowel == std::vector<std::uint8_t>{0, 1});
  CHECK(coart::dominance_samples(mids, durations, phones, names, {}).classes ==
        std::vector<coart::VisemeId>{0, 0});
  const std::vector<double> one{0.1};
  CHECK_THROWS_AS(coart::dominance_samples(mids, one, phones, names, class_of),
                  coart::DimensionError);
  const std::vector<coart::PhoneId> unknown{2, 3};
  CHECK_THROWS_AS(coart::dominance_samples(mids, durations, unknown, names, class_of),
                  coart::DimensionError);
}
