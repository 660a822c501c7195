#pragma once
/// \file context_keys.hpp
/// Learning context-dependent key shapes (model/context_keys.hpp) from the training samples:
/// each sample's frame (channel space, lag applied) minus its phone's mean is the residual to
/// explain; the left and right diphone offsets L(l, p), R(p, r) are fitted to it together
/// (backfitting: each the shrunk mean of what the other leaves), then the triphone offsets
/// T(l, p, r) to what both leave. Every mean is shrunk toward zero as sum / (n + lambda).
///
/// lambda is chosen by k-fold cross-validation over the recordings (pieces) of the training data
/// (choose_context_shrink): the error of predicting each held-out sample's frame by its phone
/// mean plus the offsets learned on the other folds. The cost is a few passes over the samples:
/// no curve fitting.
///
/// Example:
///     const double lambda = coart::choose_context_shrink(ds, lag, phones.size());
///     info.key_shapes->context = coart::learn_context_keys(ds, lag, phones.size(), lambda);

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/learn/relations.hpp>
#include <coart/model/context_keys.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <vector>

namespace coart {

struct ContextKeyOptions {
  std::vector<double> shrink_grid = {2, 5, 10, 20, 50, 100};  ///< lambdas cross-validation tries
  int folds = 5;       ///< over the recordings; fewer recordings than folds: one a fold
  int iterations = 4;  ///< backfitting passes of the diphone offsets
};

namespace detail {
/// The samples of the data set: per piece, the phone ids in order and their frames (#S by #C).
struct ContextSamples {
  std::vector<std::vector<PhoneId>> ids;
  std::vector<Eigen::MatrixXd> frames;
};

template <class = void>
ContextSamples context_samples(const Dataset& ds, double lag) {
  ContextSamples cs;
  const auto us = ds.utterances(lag);
  for (std::size_t u = 0; u < us.size(); ++u) {
    const auto s = phone_samples(us[u].times, us[u].phones);
    std::vector<PhoneId> ids;
    Eigen::MatrixXd x(static_cast<Eigen::Index>(s.size()), ds.pieces[u].channels.cols());
    for (std::size_t i = 0; i < s.size(); ++i) {
      ids.push_back(s[i].id);
      x.row(static_cast<Eigen::Index>(i)) = ds.pieces[u].channels.row(s[i].frame);
    }
    cs.ids.push_back(std::move(ids));
    cs.frames.push_back(std::move(x));
  }
  return cs;
}

/// Phone means and context offsets from the pieces `use` of `cs`.
template <class = void>
std::pair<Eigen::MatrixXd, ContextKeys> fit_context_keys(const ContextSamples& cs,
                                                         const std::vector<std::size_t>& use,
                                                         std::size_t phone_count, double lambda,
                                                         int iterations) {
  using Key = ContextKeys::Key;
  const Eigen::Index C = cs.frames.empty() ? 0 : cs.frames[0].cols();
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(phone_count), C);
  std::vector<double> n(phone_count, 0);
  for (std::size_t u : use)
    for (std::size_t i = 0; i < cs.ids[u].size(); ++i) {
      mean.row(cs.ids[u][i]) += cs.frames[u].row(static_cast<Eigen::Index>(i));
      n[cs.ids[u][i]] += 1;
    }
  for (std::size_t p = 0; p < phone_count; ++p)
    if (n[p] > 0) mean.row(static_cast<Eigen::Index>(p)) /= n[p];
  auto u16 = [](PhoneId p) { return static_cast<std::uint16_t>(p); };
  auto context = [&](std::size_t u, std::size_t i) {
    const auto& ids = cs.ids[u];
    const PhoneId none = 0;
    return Key{u16(i > 0 ? ids[i - 1] : none), u16(ids[i]),
               u16(i + 1 < ids.size() ? ids[i + 1] : none)};
  };
  struct Sum {
    Eigen::RowVectorXd sum;
    std::uint32_t count = 0;
  };
  std::map<Key, Eigen::RowVectorXd> level[3];  // left, right, triphone offsets
  // the level `which` refitted to what the other two leave; returns its sums and counts
  auto fit_level = [&](int which) {
    std::map<Key, Sum> sums;
    for (std::size_t u : use)
      for (std::size_t i = 0; i < cs.ids[u].size(); ++i) {
        const Key c = context(u, i);
        const Key keys[3] = {{c[0], c[1], ContextKeys::any}, {ContextKeys::any, c[1], c[2]}, c};
        Eigen::RowVectorXd r = cs.frames[u].row(static_cast<Eigen::Index>(i)) - mean.row(c[1]);
        for (int l = 0; l < 3; ++l)
          if (l != which)
            if (const auto it = level[l].find(keys[l]); it != level[l].end()) r -= it->second;
        Sum& s = sums[keys[which]];
        if (s.count == 0) s.sum = Eigen::RowVectorXd::Zero(C);
        s.sum += r;
        ++s.count;
      }
    level[which].clear();
    for (const auto& [k, s] : sums) level[which][k] = s.sum / (s.count + lambda);
    return sums;
  };
  for (int it = 0; it < iterations; ++it) fit_level(0), fit_level(1);
  std::map<Key, std::uint32_t> counts;
  for (int l = 0; l < 3; ++l) {
    const auto sums = fit_level(l);
    for (const auto& [k, s] : sums) counts[k] = s.count;
  }
  ContextKeys ck;
  ck.shrink = lambda;
  ck.offsets.resize(static_cast<Eigen::Index>(counts.size()), C);
  for (const auto& [k, count] : counts) {
    const int l = k[0] == ContextKeys::any ? 1 : k[2] == ContextKeys::any ? 0 : 2;
    ck.offsets.row(static_cast<Eigen::Index>(ck.keys.size())) = level[l].at(k);
    ck.keys.push_back(k);
    ck.counts.push_back(count);
  }
  return {std::move(mean), std::move(ck)};
}
}  // namespace detail

