// Evaluation hot path: the paired moving-block bootstrap behind every interval coart eval prints
// (650 frames x 28 channels, 4 methods, 2000 resamples: the bundled BEAT test part).
// Reference in the same run: a naive bootstrap that recomputes the RMSE of each resample from
// the frames (2000 passes over 4 x 650 x 28 squared errors), the cost the block sums avoid.
#include <coart/eval/bootstrap.hpp>

#include "../test/synthetic_tracks.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace {
struct Data {
  Eigen::MatrixXd truth;
  std::vector<Eigen::MatrixXd> preds;
  std::vector<Eigen::Index> rows;
};

const Data& data() {
  static const Data d = [] {
    Data x;
    x.truth = coart::test::arkit_track(650, 28, 60, &x.rows);  // closed every 0.5 s: the rows
    std::uint64_t seed = 1;
    for (double sigma : {0.02, 0.03, 0.04, 0.05})
      x.preds.push_back(coart::test::noisy(x.truth, sigma, seed++));
    return x;
  }();
  return d;
}

void BM_Bootstrap(benchmark::State& state) {
  const Data& d = data();
  const coart::Aperture ap = coart::test::arkit_aperture();
  for (auto _ : state) benchmark::DoNotOptimize(coart::bootstrap(d.truth, d.preds, 60, d.rows, ap));
  state.SetLabel("650 x 28, 4 methods, 2000 resamples");
}
BENCHMARK(BM_Bootstrap)->Unit(benchmark::kMillisecond);

void BM_BootstrapRef_NaiveRmse(benchmark::State& state) {
  const Data& d = data();
  const Eigen::Index F = d.truth.rows(), block = 60, blocks = (F + block - 1) / block;
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<Eigen::Index> start(0, F - block);
  for (auto _ : state) {
    double total = 0;
    for (int r = 0; r < 2000; ++r) {
      std::vector<Eigen::Index> first(static_cast<std::size_t>(blocks));
      for (auto& b : first) b = start(rng);
      for (const auto& p : d.preds) {
        double se = 0;
        for (Eigen::Index b : first)
          se += (p.middleRows(b, block) - d.truth.middleRows(b, block)).squaredNorm();
        total += std::sqrt(se / static_cast<double>(blocks * block * d.truth.cols()));
      }
    }
    benchmark::DoNotOptimize(total);
  }
  state.SetLabel("the same resamples, RMSE recomputed from the frames");
}
BENCHMARK(BM_BootstrapRef_NaiveRmse)->Unit(benchmark::kMillisecond);
}  // namespace
