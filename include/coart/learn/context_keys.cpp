// The bodies of coart/learn/context_keys.hpp (core/precompiled.hpp).
#include <coart/learn/context_keys.hpp>

#include <coart/core/error.hpp>
#include <coart/learn/relations.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace coart {

namespace detail {
COART_FUNCTION_BODY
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

COART_FUNCTION_BODY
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

COART_FUNCTION_BODY
ContextKeys learn_context_keys(const Dataset& ds, double lag, std::size_t phone_count,
                               double lambda, const ContextKeyOptions& o) {
  if (!(lambda >= 0)) throw OptionError("context keys: lambda must be >= 0");
  const detail::ContextSamples cs = detail::context_samples(ds, lag);
  std::vector<std::size_t> all(cs.ids.size());
  for (std::size_t u = 0; u < all.size(); ++u) all[u] = u;
  return detail::fit_context_keys(cs, all, phone_count, lambda, o.iterations).second;
}

COART_FUNCTION_BODY
double choose_context_shrink(const Dataset& ds, double lag, std::size_t phone_count,
                             const ContextKeyOptions& o,
                             std::vector<std::pair<double, double>>* errors) {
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
}  // namespace coart
