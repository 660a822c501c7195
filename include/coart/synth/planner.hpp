#pragma once
/// \file planner.hpp
/// The planner: a phone sequence and a model -> a plan, the cheapest cover of the phone samples
/// by segments of orders 2..N (paper sec. 6), found by the generic SegmentDp.
///
/// A segment from sample i to sample j (1 <= j - i <= N - 1) uses a curve set of order
/// n = j - i + 1. The planner offers its candidates in the order the model can serve them: the
/// exact phone n-gram, the viseme-class n-gram, the pooled curve of that order, and for diphones
/// linear blending (1 - t, t). A cost policy prices each candidate (+inf: not a candidate) and
/// says whether the first one found is the only one (back-off, the default) or all compete. A
/// span with no candidate is not an edge: the DP then covers it with lower orders.
///
/// Template parameters:
///   M       a Model<...>
///   Policy  the cost and back-off policy (PlanPolicy); default BackoffPolicy, the behaviour of
///           PlanOptions: error + a penalty per back-off level, first found wins
///   S       the segment type of the plans: a coart::Segment (its sample span and weight(m, t))
///           with `static S from(const Candidate<N, D>&)` (SegmentFrom); default PlanSegment,
///           which points at the model's curves (a plan is valid while its model lives unchanged)
///
/// A policy has `double cost(const M&, const Candidate<N, D>&) const` (a template over N) and
/// optionally `int max_order() const` (0: the model's), `bool considers(Level, int order) const`
/// (false skips the lookup) and `static constexpr bool first_found_wins` (default true).
///
///     struct CountPenalty : coart::BackoffPolicy {        // n-grams seen once rarely win
///       template <class M, int N>
///       double cost(const M& m, const coart::Candidate<N, M::degree>& c) const {
///         return BackoffPolicy::cost(m, c) + 0.05 / std::max<std::uint32_t>(c.entry.count, 1);
///       }
///     };
///     coart::Planner<Model, CountPenalty> planner(model);
///
/// Paper-faithful settings: PlanOptions::paper() (exact n-grams, unseen diphones linear).
///
/// A planner copies the keys and errors of the model's tables into its own flat index when it is
/// made (the DP prices a candidate from the index alone; an entry is read only for the segments
/// kept): make it after the model is final, and make a new one if the model's tables change.

#include <coart/model/model.hpp>
#include <coart/synth/viterbi.hpp>

#include <array>
#include <concepts>
#include <cstdint>
#include <limits>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

namespace coart {

/// Where a segment's curves come from, in back-off order.
enum class Level : std::uint8_t { exact = 0, class_ngram = 1, pooled = 2, linear = 3 };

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

/// The one linear entry of degree D (static storage: plans may point at it).
template <int D>
const NgramEntry<2, D>& linear_curves() {
  static const NgramEntry<2, D> e = linear_entry<D>();
  return e;
}

/// A candidate for the segment over samples first .. first + N - 1: where its curves come from
/// and the entry that holds them (the model's, or linear_curves<D>()). `phones` are the N phones;
/// `error` is entry.error (the planner reads it from its own index, next to the key, so that a
/// policy pricing by the error does not touch the entry: prefer it to entry.error).
template <int N, int D>
struct Candidate {
  int first = 0;
  Level level = Level::exact;
  const NgramKey<N>& phones;
  const NgramEntry<N, D>& entry;
  double error = entry.error;
};

/// What a planned segment provides to the renderer and to streaming: its sample span (samples
/// first .. first + order - 1 of the plan) and its blend weights, weight(m, t) for m < order at
/// relative time t in [0, 1] (paper sec. 6: F_m(t)).
template <class S>
concept Segment = std::semiregular<S> && requires(const S& s, int m, double t) {
  { s.first } -> std::convertible_to<int>;
  { s.order } -> std::convertible_to<int>;
  { s.weight(m, t) } -> std::convertible_to<double>;
};

/// A Segment the planner can make from a candidate of order N: S::from(candidate).
template <class S, int N, int D>
concept SegmentFrom = Segment<S> && requires(const Candidate<N, D>& c) {
  { S::from(c) } -> std::same_as<S>;
};

/// A policy that prices the candidates of order N of models M: cost(model, candidate).
template <class P, class M, int N>
concept PlanPolicyFor = requires(const P& p, const M& m, const Candidate<N, M::degree>& c) {
  { p.cost(m, c) } -> std::convertible_to<double>;
};

namespace detail {
template <class P, class M, int... I>
constexpr bool prices_orders(std::integer_sequence<int, I...>) {
  return (PlanPolicyFor<P, M, I + 2> && ...);
}
}  // namespace detail

/// A cost policy for models M: copyable, and cost(model, candidate) for the candidates of every
/// order 2..M::max_order (a diphone-only policy is not a policy of a triphone model).
template <class P, class M>
concept PlanPolicy = std::copy_constructible<P> &&
    detail::prices_orders<P, M>(std::make_integer_sequence<int, M::max_order - 1>{});

/// One segment of a plan: samples first .. first + order - 1, and the curves that blend them
/// (pointing into the model's table entry, or at linear_curves<D>()).
template <int D, int MaxN>
struct PlanSegment {
  static constexpr int max_order = MaxN;
  int first = 0;
  int order = 2;
  Level level = Level::linear;
  const Polynomial<D>* curves = nullptr;  ///< `order` curves

