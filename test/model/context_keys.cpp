#include <coart/model/context_keys.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

TEST_CASE("context keys: a sample's offset sums its left, right and triphone contexts") {
  using K = coart::ContextKeys::Key;
  constexpr auto any = coart::ContextKeys::any;
  coart::ContextKeys ck;
  ck.keys = {K{0, 2, any}, K{1, 2, 3}, K{1, 2, any}, K{any, 2, 3}};
  std::sort(ck.keys.begin(), ck.keys.end());
  ck.offsets.resize(4, 2);
  ck.counts = {1, 1, 1, 1};
  for (std::size_t i = 0; i < 4; ++i) {
    const K& k = ck.keys[i];
    const double v = k == K{0, 2, any} ? 10 : k == K{1, 2, any} ? 1 : k == K{any, 2, 3} ? 2 : 4;
    ck.offsets.row(static_cast<Eigen::Index>(i)) << v, -v;
  }
  ck.validate(4, 2);
  // 1 2 3: left (1, 2) + right (2, 3) + triphone = 7; 0 2 (end): left (0, 2) = 10; phone 3: 0
  const Eigen::MatrixXd o = ck.sample_offsets({1, 2, 3, 0, 2});
  CHECK(o(0, 0) == 0);
  CHECK(o(1, 0) == 7);
  CHECK(o(1, 1) == -7);
  CHECK(o(2, 0) == 0);
  CHECK(o(4, 0) == 10);  // after 0, before the end (silence 0): (0, 2, any) only
  CHECK(ck.find(K{3, 2, 1}) == -1);
  // a table out of order, a phone beyond the set, a NaN: refused
  auto bad = ck;
  std::swap(bad.keys[0], bad.keys[1]);
  CHECK_THROWS_AS(bad.validate(4, 2), coart::DimensionError);
  CHECK_THROWS_AS(ck.validate(3, 2), coart::DimensionError);
  bad = ck;
  bad.offsets(0, 0) = std::nan("");
  CHECK_THROWS_AS(bad.validate(4, 2), coart::DimensionError);
  CHECK_THROWS_AS(ck.validate(4, 3), coart::DimensionError);
}