/// The context offsets of the data set's samples (lag applied) with shrinkage lambda.
template <class = void>
ContextKeys learn_context_keys(const Dataset& ds, double lag, std::size_t phone_count,
                               double lambda, const ContextKeyOptions& o = {}) {
  if (!(lambda >= 0)) throw OptionError("context keys: lambda must be >= 0");
  const detail::ContextSamples cs = detail::context_samples(ds, lag);
  std::vector<std::size_t> all(cs.ids.size());
  for (std::size_t u = 0; u < all.size(); ++u) all[u] = u;
  return detail::fit_context_keys(cs, all, phone_count, lambda, o.iterations).second;
}

/// The lambda of ContextKeyOptions::shrink_grid whose offsets best predict held-out samples
/// (k-fold over the pieces: piece u in fold u % k); the RMSE of each in `errors` when given.
/// Infinity (no offsets) wins when none helps; then learn_context_keys is not worth calling.
template <class = void>
double choose_context_shrink(const Dataset& ds, double lag, std::size_t phone_count,
                             const ContextKeyOptions& o = {},
                             std::vector<std::pair<double, double>>* errors = nullptr) {
  const detail::ContextSamples cs = detail::context_samples(ds, lag);
  const std::size_t k =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(2, o.folds)), cs.ids.size());
  if (k < 2) return std::numeric_limits<double>::infinity();
  std::vector<double> grid = o.shrink_grid;
  grid.push_back(std::numeric_limits<double>::infinity());  // phone means alone
  double best = grid.back(), best_error = std::numeric_limits<double>::infinity();
  for (double lambda : grid) {
    double se = 0, count = 0;
    for (std::size_t f = 0; f < k; ++f) {
      std::vector<std::size_t> train, test;
      for (std::size_t u = 0; u < cs.ids.size(); ++u) (u % k == f ? test : train).push_back(u);
      const auto [mean, ck] =
          detail::fit_context_keys(cs, train, phone_count, std::isinf(lambda) ? 0 : lambda,
                                   std::isinf(lambda) ? 0 : o.iterations);
      for (std::size_t u : test) {
        Eigen::MatrixXd pred(static_cast<Eigen::Index>(cs.ids[u].size()), mean.cols());
        for (std::size_t i = 0; i < cs.ids[u].size(); ++i)
          pred.row(static_cast<Eigen::Index>(i)) = mean.row(cs.ids[u][i]);
        if (!std::isinf(lambda)) pred += ck.sample_offsets(cs.ids[u]);
        se += (pred - cs.frames[u]).squaredNorm();
        count += static_cast<double>(pred.size());
      }
    }
    const double rmse = std::sqrt(se / std::max(1.0, count));
    if (errors) errors->emplace_back(lambda, rmse);
    if (rmse < best_error) best_error = rmse, best = lambda;
  }
  return best;
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_LEARN template ContextKeys learn_context_keys<>(const Dataset&, double,
                                                                  std::size_t, double,
                                                                  const ContextKeyOptions&);
COART_PRECOMPILED_LEARN template double choose_context_shrink<>(
    const Dataset&, double, std::size_t, const ContextKeyOptions&,
    std::vector<std::pair<double, double>>*);
#endif
}  // namespace coart
