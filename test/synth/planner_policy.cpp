// The planner's customization points (synth/planner.hpp): cost policies and segment types of a
// user's own, on a small hand-made model with known answers; and the default policy against a
// verbatim copy of the planner before policies existed (bit-identical plans and weights).
#include <coart/learn/learner.hpp>
#include <coart/synth/stream.hpp>
#include <coart/synth/synthesize.hpp>

#include "../learn/synthetic.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>

namespace {
using M = coart::TriphoneModel;
constexpr double inf = std::numeric_limits<double>::infinity();

// Phones sil A B C D; classes: sil 0, A B 1, C D 2.
constexpr coart::PhoneId A = 1, B = 2, C = 3, D = 4;

coart::NgramEntry<2, 3> entry2(double error, std::uint32_t count) {
  auto e = coart::linear_entry<3>();
  e.error = error;
  e.count = count;
  e.points = 10 * count;
  return e;
}
coart::NgramEntry<3, 3> entry3(double error, std::uint32_t count) {
  coart::NgramEntry<3, 3> e;
  for (int m = 0; m < 3; ++m) e.curves[static_cast<std::size_t>(m)] = coart::Polynomial<3>();
  e.error = error;
  e.count = count;
  e.points = 10 * count;
  return e;
}

// Known costs: A-B 0.01 (seen 20 times), B-C 0.02 (20), A-B-C 0.005 (seen once); A-A 0.5 (seen
// 3 times) with its class pair (1, 1) at 0.01; class pair (1, 2) 0.03; pooled diphone 0.04.
M small_model() {
  M m;
  m.info.phones = {"sil", "A", "B", "C", "D"};
  m.info.classes = {"sil", "ab", "cd"};
  m.info.class_of = {0, 1, 1, 2, 2};
  m.table<2>()[{A, A}] = entry2(0.5, 3);
  m.table<2>()[{A, B}] = entry2(0.01, 20);
  m.table<2>()[{B, C}] = entry2(0.02, 20);
  m.table<3>()[{A, B, C}] = entry3(0.005, 1);
  m.class_table<2>()[{1, 1}] = entry2(0.01, 30);
  m.class_table<2>()[{1, 2}] = entry2(0.03, 30);
  m.pooled<2>() = entry2(0.04, 100);
  return m;
}

/// One channel "x" whose key for phone p is p (0..4), about a zero origin.
coart::KeySet ramp_keys(const M& m) {
  coart::KeySet keys;
  keys.channels = {"x"};
  keys.phones = m.info.phones;
  keys.phone_keys = Eigen::MatrixXd::Zero(5, 1);
  keys.phone_keys.col(0) << 0, 1, 2, 3, 4;
  keys.origin = Eigen::VectorXd::Zero(1);
  keys.gain.assign(5, 1.0);
  return keys;
}

const std::vector<double> times3{0.0, 0.1, 0.2};
const std::vector<double> times2{0.0, 0.1};

// A per-count penalty: n-grams seen once stop winning over better-attested shorter ones.
struct CountPenalty : coart::BackoffPolicy {
  double per_count = 0.1;
  template <class Model, int N>
  double cost(const Model& m, const coart::Candidate<N, Model::degree>& c) const {
    const double penalty =
        c.level == coart::Level::linear ? 0 : per_count / std::max<std::uint32_t>(c.entry.count, 1);
    return BackoffPolicy::cost(m, c) + penalty;
  }
};

// Only some levels: the others are not even looked up (considers) or priced out (cost = inf).
struct OnlyLevels {
  std::array<bool, 4> allowed{true, false, false, false};
  bool considers(coart::Level l, int) const { return allowed[static_cast<std::size_t>(l)]; }
  template <class Model, int N>
  double cost(const Model& m, const coart::Candidate<N, Model::degree>& c) const {
    if (c.level == coart::Level::linear) return m.template pooled<2>().error + 0.1;
    return c.entry.error;
  }
};

// Every level competes on its error alone (say, an estimate of held-out error): no back-off order.
struct AllCompete {
  static constexpr bool first_found_wins = false;
  int max_order() const { return 2; }
  template <class Model, int N>
  double cost(const Model&, const coart::Candidate<N, Model::degree>& c) const {
    return c.level == coart::Level::linear ? 1.0 : c.entry.error;
  }
};

// A segment type of its own: it holds the nearest sample's key (a step), and remembers how often
// its n-gram was seen; it keeps no curves.
struct HoldSegment {
  int first = 0;
  int order = 2;
  std::uint32_t count = 0;
  double weight(int m, double t) const {
    return m == static_cast<int>(std::lround(t * (order - 1))) ? 1.0 : 0.0;
  }
  template <int N, int Deg>
  static HoldSegment from(const coart::Candidate<N, Deg>& c) {
    return {c.first, N, c.entry.count};
  }
};
static_assert(coart::Segment<HoldSegment>);
static_assert(!coart::Segment<int>);

// A segment type that owns a copy of its curves (the layout before plans referred to the model).
template <int Deg, int MaxN>
struct OwningSegment {
  int first = 0;
  int order = 2;
  coart::Level level = coart::Level::linear;
  std::array<coart::Polynomial<Deg>, MaxN> curves{};
  double weight(int m, double t) const { return curves[static_cast<std::size_t>(m)](t); }
  template <int N>
  static OwningSegment from(const coart::Candidate<N, Deg>& c) {
    OwningSegment s{c.first, N, c.level, {}};
    for (int m = 0; m < N; ++m)
      s.curves[static_cast<std::size_t>(m)] = c.entry.curves[static_cast<std::size_t>(m)];
    return s;
  }
};

// --- the planner before policies, verbatim but for names (the reference for bit-identity) ----
template <int Deg, int MaxN>
struct OldSegment {
  int first = 0;
  int order = 2;
  coart::Level level = coart::Level::linear;
  std::array<coart::Polynomial<Deg>, MaxN> curves{};
};
template <class Model>
class OldPlanner {
 public:
  using Segment = OldSegment<Model::degree, Model::max_order>;
  static constexpr int Deg = Model::degree;
  OldPlanner(const Model& model, coart::PlanOptions options = {}) : model_(model), o_(options) {
    if (o_.max_order == 0 || o_.max_order > Model::max_order) o_.max_order = Model::max_order;
  }
  std::vector<Segment> plan(std::span<const coart::PhoneId> phones, double& cost) {
    std::vector<Segment> out;
    cost = dp_.solve(static_cast<int>(phones.size()), o_.max_order - 1,
                     [&](int i, int j) { return edge(phones, i, j, nullptr); });
    for (auto [i, j] : dp_.segments()) {
      Segment s;
      edge(phones, i, j, &s);
      out.push_back(s);
    }
    return out;
  }
  double edge(std::span<const coart::PhoneId> phones, int i, int j, Segment* out) const {
    double best = std::numeric_limits<double>::infinity();
    const int order = j - i + 1;
    Model::for_each_order([&](auto ord) {
      constexpr int N = decltype(ord)::value;
      if (N != order || N > o_.max_order) return;
      coart::NgramKey<N> key, ck;
      for (int m = 0; m < N; ++m) {
        key[static_cast<std::size_t>(m)] = phones[static_cast<std::size_t>(i + m)];
        ck[static_cast<std::size_t>(m)] =
            model_.info.class_of.empty()
                ? 0
                : model_.info.class_of_phone(key[static_cast<std::size_t>(m)]);
      }
      auto take = [&](const coart::NgramEntry<N, Deg>& e, coart::Level level, double cost) {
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
        take(*e, coart::Level::exact, e->error);
        return;
      }
      if (o_.use_class)
        if (const auto* e = model_.template class_table<N>().find(ck)) {
          take(*e, coart::Level::class_ngram, e->error + o_.class_penalty);
          return;
        }
      if constexpr (N == 2) {
        const auto& pooled = model_.template pooled<2>();
        if (o_.use_pooled && pooled.points > 0) {
          take(pooled, coart::Level::pooled, pooled.error + o_.pooled_penalty);
          return;
        }
        take(coart::linear_entry<Deg>(), coart::Level::linear, pooled.error + o_.linear_penalty);
      }
    });
    return best;
  }

