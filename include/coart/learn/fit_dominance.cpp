// The bodies of coart/learn/fit_dominance.hpp (core/precompiled.hpp).
#include <coart/learn/fit_dominance.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/levenberg_marquardt.hpp>
#undef COART_DETAIL_INSIDE

#include <algorithm>
#include <cmath>

namespace coart {

COART_FUNCTION_BODY
DominanceSamples dominance_samples(const BlendPiece& p, const ModelInfo& info) {
  return dominance_samples(p.sample_times, p.durations, p.phones, info.phones, info.class_of);
}

namespace detail {
/// What a dominance fit scores: the pieces' dominance samples, the key shapes of their samples
/// and the data residuals of a dominance (pred - frames over every cell, scaled by
/// 1 / sqrt(#cells), so that their squared norm is the mean squared error).
class DominanceObjective {
 public:
  DominanceObjective(const std::vector<BlendPiece>& pieces, const ModelInfo& info,
                     const Eigen::VectorXd& origin)
      : pieces_(pieces),
        origin_(origin),
        class_count_(std::max<std::size_t>(info.classes.size(), 1), 0.0) {
    for (const auto& p : pieces) {
      samples_.push_back(dominance_samples(p, info));
      for (auto v : samples_.back().classes) class_count_[v] += 1;
      cells_ += static_cast<std::size_t>(p.frames.size());
    }
    if (cells_ == 0) throw OptionError("fitting dominance: no training frames");
    scale_ = 1.0 / std::sqrt(static_cast<double>(cells_));
  }

  /// Blend with the key shapes `keys` (#phones by #C) from now on.
  void set_keys(const Eigen::MatrixXd& keys) {
    per_sample_.clear();
    for (const auto& p : pieces_) per_sample_.push_back(sample_keys(p, keys));
  }
  /// Each piece's blend by d.
  std::vector<BlendMatrix> blends(const Dominance& d) const {
    std::vector<BlendMatrix> w;
    for (std::size_t k = 0; k < pieces_.size(); ++k)
      w.push_back(d.blend(samples_[k], pieces_[k].times));
    return w;
  }
  /// Key shapes solved for d's blends (solve_blend_keys with `prior` and `ridge`).
  Eigen::MatrixXd solve_keys(const Dominance& d, const Eigen::MatrixXd& prior, double ridge) const {
    return solve_blend_keys(pieces_, blends(d), prior, origin_, ridge);
  }
  /// The data residuals of d, into r[0 .. cells()).
  void data_residuals(const Dominance& d, Eigen::VectorXd& r) const {
    Eigen::Index at = 0;
    for (std::size_t k = 0; k < pieces_.size(); ++k) {
      const Eigen::MatrixXd pred =
          d.blend(samples_[k], pieces_[k].times).apply(per_sample_[k], origin_) - pieces_[k].frames;
      r.segment(at, pred.size()) = scale_ * pred.reshaped();
      at += pred.size();
    }
  }
  /// The mean squared error of d over every cell.
  double mse(const Dominance& d) const {
    Eigen::VectorXd r(cells());
    data_residuals(d, r);
    return r.squaredNorm();
  }
  Eigen::Index cells() const { return static_cast<Eigen::Index>(cells_); }
  /// The samples of each viseme class (at least one class).
  const std::vector<double>& class_count() const { return class_count_; }
  std::size_t pieces() const { return pieces_.size(); }

 private:
  const std::vector<BlendPiece>& pieces_;
  const Eigen::VectorXd& origin_;
  std::vector<DominanceSamples> samples_;
  std::vector<Eigen::MatrixXd> per_sample_;
  std::vector<double> class_count_;
  std::size_t cells_ = 0;
  double scale_ = 1;
};

/// Step 1: one dominance shared by every class, a coarse grid over (theta, c) and then the
/// optimizer on (log theta, log c). With o.key_ridge > 0 each candidate is scored with the keys
/// solved for it; `keys` is left holding the keys of the one kept (and f blends with them).
COART_FUNCTION
Dominance fit_shared_dominance(DominanceObjective& f, const Eigen::MatrixXd& prior,
                               const DominanceFitOptions& o, Eigen::MatrixXd& keys) {
  Dominance shared;
  shared.window = o.window;
  double best = INFINITY;
  Eigen::MatrixXd best_keys = keys;
  for (double c : {0.75, 1.0, 1.5})
    for (double theta : {4.0, 8.0, 16.0, 32.0}) {
      Dominance d = shared;
      d.theta = {theta};
      d.c = {c};
      if (o.key_ridge > 0) {
        keys = f.solve_keys(d, prior, o.key_ridge);
        f.set_keys(keys);
      }
      const double e = f.mse(d);
      if (e < best) best = e, shared = d, best_keys = keys;
    }
  keys = best_keys;
  f.set_keys(keys);
  auto unpack_shared = [&](const Eigen::VectorXd& x) {
    Dominance d = shared;
    // within the ranges a model file loads (degenerate data drives them to the ends)
    d.theta = {std::clamp(std::exp(x[0]), Dominance::theta_min, Dominance::theta_max)};
    d.c = {std::clamp(std::exp(x[1]), Dominance::c_min, Dominance::c_max)};
    return d;
  };
  Eigen::VectorXd x(2);
  x << std::log(shared.theta[0]), std::log(shared.c[0]);
  LmOptions lm;
  lm.iterations = o.iterations;
  x = levenberg_marquardt(
      [&](const Eigen::VectorXd& xx, Eigen::VectorXd& r) {
        r.resize(f.cells());
        f.data_residuals(unpack_shared(xx), r);
      },
      x, lm);
  return unpack_shared(x);
}

/// Step 2's parameter vector: [log alpha (V), log theta (V), log c (1 or V), logit timing (V),
/// gamma (2)], each part present when switched on, starting at the shared dominance, with a
/// penalty that pulls a class's parameters toward the shared ones with strength shrink / count.
struct DominanceParameters {
  Dominance shared;
  Eigen::Index nv = 1, n_alpha = 0, n_theta = 1, n_c = 1, n_timing = 0, n_under = 0;
  Eigen::VectorXd pull, centre;  ///< the penalty: pull .* (x - centre)

