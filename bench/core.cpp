// The solvers under learning: NNLS (the paper's eq. 1 and 5) for n = 2, 3, 4 at K = 9 and 28, and
// polynomial fits and evaluations for D = 1..8.
// References in the same run: for NNLS, the Gram matrix A^T A, A^T b alone (the arithmetic every
// least-squares method on A must do first); for fits, the weighted moment sums of the points (the
// same data pass without the solve); for evaluation, Horner against std::pow per term.
#include <coart/core/nnls.hpp>
#include <coart/core/polynomial.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {
template <int N>
struct System {
  Eigen::Matrix<double, Eigen::Dynamic, N> a;
  Eigen::VectorXd b;
};
template <int N>
std::vector<System<N>> systems(int k) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 1);
  std::vector<System<N>> s(256);
  for (auto& x : s) {
    x.a = Eigen::Matrix<double, Eigen::Dynamic, N>::NullaryExpr(k, N, [&] { return g(rng); });
    x.b = Eigen::VectorXd::NullaryExpr(k, [&] { return g(rng); });
  }
  return s;
}

template <int N>
void BM_Nnls(benchmark::State& state) {
  const auto s = systems<N>(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& x = s[i++ & 255];
    benchmark::DoNotOptimize(coart::nnls<N>(x.a, x.b));
  }
  state.SetItemsProcessed(state.iterations());
}
template <int N>
void BM_NnlsRef_Gram(benchmark::State& state) {
  const auto s = systems<N>(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& x = s[i++ & 255];
    Eigen::Matrix<double, N, N> g = x.a.transpose() * x.a;
    Eigen::Matrix<double, N, 1> c = x.a.transpose() * x.b;
    benchmark::DoNotOptimize(g);
    benchmark::DoNotOptimize(c);
  }
  state.SetItemsProcessed(state.iterations());
}

std::vector<double> points_t, points_y;
void make_points() {
  if (!points_t.empty()) return;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i) {  // a typical diphone: some tens of occurrences x frames
    points_t.push_back(u(rng));
    points_y.push_back(std::sin(3 * points_t.back()) + 0.01 * u(rng));
  }
}

template <int D>
void BM_PolyFit(benchmark::State& state) {
  make_points();
  for (auto _ : state) benchmark::DoNotOptimize(coart::Polynomial<D>::fit(points_t, points_y));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(points_t.size()));
}
template <int D>
void BM_PolyFitRef_Moments(benchmark::State& state) {
  make_points();
  for (auto _ : state) {
    Eigen::Matrix<double, 2 * D + 1, 1> m = Eigen::Matrix<double, 2 * D + 1, 1>::Zero();
    Eigen::Matrix<double, D + 1, 1> r = Eigen::Matrix<double, D + 1, 1>::Zero();
    for (std::size_t i = 0; i < points_t.size(); ++i) {
      double p = 1;
      for (int k = 0; k <= 2 * D; ++k, p *= points_t[i]) {
        m[k] += p;
        if (k <= D) r[k] += p * points_y[i];
      }
    }
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(points_t.size()));
}
template <int D>
void BM_PolyEval(benchmark::State& state) {
  typename coart::Polynomial<D>::Coeffs c;
  for (int k = 0; k <= D; ++k) c[k] = 1.0 / (k + 1);
  const coart::Polynomial<D> p(c);
  double t = 0, acc = 0;
  for (auto _ : state) {
    acc += p(t);
    t = t > 1 ? 0 : t + 1e-3;
  }
  benchmark::DoNotOptimize(acc);
  state.SetItemsProcessed(state.iterations());
}
template <int D>
void BM_PolyEvalRef_Pow(benchmark::State& state) {
  double c[D + 1];
  for (int k = 0; k <= D; ++k) c[k] = 1.0 / (k + 1);
  double t = 0, acc = 0;
  for (auto _ : state) {
    double v = 0;
    for (int k = 0; k <= D; ++k) v += c[k] * std::pow(t, k);
    acc += v;
    t = t > 1 ? 0 : t + 1e-3;
  }
  benchmark::DoNotOptimize(acc);
  state.SetItemsProcessed(state.iterations());
}
}  // namespace

BENCHMARK(BM_Nnls<2>)->Arg(9)->Arg(28);
BENCHMARK(BM_NnlsRef_Gram<2>)->Arg(9)->Arg(28);
BENCHMARK(BM_Nnls<3>)->Arg(9)->Arg(28);
BENCHMARK(BM_NnlsRef_Gram<3>)->Arg(9)->Arg(28);
BENCHMARK(BM_Nnls<4>)->Arg(9)->Arg(28);
BENCHMARK(BM_NnlsRef_Gram<4>)->Arg(9)->Arg(28);
#define COART_POLY_BENCH(D)            \
  BENCHMARK(BM_PolyFit<D>);            \
  BENCHMARK(BM_PolyFitRef_Moments<D>); \
  BENCHMARK(BM_PolyEval<D>);           \
  BENCHMARK(BM_PolyEvalRef_Pow<D>);
COART_POLY_BENCH(1)
COART_POLY_BENCH(2)
COART_POLY_BENCH(3)
COART_POLY_BENCH(4)
COART_POLY_BENCH(5)
COART_POLY_BENCH(6)
COART_POLY_BENCH(7)
COART_POLY_BENCH(8)