 private:
  const Model& model_;
  coart::PlanOptions o_;
  coart::SegmentDp dp_;
};

// The old renderer's weights at time t (a verbatim copy of its arithmetic).
template <class Seg>
std::vector<double> old_weights(const std::vector<Seg>& segs, const std::vector<double>& times,
                                double t, std::size_t& cursor) {
  std::vector<double> w;
  if (segs.empty() || t < times.front() || t > times.back()) return w;
  auto start = [&](std::size_t s) { return times[static_cast<std::size_t>(segs[s].first)]; };
  auto end = [&](std::size_t s) {
    return times[static_cast<std::size_t>(segs[s].first + segs[s].order - 1)];
  };
  if (cursor >= segs.size() || t < start(cursor)) cursor = 0;
  while (cursor + 1 < segs.size() && t > end(cursor)) ++cursor;
  const double t0 = start(cursor), t1 = end(cursor);
  const double u = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
  for (int m = 0; m < segs[cursor].order; ++m)
    w.push_back(segs[cursor].curves[static_cast<std::size_t>(m)](u));
  return w;
}

template <class Model>
void check_same_as_before(const Model& model, const coart::PlanOptions& o,
                          const std::vector<double>& times,
                          const std::vector<coart::PhoneId>& ids) {
  OldPlanner<Model> old(model, o);
  double old_cost = 0;
  const auto ref = old.plan(ids, old_cost);
  coart::Planner<Model> planner(model, o);
  const auto plan = planner.plan(times, ids);
  CHECK(plan.cost == old_cost);
  REQUIRE(plan.segments.size() == ref.size());
  bool same = true;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const auto& s = plan.segments[k];
    same = same && s.first == ref[k].first && s.order == ref[k].order && s.level == ref[k].level;
    for (int m = 0; m < s.order; ++m)
      same = same && s.curves[m].coeffs() == ref[k].curves[static_cast<std::size_t>(m)].coeffs();
  }
  CHECK(same);
  coart::Renderer<coart::Plan<Model>> r;
  std::size_t cursor = 0;
  bool same_weights = true;
  for (double t = times.front() - 0.05; t < times.back() + 0.05; t += 1.0 / 60) {
    const auto w = old_weights(ref, times, t, cursor);
    const auto b = r.weights(plan, t);
    same_weights = same_weights && b.count == static_cast<int>(w.size());
    for (std::size_t m = 0; m < w.size() && same_weights; ++m)
      same_weights = b.weight[m] == w[m];  // bit-identical, not approximately
  }
  CHECK(same_weights);
}
}  // namespace

