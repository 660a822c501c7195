// The bodies of coart/learn/solve_context_keys.hpp (core/precompiled.hpp).
#include <coart/learn/solve_context_keys.hpp>

#include <coart/core/error.hpp>
#include <coart/model/midpoint_samples.hpp>
#include <coart/phone/phone_set.hpp>
#include <coart/synth/render.hpp>

#include <Eigen/Cholesky>

#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace coart {

namespace detail {
/// The context rows (into `ck.keys`) of each sample of `ids`, -1 where unknown.
COART_FUNCTION
std::vector<std::array<Eigen::Index, 4>> context_rows(const ContextKeys& ck,
                                                      const std::vector<PhoneId>& ids) {
  using Key = ContextKeys::Key;
  const PhoneId sil = PhoneSet::silence();
  auto u16 = [](PhoneId p) { return static_cast<std::uint16_t>(p); };
  std::vector<std::array<Eigen::Index, 4>> rows(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::uint16_t l = u16(i > 0 ? ids[i - 1] : sil), p = u16(ids[i]),
                        r = u16(i + 1 < ids.size() ? ids[i + 1] : sil);
    rows[i] = {ck.find(Key{l, p, ContextKeys::any}), ck.find(Key{ContextKeys::any, p, r}),
               ck.find(Key{l, p, r}), ck.find(Key{ContextKeys::any, p, ContextKeys::any})};
  }
  return rows;
}

/// `ck` with a phone shift (any, p, any) of zero for every phone it has contexts of.
COART_FUNCTION
ContextKeys with_phone_shifts(const ContextKeys& ck) {
  using Key = ContextKeys::Key;
  std::map<Key, std::pair<Eigen::Index, std::uint32_t>> rows;  // row in ck (-1: new), count
  for (std::size_t i = 0; i < ck.keys.size(); ++i) {
    const Key& k = ck.keys[i];
    rows[k] = {static_cast<Eigen::Index>(i), ck.counts[i]};
    if (k[0] != ContextKeys::any && k[2] == ContextKeys::any) {  // (l, p, any): count p's samples
      auto& shift =
          rows.try_emplace(Key{ContextKeys::any, k[1], ContextKeys::any}, -1, 0).first->second;
      if (shift.first < 0) shift.second += ck.counts[i];
    }
  }
  ContextKeys out;
  out.shrink = ck.shrink;
  out.offsets = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), ck.channels());
  for (const auto& [k, row] : rows) {
    if (row.first >= 0)
      out.offsets.row(static_cast<Eigen::Index>(out.keys.size())) = ck.offsets.row(row.first);
    out.keys.push_back(k);
    out.counts.push_back(row.second);
  }
  return out;
}

/// The midpoint offsets of `fold`'s complement, as rows of `all`'s keys (zero where unseen).
COART_FUNCTION
Eigen::MatrixXd start_offsets(const ContextKeys& all, const ContextKeys& part) {
  Eigen::MatrixXd o =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(all.keys.size()), all.offsets.cols());
  for (std::size_t c = 0; c < all.keys.size(); ++c)
    if (const Eigen::Index i = part.find(all.keys[c]); i >= 0)
      o.row(static_cast<Eigen::Index>(c)) = part.offsets.row(i);
  return o;
}
}  // namespace detail

namespace detail {
/// Each fold's normal equations for the context offsets: gram (N x N), rhs (N x C), |r|^2 and
/// its count, r the frame minus the synthesis with the phone keys alone.
struct ContextNormalEquations {
  std::vector<Eigen::MatrixXd> gram, rhs;
  std::vector<double> rr, count;
};

/// The normal equations of k folds (piece u in fold u % k) for the contexts `all`: the model's
/// plans of each piece's samples, the phone keys `keys` (#phones by #C, channel space) about the
/// PCA mean.
template <class M>
ContextNormalEquations context_normal_equations(const M& model, const Dataset& ds, double lag,
                                                const Eigen::MatrixXd& keys, const ContextKeys& all,
                                                std::size_t k, const PlanOptions& plan_options) {
  const auto N = static_cast<Eigen::Index>(all.keys.size()), C = keys.cols();
  ContextNormalEquations e{std::vector<Eigen::MatrixXd>(k, Eigen::MatrixXd::Zero(N, N)),
                           std::vector<Eigen::MatrixXd>(k, Eigen::MatrixXd::Zero(N, C)),
                           std::vector<double>(k, 0), std::vector<double>(k, 0)};
  const Eigen::RowVectorXd mu = model.info.key_shapes->pca_mean.transpose();
  const Eigen::MatrixXd centred = keys.rowwise() - mu;
  Planner<M> planner(model, plan_options);
  Renderer<Plan<M>> renderer;
  std::vector<Eigen::Index> idx;
  std::vector<double> val;
  for (std::size_t u = 0; u < ds.pieces.size(); ++u) {
    const auto& piece = ds.pieces[u];
    const MidpointSamples samples = midpoint_samples(piece.phones, lag, piece.times);
    if (samples.times.size() < 2) continue;
    const auto plan = planner.plan(samples.times, samples.phones);
    const auto rows = context_rows(all, samples.phones);
    const std::size_t f = u % k;
    for (std::size_t t = 0; t < piece.times.size(); ++t) {
      const auto b = renderer.weights(plan, piece.times[t]);
      if (b.count == 0) continue;
      Eigen::RowVectorXd r = piece.channels.row(static_cast<Eigen::Index>(t)) - mu;
      idx.clear(), val.clear();
      for (int m = 0; m < b.count; ++m) {
        const auto s = static_cast<std::size_t>(b.sample[static_cast<std::size_t>(m)]);
        const double w = b.weight[static_cast<std::size_t>(m)];
        r -= w * centred.row(samples.phones[s]);
        for (const Eigen::Index c : rows[s])
          if (c >= 0) idx.push_back(c), val.push_back(w);
      }
      for (std::size_t a = 0; a < idx.size(); ++a) {
        for (std::size_t b2 = 0; b2 < idx.size(); ++b2)
          e.gram[f](idx[a], idx[b2]) += val[a] * val[b2];
        e.rhs[f].row(idx[a]) += val[a] * r;
      }
      e.rr[f] += r.squaredNorm();
      e.count[f] += static_cast<double>(C);
    }
  }
  return e;
}

/// Each fold's own midpoint offsets (as rows of `all`'s keys), learned without it.
COART_FUNCTION
std::vector<Eigen::MatrixXd> fold_start_offsets(const Dataset& ds, double lag,
                                                const ContextKeys& all, std::size_t k,
                                                std::size_t phones, double lambda) {
  const ContextSamples cs = context_samples(ds, lag);
  std::vector<Eigen::MatrixXd> fold_start(k);
  for (std::size_t f = 0; f < k; ++f) {
    std::vector<std::size_t> train;
    for (std::size_t u = 0; u < cs.ids.size(); ++u)
      if (u % k != f) train.push_back(u);
    fold_start[f] = start_offsets(
        all, fit_context_keys(cs, train, phones, lambda, ContextKeyOptions{}.iterations).second);
  }
  return fold_start;
}
}  // namespace detail

