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
/// Memory: one int per position without a transition cost (the cost of a cover is kept only for
/// the last max_span positions); a double and an int per position and span with one.
///
/// OnlineSegmentDp is the same program (without transition costs) fed one position at a time:
/// after each push it knows the longest prefix of the cheapest cover that no later position can
/// change (all covers that can still win share it), so a streaming caller can act on it at once.

#include <coart/core/error.hpp>

#include <algorithm>
#include <bit>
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
    if constexpr (std::is_same_v<std::decay_t<Transition>, NoTransition>)
      return solve_by_position(n, max_span, edge);
    else
      return solve_by_segment(n, max_span, edge, transition);
  }

  /// The segments of the last cover, in order: [i, j] pairs.
  const std::vector<std::pair<int, int>>& segments() const { return segments_; }

 private:
  /// Without a transition cost the best way into position j does not depend on the segment that
  /// follows: one cost per position, kept only for the last max_span positions (a ring), and the
  /// last segment's span per position for the way back. Ties go to the shortest last segment.
  template <class Edge>
  double solve_by_position(int n, int s_max, Edge& edge) {
    const double inf = std::numeric_limits<double>::infinity();
    const std::size_t mask = std::bit_ceil(static_cast<std::size_t>(std::min(s_max, n)) + 1) - 1;
    cost_.assign(mask + 1, inf);                // cost_[j & mask]: cheapest cover of 0..j
    span_.resize(static_cast<std::size_t>(n));  // span_[j]: the span of its last segment
    for (int j = 1; j < n; ++j) {
      double best = inf;
      int arg = 0;
      for (int s = 1; s <= s_max && s <= j; ++s) {
        const int i = j - s;
        const double e = edge(i, j);
        if (!(e < inf)) continue;
        const double c = i == 0 ? e : cost_[static_cast<std::size_t>(i) & mask] + e;
        if (c < best) best = c, arg = s;
      }
      cost_[static_cast<std::size_t>(j) & mask] = best;
      span_[static_cast<std::size_t>(j)] = arg;
    }
    const double best = cost_[static_cast<std::size_t>(n - 1) & mask];
    if (!(best < inf)) return inf;
    std::size_t count = 0;
    for (int j = n - 1; j > 0; j -= span_[static_cast<std::size_t>(j)]) ++count;
    segments_.resize(count);
    for (int j = n - 1; j > 0; j -= span_[static_cast<std::size_t>(j)])
      segments_[--count] = {j - span_[static_cast<std::size_t>(j)], j};
    return best;
  }

  /// With a transition cost: one cost per (position, span of the last segment).
  template <class Edge, class Transition>
  double solve_by_segment(int n, int s_max, Edge& edge, Transition& transition) {
    const double inf = std::numeric_limits<double>::infinity();
    // cost_[at(j, s)]: cheapest cover of 0..j whose last segment is [j - s, j]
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
          c += transition(i - p, i, j);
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

  std::vector<double> cost_;
  std::vector<int> back_;  ///< with a transition: the previous segment's span per (j, s)
  std::vector<int> span_;  ///< without: the last segment's span per position
  std::vector<std::pair<int, int>> segments_;
};

/// The segment DP fed position by position. Positions 0, 1, ... arrive through push(edge), where
/// edge(i, j) is the cost of segment [i, j] for the new position j (only i >= j - max_span are
/// asked). settled() is the last position through which every cover that can still win passes:
/// the cheapest cover of any longer input starts with the segments up to it (take_settled()).
///
///     OnlineSegmentDp dp(2);
///     for (each new position) { dp.push(edge); for (auto [i, j] : dp.take_settled()) ...; }
///     dp.finish();  for (auto [i, j] : dp.take_settled()) ...;     // the rest of the cover
///
/// force(target) commits the current cheapest cover up to position target now (bounded latency);
/// later segments then start there, so the result can differ from the offline cover. Memory grows
/// by two numbers per position.
class OnlineSegmentDp {
 public:
  explicit OnlineSegmentDp(int max_span) : s_max_(max_span) {
    if (max_span < 1) throw OptionError("segment DP: max_span must be >= 1");
  }

  /// Positions pushed so far.
  int size() const { return static_cast<int>(best_.size()); }

  template <class Edge>
  void push(Edge&& edge) {
    const int j = size();
    best_.push_back(j == floor_ ? 0.0 : inf());
    back_.push_back(-1);
    relax(j, edge);
    update_settled();
  }

  /// The last settled position (-1 before any push).
  int settled() const { return settled_; }

  /// Segments of the settled prefix not taken before, in order.
  std::vector<std::pair<int, int>> take_settled() {
    std::vector<std::pair<int, int>> out;
    for (int j = settled_; j > taken_; j = back_[static_cast<std::size_t>(j)])
      out.emplace_back(back_[static_cast<std::size_t>(j)], j);
    std::reverse(out.begin(), out.end());
    taken_ = std::max(taken_, settled_);
    return out;
  }

  /// The input ended: the cheapest cover of everything pushed is settled. Throws when none.
  void finish() {
    if (size() == 0) return;
    if (!(best_.back() < inf())) throw NumericError("segment DP: no cover of the input exists");
    settled_ = size() - 1;
  }

  /// Bounded latency: commit the cheapest cover of everything pushed so far up to its last
  /// position <= target; later segments start there. `edge` is asked again for the positions
  /// after it. No effect when that position is already settled.
  template <class Edge>
  void force(int target, Edge&& edge) {
    int k = size() - 1;
    if (k < 0 || !(best_.back() < inf())) return;
    while (k > target) k = back_[static_cast<std::size_t>(k)];
    if (k <= settled_) return;
    settled_ = floor_ = k;
    for (int j = k + 1; j < size(); ++j) {
      best_[static_cast<std::size_t>(j)] = inf();
      back_[static_cast<std::size_t>(j)] = -1;
      relax(j, edge);
    }
    update_settled();
  }

 private:
  static constexpr double inf() { return std::numeric_limits<double>::infinity(); }

  template <class Edge>
  void relax(int j, Edge& edge) {
    for (int i = std::max(floor_, j - s_max_); i < j; ++i) {
      const double c = best_[static_cast<std::size_t>(i)];
      if (!(c < inf())) continue;
      const double e = edge(i, j);
      if (c + e < best_[static_cast<std::size_t>(j)])
        best_[static_cast<std::size_t>(j)] = c + e, back_[static_cast<std::size_t>(j)] = i;
    }
  }

  /// Every cover of a longer input leaves position last through a segment starting at one of
  /// the last max_span positions: the settled prefix is their deepest common ancestor.
  void update_settled() {
    const int last = size() - 1;
    live_.clear();
    for (int b = std::max(floor_, last - s_max_ + 1); b <= last; ++b)
      if (best_[static_cast<std::size_t>(b)] < inf()) live_.push_back(b);
    if (live_.empty()) return;
    for (;;) {
      auto hi = std::max_element(live_.begin(), live_.end());
      const int lo = *std::min_element(live_.begin(), live_.end());
      if (*hi == lo) break;
      *hi = back_[static_cast<std::size_t>(*hi)];
    }
    settled_ = std::max(settled_, live_.front());
  }

  int s_max_;
  int floor_ = 0;  ///< no segment starts before this (force)
  int settled_ = -1;
  int taken_ = 0;
  std::vector<double> best_;
  std::vector<int> back_;
  std::vector<int> live_;
};

}  // namespace coart
