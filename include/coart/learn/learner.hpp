#pragma once
/// \file learner.hpp
/// learn<M>(utterances, options): relations of every order 2..N, then curves of degree D for
/// each phone n-gram, each viseme-class n-gram and each order's pooled curve (paper sec. 5, and
/// past it: class tables for back-off, shrinkage).
///
/// Shrinkage (options.shrink = lambda; 0 is the paper): each curve F_j of an n-gram seen `count`
/// times minimizes  mean_i (w_ij - F_j(t_i))^2 + (lambda / count) * integral (F_j - parent_j)^2,
/// where the parent of a phone n-gram is its class n-gram (else the pooled curve), and the parent
/// of a class n-gram is the pooled curve. Rare n-grams lean on their parents; frequent ones on
/// their data.
///
/// Example:
///     auto model = coart::learn<coart::TriphoneModel>(utterances, {.shrink = 0});
///     double c = coart::total_fitting_error(model);   // C(D): diphones + triphones

#include <coart/core/precompiled.hpp>
#include <coart/learn/relations.hpp>
#include <coart/model/model.hpp>
#include <coart/phone/viseme_map.hpp>

#include <cstddef>
#include <functional>
#include <vector>

namespace coart {

struct LearnOptions {
  double shrink = 0;                   ///< lambda; 0 = the paper
  const VisemeMap* visemes = nullptr;  ///< nullptr = VisemeMap::oculus15()
  const PhoneSet* phones = nullptr;    ///< nullptr = PhoneSet::arpabet()
  std::function<void(int order, std::size_t done, std::size_t total)> progress{};
};

/// A model of type M learned from `utterances` (the file comment).
template <class M>
M learn(const std::vector<Utterance>& utterances, const LearnOptions& options = {});

/// C(D): the sum of the co-articulation errors of every learned diphone and triphone (the
/// orders 2 and 3 the model has; paper Figure 6).
template <class M>
double total_fitting_error(const M& model) {
  double c = model.template table<2>().total_error();
  if constexpr (M::max_order >= 3) c += model.template table<3>().total_error();
  return c;
}

/// The point-weighted mean squared residual over all relations of orders 2..N (a per-point
/// version of C(D), comparable between data sets of different sizes).
template <class M>
double mean_relation_error(const M& model) {
  double sse = 0, points = 0;
  M::for_each_order([&](auto order) {
    for (const auto& [k, e] : model.template table<decltype(order)::value>()) {
      sse += e.error * e.points;
      points += e.points;
    }
  });
  return points > 0 ? sse / points : 0;
}
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/learner.cpp>
#endif
