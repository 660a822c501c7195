// PCA, K = 9 components, both routes of em_pca by size: the covariance + SelfAdjointEigenSolver
// route (PcaOptions::Method::covariance) and EM-PCA (Method::em), from d = 30 channels to the full
// ICT mesh (26,719 vertices x 3 = 80,157 channels), 2,000 frames (a 33 s take at 60 fps).
// BM_PcaRoute/<frames>/<channels>/<route>/<decay>: route 0 = covariance, 1 = EM at the default
// tolerance (1e-12: 1 - cos of the largest principal angle between successive subspaces), 2 = EM
// at 1e-6. Data: a 12-dimensional subspace plus noise 0.05 per channel; the 12 latent standard
// deviations are (decay / 100)^j: 75 (as facial motion, a few components carry most of the
// variance; EM converges in some 20 iterations) or 100 (twelve equal components: the 9th and
// 10th eigenvalues are close and EM runs to its 500-iteration cap). Counter `iterations`: EM's. The
// covariance of 80,157 channels (51 GB) does not fit: that row reports so.
//
// The older rows (BM_EmPca, BM_EigenSolverPca, BM_CovarianceOnly): 30 and 500 channels, 10^4 to
// 10^6 frames, twelve equally strong components (EM converges slowly: the 9th and 10th
// eigenvalues are close); reference: the covariance product alone.
#include <coart/prep/em_pca.hpp>

#include <benchmark/benchmark.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

namespace {
// frames x channels: z * basis + noise, z's 12 columns with standard deviation decay^j
const Eigen::MatrixXd& data(long frames, long channels, double decay = 1.0) {
  static std::map<std::tuple<long, long, double>, Eigen::MatrixXd> cache;
  if (auto it = cache.find({frames, channels, decay}); it != cache.end()) return it->second;
  cache.clear();  // one data set at a time: 80,157 channels x 2,000 frames is 1.3 GB
  auto& m = cache[{frames, channels, decay}];
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1);
  const Eigen::MatrixXd basis = Eigen::MatrixXd::NullaryExpr(12, channels, [&] { return g(rng); });
  Eigen::MatrixXd z = Eigen::MatrixXd::NullaryExpr(frames, 12, [&] { return g(rng); });
  for (int j = 0; j < 12; ++j) z.col(j) *= std::pow(decay, j);
  m = z * basis + 0.05 * Eigen::MatrixXd::NullaryExpr(frames, channels, [&] { return g(rng); });
  return m;
}

void BM_PcaRoute(benchmark::State& state) {
  const long frames = state.range(0), channels = state.range(1), route = state.range(2);
  const double decay = static_cast<double>(state.range(3)) / 100;
  if (route == 0 && channels > 20000) {
    state.SkipWithError("covariance infeasible: the d x d matrix alone is 8 d^2 bytes (51 GB)");
    return;
  }
  const auto& d = data(frames, channels, decay);
  coart::PcaOptions o;
  o.dims = 9;
  o.method = route == 0 ? coart::PcaOptions::Method::covariance : coart::PcaOptions::Method::em;
  if (route == 2) o.tolerance = 1e-6;
  int iterations = 0;
  for (auto _ : state) {
    const coart::Pca p = coart::em_pca(d, o);
    iterations = p.iterations;
    benchmark::DoNotOptimize(p.basis.data());
  }
  state.counters["iterations"] = iterations;
}
void route_args(benchmark::internal::Benchmark* b) {
  // the covariance to 4000 channels (a minute; 8000 would take some 8 minutes, 20,000 hours) and,
  // as the infeasible row, at 80,157; its cost does not depend on the data, so it runs on one kind
  for (long d : {30L, 100L, 300L, 500L, 1000L, 2000L, 4000L, 8000L, 20000L, 80157L})
    for (long route : {0L, 1L, 2L})
      if (route != 0 || d <= 4000 || d == 80157) b->Args({2000, d, route, 75});
  for (long d : {30L, 100L, 300L, 1000L, 2000L, 4000L})  // EM on flat data: 100-400 iterations
    for (long route : {1L, 2L}) b->Args({2000, d, route, 100});
  b->Unit(benchmark::kMillisecond)->Iterations(1);
}

void BM_EmPca(benchmark::State& state) {
  const auto& d = data(state.range(0), state.range(1));
  coart::PcaOptions o;
  o.dims = 9;
  o.method = coart::PcaOptions::Method::em;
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

BENCHMARK(BM_PcaRoute)->Apply(route_args);
BENCHMARK(BM_EmPca)->Apply(args);
BENCHMARK(BM_EigenSolverPca)->Apply(args);
BENCHMARK(BM_CovarianceOnly)->Apply(args);