TEST_CASE("the default policy is PlanOptions' back-off (known answers)") {
  const M m = small_model();
  coart::Planner<M> planner(m);
  const auto p = planner.plan(times3, std::vector<coart::PhoneId>{A, B, C});
  REQUIRE(p.segments.size() == 1);  // the triphone (0.005) beats A-B + B-C (0.03)
  CHECK(p.segments[0].order == 3);
  CHECK(p.cost == 0.005);
  const auto q = planner.plan(times3, std::vector<coart::PhoneId>{A, D, B});
  REQUIRE(q.segments.size() == 2);
  CHECK(q.segments[0].level == coart::Level::class_ngram);  // A-D unseen, class (1, 2) seen
  CHECK(q.segments[1].level == coart::Level::pooled);       // D-B: class (2, 1) unseen
  CHECK(q.cost == doctest::Approx(0.03 + 0.02 + 0.04 + 0.05));
}

TEST_CASE("a per-count penalty stops an n-gram seen once from winning") {
  const M m = small_model();
  coart::Planner<M, CountPenalty> planner(m);
  const auto p = planner.plan(times3, std::vector<coart::PhoneId>{A, B, C});
  REQUIRE(p.segments.size() == 2);  // A-B-C: 0.005 + 0.1; A-B + B-C: 0.01 + 0.02 + 2 * 0.005
  CHECK(p.segments[0].order == 2);
  CHECK(p.segments[1].order == 2);
  CHECK(p.cost == doctest::Approx(0.04));
  // the same policy streams: Stream<M, CountPenalty> commits the same segments
  const coart::KeySet keys = ramp_keys(m);
  coart::Stream<M, CountPenalty> stream(m, CountPenalty{}, keys, {});
  auto sink = [](double, const Eigen::VectorXd&) {};
  for (int k = 0; k < 3; ++k)
    stream.push({std::array{A, B, C}[static_cast<std::size_t>(k)], 0.1 * k, 0.1 * k + 0.1, ""},
                sink);
  stream.finish(sink);
  REQUIRE(stream.plan().segments.size() == 2);
  CHECK(stream.plan().segments[1].first == 1);
}

