#pragma once
/// \file fit_dominance.hpp
/// Fitting dominance blending (model/dominance.hpp) to training data by Levenberg-Marquardt on the
/// training frames' squared error, with the parameters in log (alpha, theta, c), logit (timing)
/// or plain (undershoot gamma) form.
///
/// 1. The shared fit: one theta and c for every phone (the classic baseline), from the best of a
///    small grid, refined by the optimizer.
/// 2. Per class (`per_class`): alpha_v, theta_v (and c_v with `per_class_c`), each pulled toward
///    the shared value with strength shrink / count_v (count_v: the class's training samples), so
///    a rare class stays near the shared dominance; likewise target timing toward the midpoint
///    and undershoot toward none when those are on.
/// 3. With `key_ridge > 0` the key shapes are solved for the fitted blending
///    (learn/blend_keys.hpp) and the parameters refitted with them, `rounds` times; otherwise
///    the given key shapes (e.g. phone means) are kept.
///
///     coart::DominanceFitOptions o;  o.key_ridge = 300;
///     coart::DominanceFitResult r = coart::fit_dominance(pieces, info, phone_means, origin, o);
///     r.dominance, r.keys (#phones by #C), r.rmse (training)

#include <coart/core/precompiled.hpp>
#include <coart/learn/blend_keys.hpp>
#include <coart/model/dominance.hpp>
#include <coart/model/model.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/levenberg_marquardt.hpp>
#undef COART_DETAIL_INSIDE

#include <cmath>
#include <vector>

namespace coart {

struct DominanceFitOptions {
  bool per_class = true;     ///< alpha and theta per viseme class (else one shared dominance)
  bool per_class_c = false;  ///< the exponent c per class too
  bool timing = false;       ///< learn each class's target position in the phone
  bool undershoot = false;   ///< learn the duration undershoot (vowels, consonants)
  double shrink = 2;         ///< pull toward the shared values: strength shrink / count
  double key_ridge = 0;      ///< > 0: solve key shapes for the blending with this ridge
  int rounds = 2;            ///< key-shape / parameter alternations (with key_ridge)
  int iterations = 12;       ///< optimizer iterations per fit
  double window = 1.0;       ///< s
  double fit_rate = 30;      ///< frames/s the parameters are fitted on (every k-th frame)
};

struct DominanceFitResult {
  Dominance dominance;
  Eigen::MatrixXd keys;  ///< #phones by #C: the solved key shapes, or the given ones
  double rmse = 0;       ///< training RMSE of the final fit
  double shared_rmse = 0;
};

/// The dominance samples of a blend piece, with classes and vowel flags from the model's info.
template <class = void>
DominanceSamples dominance_samples(const BlendPiece& p, const ModelInfo& info) {
  DominanceSamples s;
  s.mids = p.sample_times;
  s.durations = p.durations;
  for (auto id : p.phones) {
    s.classes.push_back(info.class_of.empty() ? VisemeId{0} : info.class_of_phone(id));
    s.vowel.push_back(is_vowel_name(info.phones.at(id)) ? 1 : 0);
  }
  return s;
}

namespace detail {
/// Rows of `keys` for each sample of a piece.
template <class = void>
Eigen::MatrixXd sample_keys(const BlendPiece& p, const Eigen::MatrixXd& keys) {
  Eigen::MatrixXd k(static_cast<Eigen::Index>(p.phones.size()), keys.cols());
  for (std::size_t i = 0; i < p.phones.size(); ++i)
    k.row(static_cast<Eigen::Index>(i)) = keys.row(p.phones[i]);
  return k;
}
}  // namespace detail

namespace detail {
template <class = void>
DominanceFitResult fit_dominance_thin(const std::vector<BlendPiece>& pieces, const ModelInfo& info,
                                      const Eigen::MatrixXd& keys, const Eigen::VectorXd& origin,
                                      const DominanceFitOptions& o) {
  const std::size_t V = std::max<std::size_t>(info.classes.size(), 1);
  std::vector<DominanceSamples> samples;
  std::vector<double> count(V, 0.0);
  std::size_t cells = 0;
  for (const auto& p : pieces) {
    samples.push_back(dominance_samples(p, info));
    for (auto v : samples.back().classes) count[v] += 1;
    cells += static_cast<std::size_t>(p.frames.size());
  }
  if (cells == 0) throw OptionError("fitting dominance: no training frames");
  const double scale = 1.0 / std::sqrt(static_cast<double>(cells));

  DominanceFitResult res;
  res.keys = keys;
  std::vector<Eigen::MatrixXd> per_sample;
  auto set_keys = [&] {
    per_sample.clear();
    for (const auto& p : pieces) per_sample.push_back(detail::sample_keys(p, res.keys));
  };
  set_keys();
  auto blends = [&](const Dominance& d) {
    std::vector<BlendMatrix> w;
    for (std::size_t k = 0; k < pieces.size(); ++k)
      w.push_back(d.blend(samples[k], pieces[k].times));
    return w;
  };
  // the data residuals of a dominance, into r[0 .. cells)
  auto data_residuals = [&](const Dominance& d, Eigen::VectorXd& r) {
    Eigen::Index at = 0;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const Eigen::MatrixXd pred =
          d.blend(samples[k], pieces[k].times).apply(per_sample[k], origin) - pieces[k].frames;
      r.segment(at, pred.size()) = scale * pred.reshaped();
      at += pred.size();
    }
  };
  auto mse_of = [&](const Dominance& d) {
    Eigen::VectorXd r(static_cast<Eigen::Index>(cells));
    data_residuals(d, r);
    return r.squaredNorm();
  };

