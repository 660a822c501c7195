#include <coart/synth/viterbi.hpp>

#include <doctest/doctest.h>

#include <cstring>
#include <functional>
#include <random>

namespace {
// every composition of the positions 0..n-1 into segments of span <= s_max
void brute(int n, int s_max, int at, std::vector<std::pair<int, int>>& cur,
           const std::function<void(const std::vector<std::pair<int, int>>&)>& f) {
  if (at == n - 1) {
    f(cur);
    return;
  }
  for (int s = 1; s <= s_max && at + s <= n - 1; ++s) {
    cur.emplace_back(at, at + s);
    brute(n, s_max, at + s, cur, f);
    cur.pop_back();
  }
}
}  // namespace

TEST_CASE("segment DP equals brute-force enumeration of all covers") {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> len(1, 9), span(1, 4);
  coart::SegmentDp dp;  // one workspace for every instance
  int mismatches = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = len(rng), s_max = span(rng);
    const bool with_transition = trial % 2 == 1;
    std::vector<double> edge(100), trans(1000);
    for (auto& e : edge) e = u(rng) < 0.15 ? INFINITY : u(rng);  // some edges missing
    for (auto& t : trans) t = u(rng);
    auto e = [&](int i, int j) { return edge[static_cast<std::size_t>(i * 10 + j)]; };
    auto t = [&](int i, int j, int k) {
      return trans[static_cast<std::size_t>(i * 100 + j * 10 + k)];
    };
    double best = INFINITY;
    std::vector<std::pair<int, int>> cur;
    brute(n, s_max, 0, cur, [&](const auto& cover) {
      double c = 0;
      for (std::size_t k = 0; k < cover.size(); ++k) {
        c += e(cover[k].first, cover[k].second);
        if (with_transition && k > 0) c += t(cover[k - 1].first, cover[k].first, cover[k].second);
      }
      best = std::min(best, c);
    });
    if (n <= 1) best = 0;
    const double got = with_transition ? dp.solve(n, s_max, e, t) : dp.solve(n, s_max, e);
    if (!(std::isinf(best) && std::isinf(got)) && std::abs(got - best) > 1e-12) ++mismatches;
    if (std::isfinite(got) && n > 1) {  // the returned segments are a cover with that cost
      double c = 0;
      int at = 0;
      for (std::size_t k = 0; k < dp.segments().size(); ++k) {
        const auto [i, j] = dp.segments()[k];
        CHECK(i == at);
        CHECK(j - i >= 1);
        CHECK(j - i <= s_max);
        at = j;
        c += e(i, j);
        if (with_transition && k > 0) c += t(dp.segments()[k - 1].first, i, j);
      }
      CHECK(at == n - 1);
      CHECK(c == doctest::Approx(got));
    }
  }
  CHECK(mismatches == 0);
}

TEST_CASE("segment DP without a transition cost: the same cover as with a zero one, ties too") {
  // the two ways of solving (one cost per position, one per position and span) must agree bit
  // for bit, also on which of equal-cost covers they pick: costs from a few values make ties
  std::mt19937 rng(21);
  std::uniform_int_distribution<int> len(0, 60), span(1, 9), pick(0, 5);
  const double values[] = {0.0, 0.25, 0.5, 1.0, 0.75, INFINITY};
  coart::SegmentDp by_position, by_segment;
  int with_cover = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = len(rng), s_max = span(rng);
    std::vector<double> edge(static_cast<std::size_t>(n) * 10);
    for (auto& e : edge) e = values[pick(rng)];
    auto e = [&](int i, int j) { return edge[static_cast<std::size_t>(j * 10 + (j - i))]; };
    const double a = by_position.solve(n, s_max, e);
    const double b = by_segment.solve(n, s_max, e, [](int, int, int) { return 0.0; });
    REQUIRE(std::memcmp(&a, &b, sizeof a) == 0);
    REQUIRE(by_position.segments() == by_segment.segments());
    with_cover += std::isfinite(a) && n > 1;
  }
  CHECK(with_cover > 1000);  // the comparison saw real covers, not only empty ones
}

TEST_CASE("online segment DP: the settled prefix is the offline cover's, and it settles early") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> len(2, 40), span(1, 4);
  coart::SegmentDp offline;
  std::size_t taken_early = 0, total = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = len(rng), s_max = span(rng);
    std::vector<double> edge(static_cast<std::size_t>(n) * 5);
    for (auto& e : edge) e = u(rng) < 0.2 ? INFINITY : u(rng);
    for (int j = 1; j < n; ++j)
      edge[static_cast<std::size_t>(j * 5 + 1)] = u(rng);  // span 1 always
    auto e = [&](int i, int j) { return edge[static_cast<std::size_t>(j * 5 + (j - i))]; };
    offline.solve(n, s_max, e);
    coart::OnlineSegmentDp online(s_max);
    std::vector<std::pair<int, int>> got;
    for (int j = 0; j < n; ++j) {
      online.push(e);
      for (auto seg : online.take_settled()) got.push_back(seg);
      // whatever is settled is already the offline cover's prefix
      REQUIRE(got.size() <= offline.segments().size());
      for (std::size_t k = 0; k < got.size(); ++k) CHECK(got[k] == offline.segments()[k]);
    }
    taken_early += got.size();
    online.finish();
    for (auto seg : online.take_settled()) got.push_back(seg);
    total += got.size();
    CHECK(got == offline.segments());
  }
  // most segments settle before the input ends (spans of 1 settle at once)
  CHECK(static_cast<double>(taken_early) > 0.5 * static_cast<double>(total));
  MESSAGE(taken_early << " of " << total << " segments settled before the end");
}

TEST_CASE("online segment DP: force bounds the latency and still gives a cover") {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 60, s_max = 3, lookahead = 2;
    std::vector<double> edge(static_cast<std::size_t>(n) * 4);
    for (auto& x : edge) x = u(rng);
    auto e = [&](int i, int j) { return edge[static_cast<std::size_t>(j * 4 + (j - i))]; };
    coart::OnlineSegmentDp online(s_max);
    std::vector<std::pair<int, int>> got;
    for (int j = 0; j < n; ++j) {
      online.push(e);
      if (online.size() - 1 - online.settled() > lookahead)
        online.force(online.size() - 1 - lookahead, e);
      CHECK(online.size() - 1 - online.settled() <= lookahead + s_max - 1);
      for (auto seg : online.take_settled()) got.push_back(seg);
    }
    online.finish();
    for (auto seg : online.take_settled()) got.push_back(seg);
    int at = 0;
    for (auto [i, j] : got) {
      CHECK(i == at);
      CHECK(j - i >= 1);
      CHECK(j - i <= s_max);
      at = j;
    }
    CHECK(at == n - 1);
  }
}
