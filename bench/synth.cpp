// Synthesis hot paths: planning (the segment DP with n-gram lookups and back-off) per phone for
// N = 2, 3, 4 on 10^3 .. 10^6 phones (and N = 3 into a reused plan); rendering per frame for PCA
// coefficients (K = 9), a Hana-adapted struct of the 28 ARKit mouth channels, the bundled mouth rig
// as #V x 3 vertices (15,639) and the full ICT mesh (26,719); streaming (push one phone, drain its
// frames). References in the same run: the bare DP with constant edge costs (planning without the
// model), a memcpy of the same output bytes per frame (the memory bound), and the Cohen-Massaro
// baseline rendering the same frames from the same keys. The offline synthesis end to end
// (synthesize(): planning, sampling and rendering into an Animation of 9 clamped channels, and
// into frames of the 28-channel ARKit struct).
#include <coart/eval/cohen_massaro.hpp>
#include <coart/learn/learner.hpp>
#include <coart/model/dominance.hpp>
#include <coart/synth/stream.hpp>

#include "../test/learn/synthetic.hpp"

#include <benchmark/benchmark.h>
#include <boost/hana/define_struct.hpp>

#include <cstring>
#include <map>
#include <memory>
#include <random>

namespace {
struct Mouth28 {  // the 28 ARKit mouth channels coart learns by default
  BOOST_HANA_DEFINE_STRUCT(
      Mouth28, (float, cheekPuff), (float, jawForward), (float, jawLeft), (float, jawOpen),
      (float, jawRight), (float, mouthClose), (float, mouthDimpleLeft), (float, mouthDimpleRight),
      (float, mouthFrownLeft), (float, mouthFrownRight), (float, mouthFunnel), (float, mouthLeft),
      (float, mouthLowerDownLeft), (float, mouthLowerDownRight), (float, mouthPressLeft),
      (float, mouthPressRight), (float, mouthPucker), (float, mouthRight), (float, mouthRollLower),
      (float, mouthRollUpper), (float, mouthShrugLower), (float, mouthShrugUpper),
      (float, mouthSmileLeft), (float, mouthSmileRight), (float, mouthStretchLeft),
      (float, mouthStretchRight), (float, mouthUpperUpLeft), (float, mouthUpperUpRight));
};
static_assert(coart::KeyShape<Mouth28>);

template <class M>
const M& model() {
  static const M m = [] {
    const auto s = coart_test::make_synthetic(39, 3000, 9, 0.01, 7, 60);
    return coart::learn<M>({s.utterance});
  }();
  return m;
}

struct Phones {
  std::vector<double> times;
  std::vector<coart::PhoneId> ids;
  std::vector<coart::TimedPhone> timed;
};
const Phones& phones(long n) {
  static std::map<long, Phones> cache;
  auto& p = cache[n];
  if (p.ids.empty()) {
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> pick(1, 39), dur(4, 9);
    double t = 0;
    int prev = 0;
    for (long i = 0; i < n; ++i) {
      int id = pick(rng);
      while (id == prev) id = pick(rng);
      prev = id;
      const double d = dur(rng) / 60.0;
      p.timed.push_back({static_cast<coart::PhoneId>(id), t, t + d, ""});
      p.times.push_back(t + d / 2);
      p.ids.push_back(static_cast<coart::PhoneId>(id));
      t += d;
    }
  }
  return p;
}

template <class M>
void BM_Plan(benchmark::State& state) {
  const auto& m = model<M>();
  const auto& p = phones(state.range(0));
  coart::Planner<M> planner(m);
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan(p.times, p.ids));
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["phones_per_s"] = benchmark::Counter(
      static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
/// The same into a caller-owned plan (Planner::plan(times, phones, out): no allocation once warm).
template <class M>
void BM_PlanInto(benchmark::State& state) {
  const auto& m = model<M>();
  const auto& p = phones(state.range(0));
  coart::Planner<M> planner(m);
  coart::Plan<M> plan;
  for (auto _ : state) {
    planner.plan(p.times, p.ids, plan);
    benchmark::DoNotOptimize(plan.segments.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["phones_per_s"] = benchmark::Counter(
      static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
void BM_PlanRef_BareDp(benchmark::State& state) {
  coart::SegmentDp dp;
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(dp.solve(n, 2, [](int i, int j) { return 1.0 / (1 + j - i); }));
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["phones_per_s"] = benchmark::Counter(
      static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}

// --- rendering -----------------------------------------------------------------------------
using M3 = coart::Model<coart::Degree<3>, coart::MaxOrder<3>>;
using N3 = M3;
using Mesh = Eigen::Matrix<float, Eigen::Dynamic, 3>;
using Pca9 = Eigen::Matrix<double, 9, 1>;
using N2 = coart::Model<coart::MaxOrder<2>>;
using N4 = coart::Model<coart::MaxOrder<4>>;

template <class K>
K make_key(std::mt19937& rng, long size) {
  using S = typename coart::KeyShapeTraits<K>::Scalar;
  std::normal_distribution<S> g(0, 1);
  K k;
  if constexpr (std::is_same_v<K, Mesh>) k.resize(size, 3);
  auto c = coart::KeyShapeTraits<K>::coeffs(k);
  for (Eigen::Index i = 0; i < c.size(); ++i) c[i] = g(rng);
  return k;
}

/// Keys per phone id, a plan over `n` phones, and the frame times at 60 fps.
template <class K>
struct RenderSetup {
  std::vector<K> phone_keys;
  std::vector<const K*> sample_keys;
  coart::KeySetOf<K> set;                         // the same keys about a zero origin
  std::unique_ptr<coart::SampleKeys<K>> samples;  // what the renderer blends
  coart::Plan<M3> plan;
  std::vector<double> times;
  RenderSetup(long n, long size) {
    std::mt19937 rng(5);
    for (int p = 0; p < 40; ++p) phone_keys.push_back(make_key<K>(rng, size));
    const auto& ph = phones(n);
    coart::Planner<M3> planner(model<M3>());
    plan = planner.plan(ph.times, ph.ids);
    for (auto id : ph.ids) sample_keys.push_back(&phone_keys[id]);
    set.phone_keys = phone_keys;
    set.origin = coart::KeyShapeTraits<K>::zero_like(phone_keys[0]);
    samples = std::make_unique<coart::SampleKeys<K>>(set);
    for (auto id : ph.ids) samples->add(id);
    for (double t = ph.times.front(); t <= ph.times.back(); t += 1.0 / 60) times.push_back(t);
  }
  std::size_t frame_bytes() const {
    return static_cast<std::size_t>(coart::KeyShapeTraits<K>::coeffs(phone_keys[0]).size()) *
           sizeof(typename coart::KeyShapeTraits<K>::Scalar);
  }
};

long phones_for(long size) { return size > 1000 ? 200 : 2000; }

template <class K>
void BM_Render(benchmark::State& state) {
  const long size = state.range(0);
  const RenderSetup<K> s(phones_for(size), size);
  K out = s.phone_keys[0];
  coart::Renderer<coart::Plan<M3>> r;
  for (auto _ : state) {
    for (double t : s.times) {
      r.frame(s.plan, *s.samples, t, out);
      benchmark::DoNotOptimize(coart::KeyShapeTraits<K>::coeffs(out).data());
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s.times.size()));
  state.SetBytesProcessed(state.iterations() * static_cast<long>(s.times.size() * s.frame_bytes()));
}
template <class K>
void BM_RenderRef_Memcpy(benchmark::State& state) {
  const long size = state.range(0);
  const RenderSetup<K> s(phones_for(size), size);
  K out = s.phone_keys[0];
  const auto bytes = s.frame_bytes();
  std::size_t i = 0;
  for (auto _ : state) {
    for (std::size_t f = 0; f < s.times.size(); ++f) {
      std::memcpy(coart::KeyShapeTraits<K>::coeffs(out).data(),
                  coart::KeyShapeTraits<K>::coeffs(s.phone_keys[i++ % 40]).data(), bytes);
      benchmark::DoNotOptimize(coart::KeyShapeTraits<K>::coeffs(out).data());
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s.times.size()));
  state.SetBytesProcessed(state.iterations() * static_cast<long>(s.times.size() * bytes));
}
template <class K>
void BM_RenderRef_CohenMassaro(benchmark::State& state) {
  const long size = state.range(0);
  const RenderSetup<K> s(size > 1000 ? 20 : 2000, size);  // meshes: a short phrase (it is slow)
  Eigen::MatrixXd keys(static_cast<Eigen::Index>(s.sample_keys.size()),
                       coart::KeyShapeTraits<K>::coeffs(s.phone_keys[0]).size());
  for (std::size_t i = 0; i < s.sample_keys.size(); ++i)
    keys.row(static_cast<Eigen::Index>(i)) =
        coart::KeyShapeTraits<K>::coeffs(*s.sample_keys[i]).template cast<double>().transpose();
  coart::CohenMassaro cm;
  cm.theta = 50;
  cm.c = 1.25;
  for (auto _ : state) benchmark::DoNotOptimize(cm.render(s.plan.times, keys, s.times));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s.times.size()));
  state.SetBytesProcessed(state.iterations() * static_cast<long>(s.times.size() * s.frame_bytes()));
}

/// Cohen-Massaro at full strength (alpha, theta per viseme class) and coart's learned dominance
/// blend (per-class c, target timing, undershoot): the blend weights and the frames, as
/// `coart eval` renders them.
template <class K>
void BM_RenderRef_Dominance(benchmark::State& state) {
  const long size = state.range(0);
  const bool learned = state.range(1) != 0;
  const RenderSetup<K> s(size > 1000 ? 20 : 2000, size);
  Eigen::MatrixXd keys(static_cast<Eigen::Index>(s.sample_keys.size()),
                       coart::KeyShapeTraits<K>::coeffs(s.phone_keys[0]).size());
  for (std::size_t i = 0; i < s.sample_keys.size(); ++i)
    keys.row(static_cast<Eigen::Index>(i)) =
        coart::KeyShapeTraits<K>::coeffs(*s.sample_keys[i]).template cast<double>().transpose();
  coart::DominanceSamples ds;
  ds.mids = s.plan.times;
  for (std::size_t i = 0; i < ds.mids.size(); ++i) {
    ds.durations.push_back(0.08);
    ds.classes.push_back(static_cast<coart::VisemeId>(i % 15));
    ds.vowel.push_back(i % 2 ? 1 : 0);
  }
  coart::Dominance d;
  d.theta.assign(15, 0);
  d.alpha.assign(15, 0);
  for (int v = 0; v < 15; ++v)
    d.theta[static_cast<std::size_t>(v)] = 60 + 3.0 * v,
    d.alpha[static_cast<std::size_t>(v)] = 1 + 0.1 * v;
  d.c = {1.5};
  if (learned) {
    d.c.assign(15, 1.5);
    d.timing.assign(15, 0.45);
    d.undershoot = {0.1, -0.1};
  }
  const Eigen::VectorXd origin = Eigen::VectorXd::Zero(keys.cols());
  for (auto _ : state) benchmark::DoNotOptimize(d.blend(ds, s.times).apply(keys, origin));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s.times.size()));
  state.SetBytesProcessed(state.iterations() * static_cast<long>(s.times.size() * s.frame_bytes()));
}

void BM_StreamPushPhone(benchmark::State& state) {
  const auto& m = model<M3>();
  coart::KeySet keys;
  keys.channels.assign(9, "c");
  keys.phones = m.info.phones;
  keys.phone_keys = Eigen::MatrixXd::Random(static_cast<Eigen::Index>(m.info.phones.size()), 9);
  keys.origin = Eigen::VectorXd::Zero(9);
  keys.gain.assign(m.info.phones.size(), 1.0);
  if (state.range(0)) {  // every frame clamped to the training range (articulated synthesis)
    keys.lo = Eigen::VectorXd::Constant(9, -0.5);
    keys.hi = Eigen::VectorXd::Constant(9, 0.5);
  }
  const auto& p = phones(1000000);
  coart::Stream<M3> stream(m, keys, {});
  double sum = 0;
  std::size_t i = 0, frames = 0;
  auto sink = [&](double, const auto& f) { sum += f[0], ++frames; };
  const double span = p.timed.back().end;  // past the end, the sequence repeats later in time
  for (auto _ : state) {
    coart::TimedPhone ph = p.timed[i % p.timed.size()];
    const double shift = span * static_cast<double>(i / p.timed.size());
    ph.start += shift;
    ph.end += shift;
    stream.push(ph, sink);
    ++i;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
  state.counters["frames_per_phone"] =
      static_cast<double>(frames) / static_cast<double>(std::max<std::size_t>(i, 1));
}
/// The offline synthesis (synthesize()) of 2000 phones at 60 fps, from the phones to the finished
/// animation: channel frames (9 channels, clamped to a range) and frames of the 28-channel ARKit
/// struct, as the tool and a user's code run it.
void BM_Synthesize(benchmark::State& state) {
  const auto& m = model<M3>();
  coart::KeySet keys;
  for (int c = 0; c < 9; ++c) keys.channels.push_back("c" + std::to_string(c));
  keys.phones = m.info.phones;
  keys.phone_keys = Eigen::MatrixXd::Random(static_cast<Eigen::Index>(m.info.phones.size()), 9);
  keys.origin = Eigen::VectorXd::Zero(9);
  keys.gain.assign(m.info.phones.size(), 1.0);
  keys.lo = Eigen::VectorXd::Constant(9, -0.5);
  keys.hi = Eigen::VectorXd::Constant(9, 0.5);
  coart::PhoneSequence seq;
  seq.source = "bench";
  const auto& p = phones(2000);
  seq.phones = p.timed;
  std::size_t frames = 0;
  for (auto _ : state) {
    const auto a = coart::synthesize(m, seq, keys, {});
    frames = a.times.size();
    benchmark::DoNotOptimize(a.values.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(frames));
}
void BM_SynthesizeOf_Mouth28(benchmark::State& state) {
  const auto& m = model<M3>();
  coart::KeySet keys;
  const auto names = coart::channel_names<Mouth28>();
  for (auto n : names) keys.channels.emplace_back(n);
  keys.phones = m.info.phones;
  keys.phone_keys = Eigen::MatrixXd::Random(static_cast<Eigen::Index>(m.info.phones.size()),
                                            static_cast<Eigen::Index>(names.size()))
                        .cwiseAbs();
  keys.origin = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names.size()));
  keys.gain.assign(m.info.phones.size(), 1.0);
  const auto mouth = coart::key_set_of<Mouth28>(keys);
  coart::PhoneSequence seq;
  seq.source = "bench";
  seq.phones = phones(2000).timed;
  std::size_t frames = 0;
  for (auto _ : state) {
    const auto a = coart::synthesize(m, seq, mouth, {});
    frames = a.times.size();
    benchmark::DoNotOptimize(a.frames.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(frames));
}
}  // namespace

BENCHMARK(BM_Plan<N2>)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan<N3>)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan<N4>)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanInto<N3>)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanRef_BareDp)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Render<Pca9>)->Arg(9);
BENCHMARK(BM_RenderRef_Memcpy<Pca9>)->Arg(9);
BENCHMARK(BM_RenderRef_CohenMassaro<Pca9>)->Arg(9);
BENCHMARK(BM_RenderRef_Dominance<Pca9>)->Args({9, 0})->Args({9, 1});
BENCHMARK(BM_Render<Mouth28>)->Arg(28);
BENCHMARK(BM_RenderRef_Memcpy<Mouth28>)->Arg(28);
BENCHMARK(BM_RenderRef_CohenMassaro<Mouth28>)->Arg(28);
BENCHMARK(BM_RenderRef_Dominance<Mouth28>)->Args({28, 0})->Args({28, 1});
BENCHMARK(BM_Render<Mesh>)->Arg(15639)->Arg(26719)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderRef_Memcpy<Mesh>)->Arg(15639)->Arg(26719)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderRef_CohenMassaro<Mesh>)
    ->Arg(15639)
    ->Arg(26719)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_StreamPushPhone)->ArgName("clamped")->Arg(0)->Arg(1);
BENCHMARK(BM_Synthesize)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthesizeOf_Mouth28)->Unit(benchmark::kMillisecond);