  // 1. shared: a coarse grid, then the optimizer on (log theta, log c)
  Dominance shared;
  shared.window = o.window;
  {
    // with solved keys, each candidate is scored with the keys solved for it
    double best = INFINITY;
    Eigen::MatrixXd best_keys = res.keys;
    for (double c : {0.75, 1.0, 1.5})
      for (double theta : {4.0, 8.0, 16.0, 32.0}) {
        Dominance d = shared;
        d.theta = {theta};
        d.c = {c};
        if (o.key_ridge > 0) {
          res.keys = solve_blend_keys(pieces, blends(d), keys, origin, o.key_ridge);
          set_keys();
        }
        const double e = mse_of(d);
        if (e < best) best = e, shared = d, best_keys = res.keys;
      }
    res.keys = best_keys;
    set_keys();
    auto unpack_shared = [&](const Eigen::VectorXd& x) {
      Dominance d = shared;
      // within the ranges a model file loads (degenerate data drives them to the ends)
      d.theta = {std::clamp(std::exp(x[0]), Dominance::theta_min, Dominance::theta_max)};
      d.c = {std::clamp(std::exp(x[1]), Dominance::c_min, Dominance::c_max)};
      return d;
    };
    Eigen::VectorXd x(2);
    x << std::log(shared.theta[0]), std::log(shared.c[0]);
    detail::LmOptions lm;
    lm.iterations = o.iterations;
    x = detail::levenberg_marquardt(
        [&](const Eigen::VectorXd& xx, Eigen::VectorXd& r) {
          r.resize(static_cast<Eigen::Index>(cells));
          data_residuals(unpack_shared(xx), r);
        },
        x, lm);
    shared = unpack_shared(x);
  }
  res.dominance = shared;
  res.shared_rmse = std::sqrt(mse_of(shared));
  if (!o.per_class && !o.timing && !o.undershoot && !(o.key_ridge > 0)) {
    res.rmse = res.shared_rmse;
    return res;
  }