  DominanceParameters(const Dominance& shared_fit, double shared_mse,
                      const std::vector<double>& class_count, std::size_t pieces,
                      const DominanceFitOptions& o)
      : shared(shared_fit),
        nv(static_cast<Eigen::Index>(class_count.size())),
        n_alpha(o.per_class ? nv : 0),
        n_theta(o.per_class ? nv : 1),
        n_c(o.per_class_c ? nv : 1),
        n_timing(o.timing ? nv : 0),
        n_under(o.undershoot ? 2 : 0) {
    const Eigen::Index n = size();
    pull = Eigen::VectorXd::Zero(n), centre = Eigen::VectorXd::Zero(n);
    auto per_class_pull = [&](Eigen::Index first, Eigen::Index m, double c0) {
      for (Eigen::Index i = 0; i < m; ++i) {
        const double cnt = m == nv ? class_count[static_cast<std::size_t>(i)] : double(pieces);
        pull[first + i] = std::sqrt(shared_mse * o.shrink / std::max(cnt, 0.5));
        centre[first + i] = c0;
      }
    };
    per_class_pull(0, n_alpha, 0.0);
    per_class_pull(n_alpha, n_theta == nv ? nv : 0, log_theta());
    per_class_pull(n_alpha + n_theta, n_c == nv ? nv : 0, log_c());
    per_class_pull(n_alpha + n_theta + n_c, n_timing, 0.0);
  }

  Eigen::Index size() const { return n_alpha + n_theta + n_c + n_timing + n_under; }
  double log_theta() const { return std::log(shared.theta[0]); }
  double log_c() const { return std::log(shared.c[0]); }

  /// The shared dominance as a parameter vector.
  Eigen::VectorXd start() const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(size());
    x.segment(n_alpha, n_theta).setConstant(log_theta());
    x.segment(n_alpha + n_theta, n_c).setConstant(log_c());
    return x;
  }
  /// The dominance of a parameter vector.
  Dominance unpack(const Eigen::VectorXd& x) const {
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
  }
};

/// Step 2: the full parameter vector by the optimizer, from the shared fit. With o.key_ridge > 0
/// the keys and the parameters alternate for o.rounds rounds, and `keys` ends solved for the
/// result (f blends with them).
COART_FUNCTION
Dominance fit_class_dominance(DominanceObjective& f, const Dominance& shared, double shared_rmse,
                              const Eigen::MatrixXd& prior, const DominanceFitOptions& o,
                              Eigen::MatrixXd& keys) {
  const DominanceParameters par(shared, shared_rmse * shared_rmse, f.class_count(), f.pieces(), o);
  const Eigen::Index n = par.size(), data_rows = f.cells();
  auto residuals = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& r) {
    r.resize(data_rows + n);
    Eigen::VectorXd head(data_rows);
    f.data_residuals(par.unpack(xx), head);
    r.head(data_rows) = head;
    r.tail(n) = par.pull.cwiseProduct(xx - par.centre);
  };
  Eigen::VectorXd x = par.start();
  LmOptions lm;
  lm.iterations = o.iterations;
  const int rounds = o.key_ridge > 0 ? std::max(o.rounds, 1) : 1;
  for (int round = 0; round < rounds; ++round) {
    if (o.key_ridge > 0) {  // keys for the current blending, then the parameters for them
      keys = f.solve_keys(par.unpack(x), prior, o.key_ridge);
      f.set_keys(keys);
    }
    x = levenberg_marquardt(residuals, x, lm);
  }
  const Dominance d = par.unpack(x);
  if (o.key_ridge > 0) {
    keys = f.solve_keys(d, prior, o.key_ridge);
    f.set_keys(keys);
  }
  return d;
}

/// fit_dominance on the thinned pieces: step 1, then step 2 when anything beyond the shared
/// dominance is asked for.
COART_FUNCTION
DominanceFitResult fit_dominance_thin(const std::vector<BlendPiece>& pieces, const ModelInfo& info,
                                      const Eigen::MatrixXd& keys, const Eigen::VectorXd& origin,
                                      const DominanceFitOptions& o) {
  DominanceObjective f(pieces, info, origin);
  DominanceFitResult res;
  res.keys = keys;
  f.set_keys(res.keys);
  const Dominance shared = fit_shared_dominance(f, keys, o, res.keys);
  res.dominance = shared;
  res.shared_rmse = std::sqrt(f.mse(shared));
  if (!o.per_class && !o.timing && !o.undershoot && !(o.key_ridge > 0)) {
    res.rmse = res.shared_rmse;
    return res;
  }
  res.dominance = fit_class_dominance(f, shared, res.shared_rmse, keys, o, res.keys);
  res.rmse = std::sqrt(f.mse(res.dominance));
  return res;
}
}  // namespace detail

COART_FUNCTION_BODY
DominanceFitResult fit_dominance(const std::vector<BlendPiece>& pieces, const ModelInfo& info,
                                 const Eigen::MatrixXd& keys, const Eigen::VectorXd& origin,
                                 const DominanceFitOptions& o) {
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
}  // namespace coart
