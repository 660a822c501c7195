// model/midpoint_samples.hpp: the samples at phone midpoints + lag, with known answers.
#include <coart/model/midpoint_samples.hpp>

#include "../learn/synthetic.hpp"

#include <doctest/doctest.h>

namespace {
using coart_test::phone;
}  // namespace

TEST_CASE("midpoint_samples: midpoint + lag, inside the frames, filtered by keep") {
  coart::PhoneSequence s;
  s.phones = {phone(1, 0, 0.2), phone(2, 0.2, 0.4), phone(3, 0.4, 1.0)};
  const std::vector<double> times{0.0, 0.5};
  const auto m = coart::midpoint_samples(s, 0.15, times);
  // 0.25, 0.45, 0.85 (outside)
  REQUIRE(m.times.size() == 2);
  CHECK(m.times[0] == doctest::Approx(0.25));
  CHECK(m.phones == std::vector<coart::PhoneId>{1, 2});
  CHECK(m.durations[1] == doctest::Approx(0.2));
  CHECK(coart::midpoint_sample_time(s.phones[2], -0.1) == doctest::Approx(0.6));
  const auto kept =
      coart::midpoint_samples(s, 0.0, times, [](const coart::TimedPhone& p) { return p.id != 1; });
  CHECK(kept.phones == std::vector<coart::PhoneId>{2});
  CHECK(coart::midpoint_samples(s, 0.0, {}).times.empty());
}
