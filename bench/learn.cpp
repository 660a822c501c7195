// Learning speed: relations (NNLS) + curve fits for orders 2..3, per frame, at 1x, 10x and 100x
// the bundled BEAT take (about 3000 frames, 9 PCA dims), on synthetic data of that shape.
// References in the same run: the relations alone (NNLS, no fits), and one pass over the same
// coefficients (the memory bound of touching every frame once).
#include <coart/learn/learner.hpp>

#include "../test/learn/synthetic.hpp"

#include <benchmark/benchmark.h>

#include <map>

namespace {
const coart_test::Synthetic& data(int scale) {
  static std::map<int, coart_test::Synthetic> cache;
  auto it = cache.find(scale);
  if (it == cache.end())
    it = cache.emplace(scale, coart_test::make_synthetic(39, 250 * scale, 9, 0.01, 7, 60)).first;
  return it->second;
}

void set_counters(benchmark::State& state, Eigen::Index frames) {
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Learn(benchmark::State& state) {
  const auto& s = data(static_cast<int>(state.range(0)));
  const std::vector<coart::Utterance> us{s.utterance};
  for (auto _ : state) benchmark::DoNotOptimize(coart::learn<coart::TriphoneModel>(us));
  set_counters(state, s.utterance.coeffs.rows());
}

void BM_RelationsOnly(benchmark::State& state) {
  const auto& s = data(static_cast<int>(state.range(0)));
  const auto samples = coart::phone_samples(s.utterance.times, s.utterance.phones);
  std::vector<coart::Relation<2>> r2;
  std::vector<coart::Relation<3>> r3;
  for (auto _ : state) {
    double sum = 0;
    coart::for_each_occurrence<2>(
        s.utterance, samples, r2,
        [&](const auto&, std::size_t, const auto& rels) { sum += rels[0].w[0]; });
    coart::for_each_occurrence<3>(
        s.utterance, samples, r3,
        [&](const auto&, std::size_t, const auto& rels) { sum += rels[0].w[0]; });
    benchmark::DoNotOptimize(sum);
  }
  set_counters(state, s.utterance.coeffs.rows());
}

void BM_MemoryPass(benchmark::State& state) {
  const auto& s = data(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(s.utterance.coeffs.sum());
  set_counters(state, s.utterance.coeffs.rows());
}
}  // namespace

BENCHMARK(BM_Learn)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RelationsOnly)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MemoryPass)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