TEST_CASE("a policy can forbid back-off levels") {
  const M m = small_model();
  const std::vector<coart::PhoneId> ad{A, D};
  coart::Planner<M, OnlyLevels> exact_only(m);
  const auto p = exact_only.plan(times2, ad);
  CHECK(p.cost == inf);  // A-D has no exact n-gram and nothing else is allowed: no cover
  CHECK(p.segments.empty());
  coart::Planner<M, OnlyLevels> exact_or_linear(m, OnlyLevels{{true, false, false, true}});
  const auto q = exact_or_linear.plan(times2, ad);
  REQUIRE(q.segments.size() == 1);
  CHECK(q.segments[0].level == coart::Level::linear);
  CHECK(q.cost == doctest::Approx(0.04 + 0.1));
  // the default policy with PlanOptions switches is the same thing for class and pooled
  coart::Planner<M> no_class(m, coart::PlanOptions{.use_class = false});
  CHECK(no_class.plan(times2, ad).segments[0].level == coart::Level::pooled);
}

TEST_CASE("a policy where every level competes on cost (no back-off order)") {
  const M m = small_model();
  // A-A is seen (0.5) but its class pair (0.01) is cheaper: the default takes the exact n-gram
  const std::vector<coart::PhoneId> aa{A, A};
  coart::Planner<M> backoff(m, coart::PlanOptions{.class_penalty = 0});
  CHECK(backoff.plan(times2, aa).segments[0].level == coart::Level::exact);
  coart::Planner<M, AllCompete> compete(m);
  const auto p = compete.plan(times2, aa);
  REQUIRE(p.segments.size() == 1);
  CHECK(p.segments[0].level == coart::Level::class_ngram);
  CHECK(p.cost == 0.01);
  CHECK(compete.max_span() == 1);  // its max_order() = 2: no triphones
  CHECK(compete.plan(times3, std::vector<coart::PhoneId>{A, B, C}).segments.size() == 2);
}

TEST_CASE("a segment type of one's own renders, streams and synthesizes") {
  const M m = small_model();
  coart::Planner<M, coart::BackoffPolicy, HoldSegment> planner(m);
  const auto p = planner.plan(times3, std::vector<coart::PhoneId>{A, B, C});
  REQUIRE(p.segments.size() == 1);
  CHECK(p.segments[0].count == 1);  // from the triphone's entry
  coart::Renderer<coart::Plan<M, HoldSegment>> r;
  // t = 0.04: the nearest of the three samples is sample 0; t = 0.06 and 0.14: sample 1
  for (auto [t, sample] : {std::pair{0.04, 0}, {0.06, 1}, {0.14, 1}, {0.16, 2}}) {
    const auto b = r.weights(p, t);
    REQUIRE(b.count == 3);
    for (int k = 0; k < 3; ++k)
      CHECK(b.weight[static_cast<std::size_t>(k)] == (k == sample ? 1.0 : 0.0));
  }
  // synthesize() with this planner and Stream<M, BackoffPolicy, HoldSegment>: the same frames,
  // each a phone's key value (keys 0..4 on one channel)
  const coart::KeySet keys = ramp_keys(m);
  coart::PhoneSequence ph;
  for (int k = 0; k < 3; ++k)
    ph.phones.push_back(
        {std::array{A, B, C}[static_cast<std::size_t>(k)], 0.1 * k - 0.05, 0.1 * k + 0.05, ""});
  const auto a = coart::synthesize(planner, ph, keys, {.fps = 100});
  std::vector<double> streamed;
  coart::Stream<M, coart::BackoffPolicy, HoldSegment> stream(m, keys, {.fps = 100});
  auto sink = [&](double, const Eigen::VectorXd& f) { streamed.push_back(f[0]); };
  for (const auto& x : ph.phones) stream.push(x, sink);
  stream.finish(sink);
  REQUIRE(streamed.size() == static_cast<std::size_t>(a.values.rows()));
  for (std::size_t f = 0; f < streamed.size(); ++f) {
    CHECK(streamed[f] == a.values(static_cast<Eigen::Index>(f), 0));
    CHECK(a.values(static_cast<Eigen::Index>(f), 0) ==
          std::round(a.values(static_cast<Eigen::Index>(f), 0)));
  }
  CHECK(a.values(4, 0) == 1.0);   // t = 0.04: A
  CHECK(a.values(6, 0) == 2.0);   // t = 0.06: B
  CHECK(a.values(16, 0) == 3.0);  // t = 0.16: C
}

