// EM-PCA against Eigen::SelfAdjointEigenSolver on the covariance (the paper chose EM-PCA for speed
// on large collections), K = 9 components, for 30 and 500 channels and 10^4 to 10^6 frames
// (500 channels stop at 10^5 frames: 10^6 x 500 doubles is 4 GB). Data: a 12-dimensional
// subspace plus noise, like facial motion. Reference: the covariance product alone (what the
// eigen-solver route must compute before it starts).
#include <coart/prep/em_pca.hpp>

#include <benchmark/benchmark.h>
#include <Eigen/Eigenvalues>

#include <map>
#include <random>

namespace {
const Eigen::MatrixXd& data(long frames, long channels) {
  static std::map<std::pair<long, long>, Eigen::MatrixXd> cache;
  auto& m = cache[{frames, channels}];
  if (m.size() == 0) {
    std::mt19937 rng(4);
    std::normal_distribution<double> g(0, 1);
    const Eigen::MatrixXd basis =
        Eigen::MatrixXd::NullaryExpr(12, channels, [&] { return g(rng); });
    const Eigen::MatrixXd z = Eigen::MatrixXd::NullaryExpr(frames, 12, [&] { return g(rng); });
    m = z * basis + 0.05 * Eigen::MatrixXd::NullaryExpr(frames, channels, [&] { return g(rng); });
  }
  return m;
}

void BM_EmPca(benchmark::State& state) {
  const auto& d = data(state.range(0), state.range(1));
  coart::PcaOptions o;
  o.dims = 9;
  for (auto _ : state) benchmark::DoNotOptimize(coart::em_pca(d, o));
  state.counters["frames"] = static_cast<double>(state.range(0));
}
void BM_EigenSolverPca(benchmark::State& state) {
  const auto& d = data(state.range(0), state.range(1));
  for (auto _ : state) {
    const Eigen::RowVectorXd mean = d.colwise().mean();
    const Eigen::MatrixXd c = d.rowwise() - mean;
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d.cols(), d.cols());
    cov.selfadjointView<Eigen::Lower>().rankUpdate(c.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
    benchmark::DoNotOptimize(es.eigenvectors().rightCols(9).eval());
  }
  state.counters["frames"] = static_cast<double>(state.range(0));
}
void BM_CovarianceOnly(benchmark::State& state) {
  const auto& d = data(state.range(0), state.range(1));
  for (auto _ : state) {
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d.cols(), d.cols());
    cov.selfadjointView<Eigen::Lower>().rankUpdate(d.transpose());
    benchmark::DoNotOptimize(cov);
  }
  state.counters["frames"] = static_cast<double>(state.range(0));
}
void args(benchmark::internal::Benchmark* b) {
  for (long f : {10000L, 100000L, 1000000L}) b->Args({f, 30});
  for (long f : {10000L, 100000L}) b->Args({f, 500});
  b->Unit(benchmark::kMillisecond)->Iterations(2);
}
}  // namespace

BENCHMARK(BM_EmPca)->Apply(args);
BENCHMARK(BM_EigenSolverPca)->Apply(args);
BENCHMARK(BM_CovarianceOnly)->Apply(args);