  double weight(int m, double t) const { return curves[m](t); }

  template <int N>
  static PlanSegment from(const Candidate<N, D>& c) {
    static_assert(N <= MaxN, "coart: SEGMENT_ORDER_EXCEEDS_THE_PLAN_MAX_ORDER");
    return {c.first, N, c.level, c.entry.curves.data()};
  }
};

/// A plan: the samples and the segments that cover them. With the default PlanSegment the
/// segments point at the model's table entries (nothing is copied per segment): the plan is valid
/// while the model it was made from lives and its tables are not modified.
template <class M, class S = PlanSegment<M::degree, M::max_order>>
struct Plan {
  static_assert(coart::Segment<S>,
                "coart: Plan<M, S>: S IS_NOT_A_SEGMENT (it needs int first, int order and "
                "double weight(int m, double t) const; see synth/planner.hpp)");
  static constexpr int degree = M::degree;
  static constexpr int max_order = M::max_order;
  using Segment = S;
  std::vector<double> times;      ///< sample times (phone midpoints), increasing
  std::vector<PhoneId> phones;    ///< the phone of each sample
  std::vector<Segment> segments;  ///< in order, covering sample 0 .. n-1
  double cost = 0;

  /// Fractions of segments served by each level: exact, class, pooled, linear.
  std::array<double, 4> coverage() const requires requires(const S& s) { Level{s.level}; }
  {
    std::array<double, 4> c{};
    for (const auto& s : segments) c[static_cast<std::size_t>(s.level)] += 1;
    for (auto& x : c) x = segments.empty() ? 0 : x / static_cast<double>(segments.size());
    return c;
  }
};

/// The default policy, PlanOptions' behaviour: a candidate costs its co-articulation error plus
/// the penalty of its level (linear: the pooled diphone error plus linear_penalty); class n-grams
/// and pooled curves only when enabled, pooled and linear only for diphones; the first candidate
/// found wins.
struct BackoffPolicy {
  PlanOptions options{};

  BackoffPolicy() = default;
  BackoffPolicy(const PlanOptions& o) : options(o) {}  // NOLINT: implicit, Planner(model, o)

  static constexpr bool first_found_wins = true;
  int max_order() const { return options.max_order; }
  bool considers(Level level, int order) const {
    switch (level) {
      case Level::exact: return true;
      case Level::class_ngram: return options.use_class;
      case Level::pooled: return order == 2 && options.use_pooled;
      default: return order == 2;
    }
  }
  template <class M, int N>
  double cost(const M& model, const Candidate<N, M::degree>& c) const {
    switch (c.level) {
      case Level::exact: return c.error;
      case Level::class_ngram: return c.error + options.class_penalty;
      case Level::pooled: return c.error + options.pooled_penalty;
      default: return model.template pooled<2>().error + options.linear_penalty;
    }
  }
};

namespace detail {
template <class P>
int policy_max_order(const P& p) {
  if constexpr (requires { p.max_order(); })
    return static_cast<int>(p.max_order());
  else
    return 0;
}
template <class P>
bool policy_considers(const P& p, Level level, int order) {
  if constexpr (requires { p.considers(level, order); })
    return p.considers(level, order);
  else
    return level != Level::linear || order == 2;
}
template <class P>
constexpr bool policy_first_found_wins() {
  if constexpr (requires { P::first_found_wins; })
    return P::first_found_wins;
  else
    return true;
}
/// The planner's copy of one n-gram table's keys and errors: an NgramIndex from key to (entry
/// index, error), so that pricing a candidate reads one slot and not the entry (the entry, with
/// its curves, is read only for the segments the DP keeps). The table's entries must not move
/// while it is used.
template <int N, int D>
class ErrorIndex {
 public:
  using Table = NgramTable<N, D>;
  using Slot = typename NgramIndex<N, double>::Slot;  ///< value: the entry's error

