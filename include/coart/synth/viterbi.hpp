#pragma once
/// \file viterbi.hpp
/// A generic Viterbi-style segmental dynamic program. It knows nothing of phones.
///
/// Positions 0..n-1 are covered by consecutive segments [i, j] with 1 <= j - i <= max_span, from
/// 0 to n - 1. A policy gives each candidate segment a cost (`edge(i, j)`, +inf = no such edge)
/// and, optionally, a cost between consecutive segments (`transition(i, j, k)` for [i, j] followed
/// by [j, k]). The cheapest cover and its segments come back; n <= 1 is the empty cover.
///
///     SegmentDp dp;                                  // reuse: no allocation per call once warm
///     auto cost = dp.solve(n, 2, [&](int i, int j) { return edge_cost(i, j); });
///     for (auto [i, j] : dp.segments()) ...
///
/// Cost: O(n * max_span) edge calls without a transition cost, O(n * max_span^2) with one.

#include <coart/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace coart {

/// No cost between segments.
struct NoTransition {
  double operator()(int, int, int) const { return 0; }
};

class SegmentDp {
 public:
  /// The cheapest cover's cost, +inf when no cover exists (then segments() is empty).
  template <class Edge, class Transition = NoTransition>
  double solve(int n, int max_span, Edge&& edge, Transition&& transition = {}) {
    if (max_span < 1) throw OptionError("segment DP: max_span must be >= 1");
    segments_.clear();
    if (n <= 1) return 0;
    constexpr bool has_transition = !std::is_same_v<std::decay_t<Transition>, NoTransition>;
    const double inf = std::numeric_limits<double>::infinity();
    const int s_max = max_span;
    // best[j * S + (s - 1)]: cheapest cover of 0..j whose last segment is [j - s, j]
    cost_.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(s_max), inf);
    back_.assign(cost_.size(), 0);
    auto at = [&](int j, int s) -> std::size_t {
      return static_cast<std::size_t>(j) * static_cast<std::size_t>(s_max) +
             static_cast<std::size_t>(s - 1);
    };
    for (int j = 1; j < n; ++j) {
      for (int s = 1; s <= s_max && s <= j; ++s) {
        const int i = j - s;
        const double e = edge(i, j);
        if (!(e < inf)) continue;
        if (i == 0) {
          cost_[at(j, s)] = e;
          continue;
        }
        double best = inf;
        int arg = 0;
        for (int p = 1; p <= s_max && p <= i; ++p) {
          double c = cost_[at(i, p)];
          if (!(c < inf)) continue;
          if constexpr (has_transition) c += transition(i - p, i, j);
          if (c < best) best = c, arg = p;
        }
        if (best < inf) {
          cost_[at(j, s)] = best + e;
          back_[at(j, s)] = arg;
        }
      }
    }
    double best = inf;
    int s_best = 0;
    for (int s = 1; s <= s_max && s < n; ++s)
      if (cost_[at(n - 1, s)] < best) best = cost_[at(n - 1, s)], s_best = s;
    if (!(best < inf)) return inf;
    for (int j = n - 1, s = s_best; j > 0;) {
      segments_.emplace_back(j - s, j);
      const int p = back_[at(j, s)];
      j -= s;
      s = p;
    }
    std::reverse(segments_.begin(), segments_.end());
    return best;
  }

  /// The segments of the last cover, in order: [i, j] pairs.
  const std::vector<std::pair<int, int>>& segments() const { return segments_; }

 private:
  std::vector<double> cost_;
  std::vector<int> back_;
  std::vector<std::pair<int, int>> segments_;
};

}  // namespace coart