TEST_CASE("a segment type that owns its curves renders the same numbers as the default") {
  const auto syn = coart_test::make_synthetic(12, 400, 5, 0.01, 11, 60);
  const auto model = coart::learn<M>({syn.utterance});
  std::vector<double> t;
  std::vector<coart::PhoneId> ids;
  for (const auto& s : coart::phone_samples(syn.utterance.times, syn.utterance.phones))
    t.push_back(s.time), ids.push_back(s.id);
  coart::Planner<M> planner(model);
  coart::Planner<M, coart::BackoffPolicy, OwningSegment<3, 3>> owning(model);
  const auto p = planner.plan(t, ids);
  const auto q = owning.plan(t, ids);
  CHECK(p.cost == q.cost);
  coart::Renderer<coart::Plan<M>> r;
  coart::Renderer<coart::Plan<M, OwningSegment<3, 3>>> s;
  bool same = true;
  for (double x = t.front(); x <= t.back(); x += 1.0 / 60) {
    const auto a = r.weights(p, x), b = s.weights(q, x);
    same = same && a.count == b.count && a.weight == b.weight && a.sample == b.sample;
  }
  CHECK(same);
}

TEST_CASE("the default policy gives bit-identical plans and weights to the planner before it") {
  const auto syn = coart_test::make_synthetic(39, 3000, 9, 0.01, 7, 60);
  const auto model = coart::learn<M>({syn.utterance}, {.shrink = 5});
  const auto di = coart::learn<coart::DiphoneModel>({syn.utterance});
  std::mt19937 rng(3);
  // 40 and up: phones the data never saw
  std::uniform_int_distribution<int> pick(1, static_cast<int>(model.info.phones.size()) - 1);
  std::vector<double> times;
  std::vector<coart::PhoneId> ids;
  for (int i = 0; i < 3000; ++i) {
    times.push_back(0.07 * i);
    ids.push_back(static_cast<coart::PhoneId>(pick(rng)));
  }
  for (const auto& o : {coart::PlanOptions{}, coart::PlanOptions::paper(),
                        coart::PlanOptions{.use_pooled = false, .max_order = 2},
                        coart::PlanOptions{.use_class = false, .class_penalty = 0.5}}) {
    check_same_as_before(model, o, times, ids);
    check_same_as_before(di, o, times, ids);
  }
  // the training sequence itself: mostly exact n-grams
  std::vector<double> st;
  std::vector<coart::PhoneId> sid;
  for (const auto& s : coart::phone_samples(syn.utterance.times, syn.utterance.phones))
    st.push_back(s.time), sid.push_back(s.id);
  check_same_as_before(model, {}, st, sid);
}

// Counts the candidates the planner offers and those whose Candidate::error (read from the
// planner's own index) is not bit for bit their entry's error.
struct ErrorProbe : coart::BackoffPolicy {
  std::shared_ptr<std::array<int, 2>> seen = std::make_shared<std::array<int, 2>>();
  template <class Model, int N>
  double cost(const Model& m, const coart::Candidate<N, Model::degree>& c) const {
    ++(*seen)[0];
    if (std::memcmp(&c.error, &c.entry.error, sizeof(double)) != 0) ++(*seen)[1];
    return BackoffPolicy::cost(m, c);
  }
};

TEST_CASE("every candidate's error is its entry's, at every level") {
  const auto syn = coart_test::make_synthetic(39, 3000, 9, 0.01, 7, 60);
  const auto model = coart::learn<M>({syn.utterance}, {.shrink = 5});
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(1, static_cast<int>(model.info.phones.size()) - 1);
  std::vector<double> times;
  std::vector<coart::PhoneId> ids;
  for (int i = 0; i < 2000; ++i) {
    times.push_back(0.07 * i);
    ids.push_back(static_cast<coart::PhoneId>(pick(rng)));
  }
  ErrorProbe probe;
  coart::Planner<M, ErrorProbe> planner(model, probe);
  const auto p = planner.plan(times, ids);
  CHECK((*probe.seen)[0] > 2000);
  CHECK((*probe.seen)[1] == 0);
  const auto c = p.coverage();  // exact and class n-grams both in the plan
  CHECK(c[0] > 0);
  CHECK(c[1] > 0);
  // and the same plan as the default policy's
  const auto q = coart::Planner<M>(model).plan(times, ids);
  CHECK(p.cost == q.cost);
  REQUIRE(p.segments.size() == q.segments.size());
  for (std::size_t k = 0; k < p.segments.size(); ++k)
    CHECK(p.segments[k].curves == q.segments[k].curves);
}