template <class M>
ContextSolve solve_context_keys(const M& model, const Dataset& ds, double lag,
                                const Eigen::MatrixXd& keys, const ContextKeys& start,
                                const SolveContextOptions& o) {
  if (!model.info.key_shapes) throw OptionError("solve_context_keys: the model has no phone means");
  const auto& ks = *model.info.key_shapes;
  const auto P = static_cast<Eigen::Index>(model.info.phones.size());
  const auto C = static_cast<Eigen::Index>(ks.channels.size());
  if (keys.rows() != P || keys.cols() != C || static_cast<Eigen::Index>(ds.channels.size()) != C)
    throw DimensionError("solve_context_keys: the keys' or the dataset's channels differ");
  ContextSolve out;
  out.context = start;
  const ContextKeys all = detail::with_phone_shifts(start);
  const auto N = static_cast<Eigen::Index>(all.keys.size());
  const std::size_t k =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(2, o.folds)), ds.pieces.size());
  if (start.empty() || k < 2 || all.keys.size() > o.max_contexts) return out;

  const detail::ContextNormalEquations e =
      detail::context_normal_equations(model, ds, lag, keys, all, k, o.plan);
  const auto& gram = e.gram;
  const auto& rhs = e.rhs;
  Eigen::MatrixXd gram_all = Eigen::MatrixXd::Zero(N, N), rhs_all = Eigen::MatrixXd::Zero(N, C);
  for (std::size_t f = 0; f < k; ++f) gram_all += gram[f], rhs_all += rhs[f];
  const std::vector<Eigen::MatrixXd> fold_start =
      detail::fold_start_offsets(ds, lag, all, k, model.info.phones.size(), o.lambda);
  auto solve = [&](const Eigen::MatrixXd& g, const Eigen::MatrixXd& b, const Eigen::MatrixXd& o0,
                   double ridge) {
    Eigen::MatrixXd a = g;
    a.diagonal().array() += ridge;
    Eigen::LLT<Eigen::MatrixXd> llt(a);
    if (llt.info() != Eigen::Success)
      throw NumericError("solve_context_keys: the normal equations are not positive definite");
    return Eigen::MatrixXd(llt.solve(b + ridge * o0));
  };
  auto held_out = [&](std::size_t f, const Eigen::MatrixXd& off) {  // exact, from the sums
    return (off.transpose() * gram[f] * off).trace() - 2 * (off.transpose() * rhs[f]).trace() +
           e.rr[f];
  };
  double total = 0;
  for (double c : e.count) total += c;
  if (total == 0) return out;
  double best_error = 0;
  for (std::size_t f = 0; f < k; ++f) best_error += held_out(f, fold_start[f]);
  best_error = std::sqrt(std::max(0.0, best_error) / total);
  out.search.emplace_back(std::numeric_limits<double>::infinity(), best_error);
  for (double ridge : o.ridges) {
    if (!(ridge > 0)) throw OptionError("solve_context_keys: every ridge must be > 0");
    double se = 0;
    for (std::size_t f = 0; f < k; ++f)
      se += held_out(f, solve(gram_all - gram[f], rhs_all - rhs[f], fold_start[f], ridge));
    const double rmse = std::sqrt(std::max(0.0, se) / total);
    out.search.emplace_back(ridge, rmse);
    if (rmse < best_error) best_error = rmse, out.ridge = ridge, out.solved = true;
  }
  if (out.solved) {
    out.context = all;
    out.context.offsets = solve(gram_all, rhs_all, all.offsets, out.ridge);
  }
  return out;
}

#ifdef COART_PRECOMPILED
#define COART_DETAIL_INSTANCES(D, N)                                                        \
  template ContextSolve solve_context_keys<Model<Degree<D>, MaxOrder<N>>>(                  \
      const Model<Degree<D>, MaxOrder<N>>&, const Dataset&, double, const Eigen::MatrixXd&, \
      const ContextKeys&, const SolveContextOptions&);
COART_MODEL_GRID(COART_DETAIL_INSTANCES)
#undef COART_DETAIL_INSTANCES
#endif
}  // namespace coart