  // 2. the full parameter vector: [log alpha (V), log theta (V), log c (1 or V),
  //    logit timing (V), gamma (2)], each part present when switched on
  const Eigen::Index nv = static_cast<Eigen::Index>(V);
  const Eigen::Index n_alpha = o.per_class ? nv : 0, n_theta = o.per_class ? nv : 1,
                     n_c = o.per_class_c ? nv : 1, n_timing = o.timing ? nv : 0,
                     n_under = o.undershoot ? 2 : 0;
  const Eigen::Index n = n_alpha + n_theta + n_c + n_timing + n_under;
  const double lt0 = std::log(shared.theta[0]), lc0 = std::log(shared.c[0]);
  auto unpack = [&](const Eigen::VectorXd& x) {
    Dominance d = shared;
    Eigen::Index at = 0;
    auto take = [&](Eigen::Index m, auto&& f) {
      std::vector<double> v;
      for (Eigen::Index i = 0; i < m; ++i) v.push_back(f(x[at + i]));
      at += m;
      return v;
    };
    auto ex = [](double lo, double hi) {  // within the ranges a model file loads
      return
          [lo, hi](double y) { return std::clamp(std::exp(std::clamp(y, -20.0, 20.0)), lo, hi); };
    };
    if (n_alpha) d.alpha = take(n_alpha, ex(Dominance::alpha_min, Dominance::alpha_max));
    d.theta = take(n_theta, ex(Dominance::theta_min, Dominance::theta_max));
    d.c = take(n_c, ex(Dominance::c_min, Dominance::c_max));
    if (n_timing) d.timing = take(n_timing, [](double y) { return 1 / (1 + std::exp(-y)); });
    if (n_under) d.undershoot = take(n_under, [](double y) { return std::clamp(y, -4.0, 4.0); });
    return d;
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  x.segment(n_alpha, n_theta).setConstant(lt0);
  x.segment(n_alpha + n_theta, n_c).setConstant(lc0);
  // penalty weights: a class's parameters toward the shared ones with strength shrink / count
  const double mse0 = res.shared_rmse * res.shared_rmse;
  Eigen::VectorXd pull = Eigen::VectorXd::Zero(n), centre = Eigen::VectorXd::Zero(n);
  auto per_class_pull = [&](Eigen::Index first, Eigen::Index m, double c0) {
    for (Eigen::Index i = 0; i < m; ++i) {
      const double cnt = m == nv ? count[static_cast<std::size_t>(i)] : double(pieces.size());
      pull[first + i] = std::sqrt(mse0 * o.shrink / std::max(cnt, 0.5));
      centre[first + i] = c0;
    }
  };
  per_class_pull(0, n_alpha, 0.0);
  per_class_pull(n_alpha, n_theta == nv ? nv : 0, lt0);
  per_class_pull(n_alpha + n_theta, n_c == nv ? nv : 0, lc0);
  per_class_pull(n_alpha + n_theta + n_c, n_timing, 0.0);
  const auto data_rows = static_cast<Eigen::Index>(cells);
  auto residuals = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& r) {
    r.resize(data_rows + n);
    Eigen::VectorXd head(data_rows);
    data_residuals(unpack(xx), head);
    r.head(data_rows) = head;
    r.tail(n) = pull.cwiseProduct(xx - centre);
  };
  detail::LmOptions lm;
  lm.iterations = o.iterations;
  const int rounds = o.key_ridge > 0 ? std::max(o.rounds, 1) : 1;
  for (int round = 0; round < rounds; ++round) {
    if (o.key_ridge > 0) {  // keys for the current blending, then the parameters for them
      res.keys = solve_blend_keys(pieces, blends(unpack(x)), keys, origin, o.key_ridge);
      set_keys();
    }
    x = detail::levenberg_marquardt(residuals, x, lm);
  }
  res.dominance = unpack(x);
  if (o.key_ridge > 0) {
    res.keys = solve_blend_keys(pieces, blends(res.dominance), keys, origin, o.key_ridge);
    set_keys();
  }
  res.rmse = std::sqrt(mse_of(res.dominance));
  return res;
}
}  // namespace detail

/// Fit on `pieces` (#phones by #C `keys` in channel space, about `origin`).
template <class = void>
DominanceFitResult fit_dominance(const std::vector<BlendPiece>& pieces, const ModelInfo& info,
                                 const Eigen::MatrixXd& keys, const Eigen::VectorXd& origin,
                                 const DominanceFitOptions& o = {}) {
  if (pieces.empty()) throw OptionError("fitting dominance: no training pieces");
  // dominance is smooth: fit on about fit_rate frames per second (the keys on every frame)
  std::vector<BlendPiece> thin;
  for (const auto& p : pieces) {
    const double span = p.times.size() > 1 ? p.times.back() - p.times.front() : 0;
    const double rate = span > 0 ? static_cast<double>(p.times.size() - 1) / span : 0;
    const auto k = static_cast<std::size_t>(std::max(1.0, std::floor(rate / o.fit_rate)));
    BlendPiece q = p;
    if (k > 1) {
      q.times.clear();
      std::vector<Eigen::Index> rows;
      for (std::size_t f = 0; f < p.times.size(); f += k) {
        q.times.push_back(p.times[f]);
        rows.push_back(static_cast<Eigen::Index>(f));
      }
      q.frames = p.frames(rows, Eigen::all);
    }
    thin.push_back(std::move(q));
  }
  DominanceFitResult r = detail::fit_dominance_thin(thin, info, keys, origin, o);
  if (o.key_ridge > 0) {  // the final key shapes from every frame
    std::vector<BlendMatrix> w;
    for (const auto& p : pieces)
      w.push_back(r.dominance.blend(dominance_samples(p, info), p.times));
    r.keys = solve_blend_keys(pieces, w, keys, origin, o.key_ridge);
  }
  return r;
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_LEARN template DominanceSamples dominance_samples<>(const BlendPiece&,
                                                                      const ModelInfo&);
COART_PRECOMPILED_LEARN template DominanceFitResult fit_dominance<>(const std::vector<BlendPiece>&,
                                                                    const ModelInfo&,
                                                                    const Eigen::MatrixXd&,
                                                                    const Eigen::VectorXd&,
                                                                    const DominanceFitOptions&);
#endif
}  // namespace coart