  void build(const Table& t) {
    table_ = &t;
    index_.rebuild(
        t.size(), [&](std::size_t i) { return t.at_index(static_cast<std::uint32_t>(i)).first; },
        [&](std::size_t i) { return t.at_index(static_cast<std::uint32_t>(i)).second.error; });
  }
  /// The slot of k, or nullptr.
  const Slot* find(const NgramKey<N>& k) const { return index_.find_slot(k); }
  const NgramEntry<N, D>& entry(const Slot& s) const { return table_->at_index(s.index).second; }

 private:
  NgramIndex<N, double> index_;
  const Table* table_ = nullptr;
};

/// An ErrorIndex for the phone and for the class table of each order 2..MaxN.
template <int D, class Orders>
struct ErrorIndexes;
template <int D, int... I>
struct ErrorIndexes<D, std::integer_sequence<int, I...>> {
  std::tuple<std::pair<ErrorIndex<I + 2, D>, ErrorIndex<I + 2, D>>...> orders;
};

/// f(std::integral_constant<int, N>) for the N == order in From..To.
template <int From, int To, class F>
void with_order(int order, F&& f) {
  if constexpr (From <= To) {
    if (order == From) return f(std::integral_constant<int, From>{});
    with_order<From + 1, To>(order, f);
  }
}
}  // namespace detail

/// Plans phone sequences with model M (see the top of this file). A planner keeps a reference to
/// its model, and its default plans point into the model's tables: the model must outlive both,
/// unchanged. Binding a temporary model (`Planner<M> p(load_model<M>(...))`, `Planner<M> p(M{})`)
/// does not compile; keep the model in a variable of its own.
template <class M, class Policy = BackoffPolicy, class S = PlanSegment<M::degree, M::max_order>>
class Planner {
  static_assert(PlanPolicy<Policy, M>,
                "coart: Planner<M, Policy>: Policy IS_NOT_A_PLAN_POLICY (it needs a copy "
                "constructor and double cost(const M&, const Candidate<N, M::degree>&) const for "
                "every order N from 2 to M::max_order)");
  static_assert(SegmentFrom<S, 2, M::degree>,
                "coart: Planner<M, Policy, S>: S IS_NOT_A_SEGMENT_THE_PLANNER_CAN_MAKE (it needs "
                "int first, int order, double weight(int m, double t) const and "
                "static S from(const Candidate<N, M::degree>&))");

 public:
  using PlanType = Plan<M, S>;
  using Segment = S;
  using PolicyType = Policy;
  using ModelType = M;
  static constexpr int D = M::degree;

  /// Keeps a reference to `model`: it must outlive the planner (and its plans, with PlanSegment).
  Planner(const M& model, Policy policy = {}) : model_(model), policy_(std::move(policy)) {
    max_order_ = detail::policy_max_order(policy_);
    if (max_order_ == 0 || max_order_ > M::max_order) max_order_ = M::max_order;
    if (max_order_ < 2) throw OptionError("planner: max order must be >= 2");
    for_each_order([&](auto ord) {
      constexpr int N = decltype(ord)::value;
      if (N > max_order_) return;
      auto& [exact, cls] = std::get<N - 2>(indexes_.orders);
      exact.build(model_.template table<N>());
      cls.build(model_.template class_table<N>());
    });
  }
  /// A temporary model would dangle: planning a model made in the call does not compile.
  Planner(const M&& the_model_must_outlive_the_planner, Policy = {}) = delete;

  /// Plan over samples at `times` with phones `phones` (same length).
  PlanType plan(std::span<const double> times, std::span<const PhoneId> phones) {
    PlanType p;
    plan(times, phones, p);
    return p;
  }
  /// The same into `out`, reusing its storage (no allocation once warm).
  void plan(std::span<const double> times, std::span<const PhoneId> phones, PlanType& out) {
    if (times.size() != phones.size())
      throw DimensionError("planner: times and phones differ in length");
    out.times.assign(times.begin(), times.end());
    out.phones.assign(phones.begin(), phones.end());
    out.segments.clear();
    const int n = static_cast<int>(times.size());
    const std::span<const PhoneId> ph(out.phones);
    out.cost = dp_.solve(n, max_span(), [&](int i, int j) { return edge(ph, i, j, nullptr); });
    out.segments.resize(dp_.segments().size());
    std::size_t k = 0;
    for (auto [i, j] : dp_.segments()) edge(ph, i, j, &out.segments[k++]);
  }

