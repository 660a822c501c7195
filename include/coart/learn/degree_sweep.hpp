#pragma once
/// \file degree_sweep.hpp
/// The degree sweep C(D), D = 1..8 (paper, Figure 6): the total fitting error of every learned
/// diphone and triphone at each polynomial degree, one Model instantiation per degree from a
/// compile-time range. With lambda = 0 it is non-increasing in D (each fit is least squares over a
/// larger space); the knee is where more degrees stop paying (the paper chose 3).
///
///     auto rows = coart::degree_sweep<3>(ds.utterances(0.15));        // orders 2..3, D = 1..8
///     auto same = coart::degree_sweep(ds.utterances(0.15), 3, 1, 8);  // the order at run time
///
/// Each row is sweep_row<M>: a program that splits its model instantiations over translation
/// units (visit_model_type.hpp) calls sweep_row<M> in each and loops over the degrees itself.
/// `on_model(row, model)`, when given, sees each learned model before it is dropped, to add what
/// the caller measures (the tool: the model file's size in SweepRow::bytes).

#include <coart/learn/learner.hpp>
#include <coart/model/visit_model_type.hpp>

#include <boost/hana/for_each.hpp>
#include <boost/hana/range.hpp>

#include <vector>

namespace coart {

struct SweepRow {
  int degree = 0;
  double total_error = 0;       ///< C(D): diphones + triphones
  double mean_point_error = 0;  ///< per relation point, orders 2..N
  std::size_t diphones = 0, triphones = 0;
  std::size_t bytes = 0;  ///< left 0 by the sweep; for the caller's on_model (a file size)
};

namespace detail {
struct NoSweepHook {
  template <class M>
  void operator()(SweepRow&, const M&) const {}
};
}  // namespace detail

/// One row of the sweep: learn M from `us` with `o`, then its C(D), mean point error and n-gram
/// counts; on_model(row, model) last.
template <class M, class OnModel = detail::NoSweepHook>
SweepRow sweep_row(const std::vector<Utterance>& us, const LearnOptions& o = {},
                   OnModel&& on_model = {}) {
  const M m = learn<M>(us, o);
  SweepRow row;
  row.degree = M::degree;
  row.total_error = total_fitting_error(m);
  row.mean_point_error = mean_relation_error(m);
  row.diphones = m.template table<2>().size();
  if constexpr (M::max_order >= 3) row.triphones = m.template table<3>().size();
  on_model(row, m);
  return row;
}

/// The rows of degrees min_degree..max_degree (within 1..8) at the compile-time order N.
template <int N, class OnModel = detail::NoSweepHook>
std::vector<SweepRow> degree_sweep(const std::vector<Utterance>& us, const LearnOptions& o = {},
                                   int min_degree = 1, int max_degree = 8,
                                   OnModel&& on_model = {}) {
  std::vector<SweepRow> rows;
  boost::hana::for_each(boost::hana::range_c<int, 1, 9>, [&](auto d) {
    constexpr int D = decltype(d)::value;
    if (D < min_degree || D > max_degree) return;
    rows.push_back(sweep_row<Model<Degree<D>, MaxOrder<N>>>(us, o, on_model));
  });
  return rows;
}

/// The same at a runtime order (2..4) through Types::visit (visit_model_type.hpp; every model
/// type by default, or a part of them to compile fewer). OptionError for an order or degrees
/// outside Types, or min_degree > max_degree.
template <class Types = AllModelTypes, class OnModel = detail::NoSweepHook>
std::vector<SweepRow> degree_sweep(const std::vector<Utterance>& us, int order, int min_degree,
                                   int max_degree, const LearnOptions& o = {},
                                   OnModel&& on_model = {}) {
  Types::check(min_degree, order);
  Types::check(max_degree, order);
  if (min_degree > max_degree)
    throw OptionError("degree sweep: the degrees " + std::to_string(min_degree) + ".." +
                      std::to_string(max_degree) + " are empty");
  std::vector<SweepRow> rows;
  for (int d = min_degree; d <= max_degree; ++d)
    rows.push_back(
        visit_model_type(d, order, [&]<class M>() { return sweep_row<M>(us, o, on_model); }));
  return rows;
}

}  // namespace coart
