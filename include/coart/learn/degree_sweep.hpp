#pragma once
/// \file degree_sweep.hpp
/// The degree sweep C(D), D = 1..8 (paper, Figure 6): the total fitting error of every learned
/// diphone and triphone at each polynomial degree, one Model instantiation per degree from a
/// compile-time range. With lambda = 0 it is non-increasing in D (each fit is least squares over a
/// larger space); the knee is where more degrees stop paying (the paper chose 3).

#include <coart/learn/learner.hpp>

#include <boost/hana/for_each.hpp>
#include <boost/hana/range.hpp>

#include <vector>

namespace coart {

struct SweepRow {
  int degree = 0;
  double total_error = 0;       ///< C(D): diphones + triphones
  double mean_point_error = 0;  ///< per relation point, orders 2..N
  std::size_t diphones = 0, triphones = 0;
};

template <int N>
std::vector<SweepRow> degree_sweep(const std::vector<Utterance>& us, const LearnOptions& o = {},
                                   int min_degree = 1, int max_degree = 8) {
  std::vector<SweepRow> rows;
  boost::hana::for_each(boost::hana::range_c<int, 1, 9>, [&](auto d) {
    constexpr int D = decltype(d)::value;
    if (D < min_degree || D > max_degree) return;
    const auto m = learn<Model<Degree<D>, MaxOrder<N>>>(us, o);
    SweepRow row;
    row.degree = D;
    row.total_error = total_fitting_error(m);
    row.mean_point_error = mean_relation_error(m);
    row.diphones = m.template table<2>().size();
    if constexpr (N >= 3) row.triphones = m.template table<3>().size();
    rows.push_back(row);
  });
  return rows;
}

}  // namespace coart