  /// The longest segment in samples - 1 (the DP's max span): max order - 1.
  int max_span() const { return max_order_ - 1; }
  const M& model() const { return model_; }
  const Policy& policy() const { return policy_; }

  /// The cost of the segment over samples i..j of `phones` (inf when no candidate), and the
  /// segment into *out when asked. Depends only on phones i..j (what streaming relies on).
  double edge(std::span<const PhoneId> phones, int i, int j, Segment* out) const {
    double best = std::numeric_limits<double>::infinity();
    const int order = j - i + 1;
    if (order > max_order_) return best;
    detail::with_order<2, M::max_order>(order, [&](auto ord) {
      constexpr int N = decltype(ord)::value;
      static_assert(SegmentFrom<S, N, D>,
                    "coart: Planner<M, Policy, S>: S HAS_NO_S_FROM_FOR_EVERY_ORDER_OF_THE_MODEL");
      NgramKey<N> key;
      for (int m = 0; m < N; ++m)
        key[static_cast<std::size_t>(m)] = phones[static_cast<std::size_t>(i + m)];
      // true: stop (the policy takes the first candidate found)
      auto offer = [&](Level level, const NgramEntry<N, D>& e, double error) {
        const Candidate<N, D> c{i, level, key, e, error};
        double cost = 0;
        if constexpr (PlanPolicy<Policy, M>)  // else the class' message only, no cascade
          cost = policy_.cost(model_, c);
        if (cost == std::numeric_limits<double>::infinity()) return false;  // not a candidate
        if (!(cost >= best)) {
          best = cost;
          if (out) *out = S::from(c);
        }
        return detail::policy_first_found_wins<Policy>();
      };
      const auto& [exact, cls] = std::get<N - 2>(indexes_.orders);
      if (const auto* x = exact.find(key))
        if (offer(Level::exact, exact.entry(*x), x->value)) return;
      if (detail::policy_considers(policy_, Level::class_ngram, N)) {
        NgramKey<N> ck{};
        if (!model_.info.class_of.empty())
          for (int m = 0; m < N; ++m)
            ck[static_cast<std::size_t>(m)] =
                model_.info.class_of_phone(key[static_cast<std::size_t>(m)]);
        if (const auto* x = cls.find(ck))
          if (offer(Level::class_ngram, cls.entry(*x), x->value)) return;
      }
      if (detail::policy_considers(policy_, Level::pooled, N)) {
        const auto& pooled = model_.template pooled<N>();
        if (pooled.points > 0 && offer(Level::pooled, pooled, pooled.error)) return;
      }
      if constexpr (N == 2)
        if (detail::policy_considers(policy_, Level::linear, N))
          offer(Level::linear, linear_curves<D>(), linear_curves<D>().error);
    });
    return best;
  }

 private:
  template <class F>
  static void for_each_order(F&& f) {
    [&]<int... I>(std::integer_sequence<int, I...>) {
      (f(std::integral_constant<int, I + 2>{}), ...);
    }
    (std::make_integer_sequence<int, M::max_order - 1>{});
  }

  const M& model_;
  Policy policy_;
  int max_order_ = 2;
  detail::ErrorIndexes<D, std::make_integer_sequence<int, M::max_order - 1>> indexes_;
  SegmentDp dp_;
};

/// A plan of linear segments between consecutive samples: the linear-interpolation baseline, in
/// the same code path as learned plans.
template <class M, class S = PlanSegment<M::degree, M::max_order>>
Plan<M, S> linear_plan(std::span<const double> times, std::span<const PhoneId> phones) {
  Plan<M, S> p;
  p.times.assign(times.begin(), times.end());
  p.phones.assign(phones.begin(), phones.end());
  for (int i = 0; i + 1 < static_cast<int>(times.size()); ++i) {
    const NgramKey<2> key{phones[static_cast<std::size_t>(i)],
                          phones[static_cast<std::size_t>(i + 1)]};
    p.segments.push_back(
        S::from(Candidate<2, M::degree>{i, Level::linear, key, linear_curves<M::degree>()}));
  }
  return p;
}

}  // namespace coart
