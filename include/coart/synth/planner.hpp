#pragma once
/// \file planner.hpp
/// The planner: a phone sequence and a model -> a plan, the cheapest cover of the phone samples
/// by segments of orders 2..N (paper sec. 6), found by the generic SegmentDp.
///
/// A segment from sample i to sample j (1 <= j - i <= N - 1) uses a curve set of order
/// n = j - i + 1. The back-off chain for each candidate: the exact phone n-gram; else the viseme
/// class n-gram (if enabled); for diphones, else the pooled diphone curve (if enabled), else
/// linear blending (1 - t, t). Higher orders that are unseen are simply not candidates: the DP
/// then covers their span with lower orders. Cost of a segment = the curve set's
/// co-articulation error + the penalty of its back-off level. The plan records which level served
/// each segment.
///
/// Paper-faithful settings: PlanOptions::paper() (exact n-grams, unseen diphones linear).

#include <coart/model/model.hpp>
#include <coart/synth/viterbi.hpp>

#include <array>
#include <span>
#include <vector>

namespace coart {

enum class Level : std::uint8_t { exact = 0, class_ngram = 1, pooled = 2, linear = 3 };

inline const char* level_name(Level l) {
  switch (l) {
    case Level::exact: return "exact";
    case Level::class_ngram: return "class";
    case Level::pooled: return "pooled";
    default: return "linear";
  }
}

struct PlanOptions {
  bool use_class = true;        ///< back off to viseme-class n-grams
  bool use_pooled = true;       ///< back off to the pooled diphone curve
  int max_order = 0;            ///< 0 = the model's
  double class_penalty = 0.02;  ///< added to a class n-gram's error
  double pooled_penalty = 0.05;
  double linear_penalty = 0.1;  ///< added to the pooled diphone error for a linear segment
  /// The paper: exact diphones and triphones, unseen diphones blended linearly.
  static PlanOptions paper() {
    PlanOptions o;
    o.use_class = false;
    o.use_pooled = false;
    return o;
  }
};

/// Linear blending as a diphone entry: F_s(t) = 1 - t, F_e(t) = t.
template <int D>
NgramEntry<2, D> linear_entry() {
  NgramEntry<2, D> e;
  typename Polynomial<D>::Coeffs c0 = Polynomial<D>::Coeffs::Zero(), c1 = c0;
  c0[0] = 1;
  c0[1] = -1;
  c1[1] = 1;
  e.curves[0] = Polynomial<D>(c0);
  e.curves[1] = Polynomial<D>(c1);
  return e;
}

/// One segment of a plan: samples first .. first + order - 1, the curves that blend them.
template <int D, int MaxN>
struct PlanSegment {
  int first = 0;
  int order = 2;
  Level level = Level::linear;
  std::array<Polynomial<D>, MaxN> curves{};
};

template <class M>
struct Plan {
  static constexpr int degree = M::degree;
  static constexpr int max_order = M::max_order;
  using Segment = PlanSegment<M::degree, M::max_order>;
  std::vector<double> times;      ///< sample times (phone midpoints), increasing
  std::vector<PhoneId> phones;    ///< the phone of each sample
  std::vector<Segment> segments;  ///< in order, covering sample 0 .. n-1
  double cost = 0;

  /// Fractions of segments served by each level: exact, class, pooled, linear.
  std::array<double, 4> coverage() const {
    std::array<double, 4> c{};
    for (const auto& s : segments) c[static_cast<std::size_t>(s.level)] += 1;
    for (auto& x : c) x = segments.empty() ? 0 : x / static_cast<double>(segments.size());
    return c;
  }
};

template <class M>
class Planner {
 public:
  using PlanType = Plan<M>;
  using Segment = typename PlanType::Segment;
  static constexpr int D = M::degree;

  Planner(const M& model, PlanOptions options = {}) : model_(model), o_(options) {
    if (o_.max_order == 0 || o_.max_order > M::max_order) o_.max_order = M::max_order;
    if (o_.max_order < 2) throw OptionError("planner: max order must be >= 2");
  }

  /// Plan over samples at `times` with phones `phones` (same length).
  PlanType plan(std::span<const double> times, std::span<const PhoneId> phones) {
    if (times.size() != phones.size())
      throw DimensionError("planner: times and phones differ in length");
    PlanType p;
    p.times.assign(times.begin(), times.end());
    p.phones.assign(phones.begin(), phones.end());
    const int n = static_cast<int>(times.size());
    p.cost = dp_.solve(n, max_span(), [&](int i, int j) { return edge(p.phones, i, j, nullptr); });
    for (auto [i, j] : dp_.segments()) {
      Segment s;
      edge(p.phones, i, j, &s);
      p.segments.push_back(s);
    }
    return p;
  }

  /// The longest segment in samples - 1 (the DP's max span): max order - 1.
  int max_span() const { return o_.max_order - 1; }

  /// The cost of the segment over samples i..j of `phones` (inf when no candidate), and the
  /// segment into *out when asked. Depends only on phones i..j (what streaming relies on).
  double edge(std::span<const PhoneId> phones, int i, int j, Segment* out) const {
    double best = std::numeric_limits<double>::infinity();
    const int order = j - i + 1;
    M::for_each_order([&](auto ord) {
      constexpr int N = decltype(ord)::value;
      if (N != order || N > o_.max_order) return;
      NgramKey<N> key, ck;
      for (int m = 0; m < N; ++m) {
        key[static_cast<std::size_t>(m)] = phones[static_cast<std::size_t>(i + m)];
        ck[static_cast<std::size_t>(m)] =
            model_.info.class_of.empty()
                ? 0
                : model_.info.class_of_phone(key[static_cast<std::size_t>(m)]);
      }
      auto take = [&](const NgramEntry<N, D>& e, Level level, double cost) {
        if (cost >= best) return;
        best = cost;
        if (out) {
          out->first = i;
          out->order = N;
          out->level = level;
          for (int m = 0; m < N; ++m)
            out->curves[static_cast<std::size_t>(m)] = e.curves[static_cast<std::size_t>(m)];
        }
      };
      if (const auto* e = model_.template table<N>().find(key)) {
        take(*e, Level::exact, e->error);
        return;
      }
      if (o_.use_class)
        if (const auto* e = model_.template class_table<N>().find(ck)) {
          take(*e, Level::class_ngram, e->error + o_.class_penalty);
          return;
        }
      if constexpr (N == 2) {
        const auto& pooled = model_.template pooled<2>();
        if (o_.use_pooled && pooled.points > 0) {
          take(pooled, Level::pooled, pooled.error + o_.pooled_penalty);
          return;
        }
        take(linear_entry<D>(), Level::linear, pooled.error + o_.linear_penalty);
      }
    });
    return best;
  }

 private:
  const M& model_;
  PlanOptions o_;
  SegmentDp dp_;
};

/// A plan of linear segments between consecutive samples: the linear-interpolation baseline, in
/// the same code path as learned plans.
template <class M>
Plan<M> linear_plan(std::span<const double> times, std::span<const PhoneId> phones) {
  Plan<M> p;
  p.times.assign(times.begin(), times.end());
  p.phones.assign(phones.begin(), phones.end());
  for (int i = 0; i + 1 < static_cast<int>(times.size()); ++i) {
    typename Plan<M>::Segment s;
    s.first = i;
    s.order = 2;
    s.level = Level::linear;
    const auto lin = linear_entry<M::degree>();
    s.curves[0] = lin.curves[0];
    s.curves[1] = lin.curves[1];
    p.segments.push_back(s);
  }
  return p;
}

}  // namespace coart
