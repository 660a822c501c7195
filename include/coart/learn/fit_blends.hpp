#pragma once
/// \file fit_blends.hpp
/// The blending methods a model carries beside its curves (ModelInfo::blends), fitted on the same
/// training data, each with key shapes solved for its own blending and one ridge for all:
///
/// | name                   | what                                                            |
/// |------------------------|-----------------------------------------------------------------|
/// | `linear`               | linear interpolation between the phone samples                  |
/// | `cohen_massaro_shared` | one dominance for every phone (theta, c), the classic baseline   |
/// | `cohen_massaro`        | Cohen-Massaro at full strength: alpha, theta per viseme class    |
/// | `dominance`            | coart's learned dominance: per class alpha, theta, and what      |
/// |                        | the options add (exponent c, target timing, undershoot); with   |
/// |                        | none of them (the default) the full-strength fit itself         |
///
/// The defaults are what `coart cv` found to generalize on the bundled takes: each extra the
/// learned dominance can add lowered the training error and raised the held-out error (docs/
/// evaluation.md). `learned_c = Learn::by_folds` lets each model's own training folds decide on
/// the per-class exponent, for captures long enough to tell.
/// The ridge is chosen by k-fold cross-validation over contiguous time blocks of the training
/// part (choose_key_ridge), with linear blending; it is then used for every method, so that no
/// method gets keys regularized differently from its peers.
///
///     auto blends = coart::fit_blends(dataset, lag, model.info);   // needs phone-mean keys
///     model.info.blends = blends.blends;  model.info.blend_ridge = blends.ridge;

#include <coart/core/precompiled.hpp>
#include <coart/learn/blend_keys.hpp>
#include <coart/learn/fit_dominance.hpp>
#include <coart/learn/key_shapes.hpp>

#include <algorithm>
#include <array>
#include <functional>
#include <optional>
#include <vector>

namespace coart {

/// The pieces cut at [t0, t1): `inside` holds the samples and frames within, `outside` the parts
/// before and after (each a piece of its own when it keeps two samples or more).
struct PieceSplit {
  std::vector<BlendPiece> inside, outside;
};

template <class = void>
PieceSplit split_pieces(const std::vector<BlendPiece>& pieces, double t0, double t1) {
  PieceSplit s;
  auto cut = [](const BlendPiece& p, auto&& keep) {
    BlendPiece q;
    for (std::size_t i = 0; i < p.sample_times.size(); ++i)
      if (keep(p.sample_times[i])) {
        q.sample_times.push_back(p.sample_times[i]);
        q.phones.push_back(p.phones[i]);
        q.durations.push_back(p.durations[i]);
      }
    if (q.sample_times.size() >= 2) take_frames_between_samples(p.times, p.frames, q);
    return q;
  };
  auto push = [](std::vector<BlendPiece>& dest, BlendPiece q) {
    if (q.sample_times.size() >= 2 && !q.times.empty()) dest.push_back(std::move(q));
  };
  for (const auto& p : pieces) {
    push(s.inside, cut(p, [&](double t) { return t >= t0 && t < t1; }));
    push(s.outside, cut(p, [&](double t) { return t < t0; }));
    push(s.outside, cut(p, [&](double t) { return t >= t1; }));
  }
  return s;
}

/// The time span [first sample, last sample] of the pieces cut into `folds` contiguous blocks:
/// the block edges (folds + 1 values).
inline std::vector<double> fold_edges(const std::vector<BlendPiece>& pieces, int folds) {
  double a = INFINITY, b = -INFINITY;
  for (const auto& p : pieces) {
    a = std::min(a, p.sample_times.front());
    b = std::max(b, p.sample_times.back());
  }
  std::vector<double> e;
  for (int k = 0; k <= folds; ++k) e.push_back(a + (b - a) * k / folds);
  e.back() = std::nextafter(b, INFINITY);
  return e;
}

/// Call `fold(outside, inside)` for each of `folds` contiguous time blocks of the pieces:
/// `inside` the block's pieces, `outside` the rest (blocks with either empty are skipped).
template <class Fold>
void for_each_fold(const std::vector<BlendPiece>& pieces, int folds, Fold&& fold) {
  const auto edges = fold_edges(pieces, folds);
  for (int k = 0; k < folds; ++k) {
    const PieceSplit sp = split_pieces(pieces, edges[static_cast<std::size_t>(k)],
                                       edges[static_cast<std::size_t>(k) + 1]);
    if (!sp.inside.empty() && !sp.outside.empty()) fold(sp.outside, sp.inside);
  }
}

struct KeyRidgeSearch {
  double best = 0;
  std::vector<double> ridges, rmse;  ///< cross-validated RMSE per ridge
};

/// The key-shape ridge by k-fold cross-validation over contiguous time blocks, with keys solved
/// for linear blending on the other folds and scored on the held-out fold.
template <class = void>
KeyRidgeSearch choose_key_ridge(const std::vector<BlendPiece>& pieces, const Eigen::MatrixXd& prior,
                                const Eigen::VectorXd& origin, int folds = 4,
                                std::vector<double> ridges = {3, 10, 30, 100, 300, 1000, 3000}) {
  if (folds < 2) throw OptionError("choosing the key ridge: at least 2 folds");
  KeyRidgeSearch s;
  s.ridges = ridges;
  std::vector<double> se(ridges.size(), 0.0);
  double cells = 0;
  for_each_fold(pieces, folds, [&](const auto& outside, const auto& inside) {
    std::vector<BlendMatrix> train;
    for (const auto& p : outside) train.push_back(linear_blend(p.sample_times, p.times));
    for (std::size_t r = 0; r < ridges.size(); ++r) {
      const Eigen::MatrixXd keys = solve_blend_keys(outside, train, prior, origin, ridges[r]);
      for (const auto& p : inside) {
        const Eigen::MatrixXd pred =
            linear_blend(p.sample_times, p.times).apply(detail::sample_keys(p, keys), origin);
        se[r] += (pred - p.frames).squaredNorm();
        if (r == 0) cells += static_cast<double>(p.frames.size());
      }
    }
  });
  if (!(cells > 0)) throw OptionError("choosing the key ridge: too little training data to fold");
  std::size_t best = 0;
  for (std::size_t r = 0; r < ridges.size(); ++r) {
    s.rmse.push_back(std::sqrt(se[r] / cells));
    if (s.rmse[r] < s.rmse[best]) best = r;
  }
  s.best = ridges[best];
  return s;
}

/// Output gains chosen by cross-validation (cross_validate_gain).
struct GainFit {
  Eigen::VectorXd gain;    ///< #C: the least-squares scale about the origin, per channel
  double range_ratio = 0;  ///< cross-validated range ratio with `gain`, mean over moving channels
  double solved_range_ratio = 0;  ///< the same without `gain` (the keys as solved)
  double articulation = 1;        ///< the further gain (>= 1) that brings range_ratio to the target
  double solved_articulation = 1;  ///< the same for solved_range_ratio
  /// The cross-validated RMSE of each articulated output over that of the fit it articulates
  /// (1 = no cost), after the cost cap.
  double articulation_cost = 1, solved_articulation_cost = 1;
};

/// Blended keys solved on the training folds keep only part of the motion on the held-out one:
/// the blend averages neighbouring keys, and the keys are pulled toward the phone means. This
/// measures it. Keys are solved for `blend_of(piece)` (a BlendMatrix over the piece's samples and
/// frames) on the other folds and the held-out frames predicted; per channel, `gain` is the scale
/// of the prediction about the origin that fits those frames best (least squares, in [0, 5]), so
/// origin + gain (pred - origin) is the RMSE-optimal output. `articulation` is the further
/// uniform gain that makes the held-out range ratio (std of prediction / std of capture) reach
/// `range_target`: more motion for a small loss in RMSE, capped so that the held-out RMSE grows by
/// at most `max_cost` (0.2: 20%) over the fit's own: data whose motion the blend cannot place
/// (jittery tracking, a corpus of many speakers) get less articulation rather than a large error.
template <class BlendOf>
GainFit cross_validate_gain(const std::vector<BlendPiece>& pieces, BlendOf&& blend_of,
                            const Eigen::MatrixXd& prior, const Eigen::VectorXd& origin,
                            double ridge, int folds = 4, double range_target = 0.9,
                            double max_cost = 0.2) {
  if (folds < 2) throw OptionError("cross-validating the gain: at least 2 folds");
  const Eigen::Index C = origin.size();
  Eigen::ArrayXd sdy = Eigen::ArrayXd::Zero(C), sdd = sdy, sd = sdy, sy = sdy, syy = sdy;
  double n = 0;
  for_each_fold(pieces, folds, [&](const auto& outside, const auto& inside) {
    std::vector<BlendMatrix> train;
    for (const auto& p : outside) train.push_back(blend_of(p));
    const Eigen::MatrixXd keys = solve_blend_keys(outside, train, prior, origin, ridge);
    for (const auto& p : inside) {
      const Eigen::ArrayXXd d =
          (blend_of(p).apply(detail::sample_keys(p, keys), origin).rowwise() - origin.transpose())
              .array();
      const Eigen::ArrayXXd y = (p.frames.rowwise() - origin.transpose()).array();
      sdy += (d * y).colwise().sum().transpose();
      sdd += d.square().colwise().sum().transpose();
      sd += d.colwise().sum().transpose();
      sy += y.colwise().sum().transpose();
      syy += y.square().colwise().sum().transpose();
      n += static_cast<double>(d.rows());
    }
  });
  if (!(n > 1)) throw OptionError("cross-validating the gain: too little training data to fold");
  GainFit g;
  g.gain = Eigen::VectorXd::Ones(C);
  double rr = 0, rr_solved = 0;
  int moving = 0;
  for (Eigen::Index c = 0; c < C; ++c) {
    const double var_d = std::max(sdd[c] / n - (sd[c] / n) * (sd[c] / n), 0.0);
    const double var_y = std::max(syy[c] / n - (sy[c] / n) * (sy[c] / n), 0.0);
    if (sdd[c] > 1e-12 * n) g.gain[c] = std::clamp(sdy[c] / sdd[c], 0.0, 5.0);
    if (var_y > 1e-12) {
      rr += g.gain[c] * std::sqrt(var_d / var_y);
      rr_solved += std::sqrt(var_d / var_y);
      ++moving;
    }
  }
  g.range_ratio = moving ? rr / moving : 0;
  g.solved_range_ratio = moving ? rr_solved / moving : 0;
  // held-out squared error of origin + a k (pred - origin), k the per-channel gain or 1:
  // a^2 A - 2 a B + S, a convex quadratic in a
  auto quadratic = [&](bool with_gain) {
    std::array<double, 3> q{};
    for (Eigen::Index c = 0; c < C; ++c) {
      const double k = with_gain ? g.gain[c] : 1.0;
      q[0] += k * k * sdd[c], q[1] += k * sdy[c], q[2] += syy[c];
    }
    return q;
  };
  auto articulation = [&](double ratio, bool with_gain, double& cost) {
    double a = ratio > 0 ? std::clamp(range_target / ratio, 1.0, 5.0) : 1.0;
    const auto q = quadratic(with_gain);
    // not a structured binding: clang 14 cannot capture one in the lambda below
    const double A = q[0], B = q[1], S = q[2];
    const double base = A - 2 * B + S;  // a = 1
    auto se = [&](double x) { return x * x * A - 2 * x * B + S; };
    const double limit = (1 + max_cost) * (1 + max_cost) * base;
    if (A > 0 && base > 0 && se(a) > limit) {  // the larger root of se(x) = limit
      const double disc = B * B - A * (S - limit);
      a = std::clamp(disc > 0 ? (B + std::sqrt(disc)) / A : 1.0, 1.0, a);
    }
    cost = base > 0 ? std::sqrt(se(a) / base) : 1.0;
    return a;
  };
  g.articulation = articulation(g.range_ratio, true, g.articulation_cost);
  g.solved_articulation = articulation(g.solved_range_ratio, false, g.solved_articulation_cost);
  return g;
}

/// Whether the learned dominance learns a feature: never, always, or when the training folds
/// say it predicts held-out blocks better.
enum class Learn { no, yes, by_folds };

struct BlendFitOptions {
  double ridge = 0;                 ///< key-shape ridge; 0 = chosen by choose_key_ridge
  int folds = 4;                    ///< for the ridge and the exponent choices
  bool learned = true;              ///< also fit coart's learned dominance blend, with:
  Learn learned_c = Learn::no;      ///<   the exponent c per class (by_folds:
                                    ///<   choose_dominance_exponent)
  bool learned_timing = false;      ///<   the target's position in the phone per class
  bool learned_undershoot = false;  ///<   duration undershoot
  double shrink = 0.1;              ///< toward the shared dominance (fit_dominance)
  int iterations = 10;              ///< optimizer iterations per fit
  bool gain = false;                ///< apply each method's output gain (cross_validate_gain)
  double range_target = 0.9;        ///< the held-out range ratio the articulation aims at
  double articulation_cost = 0.2;   ///< the largest held-out RMSE cost of the articulation
  std::function<void(const std::string&)> progress;  ///< called before each fit
};

/// The learned dominance's exponent c, shared by every class or one per class, as the training
/// folds chose it (choose_dominance_exponent).
struct ExponentChoice {
  double rmse_shared = 0;     ///< held-out RMSE with c shared
  double rmse_per_class = 0;  ///< held-out RMSE with c per class
  bool per_class = false;     ///< per class only when it predicted the held-out blocks better
};

/// Choose the learned dominance's exponent by k-fold cross-validation over contiguous time
/// blocks: the dominance (its parameters and its solved keys) is refitted on the other folds
/// with c shared and with c per class, and each predicts the held-out fold. The per-class
/// exponent adds a parameter to each class; with little data it fits noise (docs/
/// evaluation.md), and this lets each model's own data say whether it carries.
template <class = void>
ExponentChoice choose_dominance_exponent(const std::vector<BlendPiece>& pieces,
                                         const ModelInfo& info, const Eigen::MatrixXd& prior,
                                         const Eigen::VectorXd& origin, DominanceFitOptions d,
                                         int folds = 4) {
  if (folds < 2) throw OptionError("choosing the dominance exponent: at least 2 folds");
  std::array<double, 2> se{};
  double cells = 0;
  for_each_fold(pieces, folds, [&](const auto& outside, const auto& inside) {
    for (std::size_t v = 0; v < 2; ++v) {
      d.per_class_c = v == 1;
      const DominanceFitResult r = fit_dominance(outside, info, prior, origin, d);
      for (const auto& p : inside) {
        const Eigen::MatrixXd pred = r.dominance.blend(dominance_samples(p, info), p.times)
                                         .apply(detail::sample_keys(p, r.keys), origin);
        se[v] += (pred - p.frames).squaredNorm();
        if (v == 0) cells += static_cast<double>(p.frames.size());
      }
    }
  });
  if (!(cells > 0))
    throw OptionError("choosing the dominance exponent: too little training data to fold");
  ExponentChoice c;
  c.rmse_shared = std::sqrt(se[0] / cells);
  c.rmse_per_class = std::sqrt(se[1] / cells);
  c.per_class = c.rmse_per_class < c.rmse_shared;
  return c;
}

struct BlendFit {
  std::vector<ModelInfo::Blend> blends;
  double ridge = 0;
  KeyRidgeSearch search;                   ///< empty when the ridge was given
  std::optional<ExponentChoice> exponent;  ///< when learned_c was Learn::by_folds
};

namespace detail {
/// A piece's linear blend (linear_blend of its samples at its frames).
inline BlendMatrix piece_linear_blend(const BlendPiece& p) {
  return linear_blend(p.sample_times, p.times);
}

/// The options of the learned dominance blend ("dominance"): the features o asks for; with
/// o.learned_c == Learn::by_folds the exponent per class or shared as the folds choose (the
/// choice into `exponent`).
template <class = void>
DominanceFitOptions learned_dominance_options(const std::vector<BlendPiece>& pieces,
                                              const ModelInfo& info, const Eigen::MatrixXd& means,
                                              const Eigen::VectorXd& origin, double ridge,
                                              const BlendFitOptions& o,
                                              std::optional<ExponentChoice>& exponent) {
  DominanceFitOptions learned;
  learned.per_class_c = o.learned_c == Learn::yes;
  learned.timing = o.learned_timing;
  learned.undershoot = o.learned_undershoot;
  if (o.learned_c == Learn::by_folds) {
    if (o.progress) o.progress("choosing the dominance exponent by cross-validation");
    DominanceFitOptions d = learned;
    d.key_ridge = ridge;
    d.shrink = o.shrink;
    d.iterations = o.iterations;
    exponent = choose_dominance_exponent(pieces, info, means, origin, d, o.folds);
    learned.per_class_c = exponent->per_class;
  }
  return learned;
}
}  // namespace detail

/// Fit every blending method of the table above on the dataset (phones moved by +lag); `info`
/// needs the phone-mean key shapes (phone_mean_key_shapes). Key shapes go through the training
/// PCA, like the phone means.
template <class = void>
BlendFit fit_blends(const Dataset& ds, double lag, const ModelInfo& info,
                    const BlendFitOptions& o = {}) {
  if (!info.key_shapes) throw OptionError("fitting blends: the model has no phone-mean keys");
  const auto& ks = *info.key_shapes;
  const std::vector<BlendPiece> pieces = blend_pieces(ds, lag);
  if (pieces.empty()) throw OptionError("fitting blends: no training piece has two samples");
  const Eigen::MatrixXd means = data_key_shapes(info);
  const Eigen::VectorXd& origin = ks.pca_mean;
  auto say = [&](const std::string& m) {
    if (o.progress) o.progress(m);
  };
  BlendFit fit;
  if (o.ridge > 0) {
    fit.ridge = o.ridge;
  } else {
    say("choosing the key-shape ridge by cross-validation");
    fit.search = choose_key_ridge(pieces, means, origin, o.folds);
    fit.ridge = fit.search.best;
  }
  const Eigen::RowVectorXd mu = origin.transpose();
  auto through_pca = [&](const Eigen::MatrixXd& k) -> Eigen::MatrixXd {
    return pca_reconstruct(ks, k.rowwise() - mu);
  };
  // each method's output gain, by cross-validation with the method's own blending
  auto fit_gain = [&](ModelInfo::Blend& bl, auto&& blend_of) {
    say("cross-validating the output gain of " + bl.name());
    GainFit g = cross_validate_gain(pieces, blend_of, means, origin, fit.ridge, o.folds,
                                    o.range_target, o.articulation_cost);
    if (!o.gain) {  // the keys as solved, articulated from the range ratio they keep
      g.gain.setOnes();
      g.range_ratio = g.solved_range_ratio;
      g.articulation = g.solved_articulation;
    }
    bl.gain = g.gain;
    bl.articulation = g.articulation;
    bl.keys = scale_about(bl.keys, origin, g.gain);
  };
  {
    say("solving key shapes for linear blending");
    std::vector<BlendMatrix> w;
    for (const auto& p : pieces) w.push_back(detail::piece_linear_blend(p));
    ModelInfo::Blend lin;
    lin.method = BlendMethod::linear;
    lin.linear = true;
    lin.keys = through_pca(solve_blend_keys(pieces, w, means, origin, fit.ridge));
    fit_gain(lin, detail::piece_linear_blend);
    fit.blends.push_back(std::move(lin));
  }
  auto dominance = [&](BlendMethod method, DominanceFitOptions d) {
    say("fitting " + std::string(blend_method_name(method)));
    d.key_ridge = fit.ridge;
    d.shrink = o.shrink;
    d.iterations = o.iterations;
    const DominanceFitResult r = fit_dominance(pieces, info, means, origin, d);
    ModelInfo::Blend bl;
    bl.method = method;
    bl.dominance = r.dominance;
    bl.keys = through_pca(r.keys);
    fit_gain(bl, [&](const BlendPiece& p) {
      return r.dominance.blend(dominance_samples(p, info), p.times);
    });
    fit.blends.push_back(std::move(bl));
  };
  DominanceFitOptions shared;
  shared.per_class = false;
  dominance(BlendMethod::cohen_massaro_shared, shared);
  dominance(BlendMethod::cohen_massaro, DominanceFitOptions{});
  if (o.learned) {
    const DominanceFitOptions learned =
        detail::learned_dominance_options(pieces, info, means, origin, fit.ridge, o, fit.exponent);
    if (learned.per_class_c || learned.timing || learned.undershoot) {
      dominance(BlendMethod::dominance, learned);
    } else {  // nothing beyond per-class alpha and theta: the full-strength fit itself
      ModelInfo::Blend bl = fit.blends.back();
      bl.method = BlendMethod::dominance;
      fit.blends.push_back(std::move(bl));
    }
  }
  return fit;
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_LEARN template PieceSplit split_pieces<>(const std::vector<BlendPiece>&, double,
                                                           double);
COART_PRECOMPILED_LEARN template ExponentChoice choose_dominance_exponent<>(
    const std::vector<BlendPiece>&, const ModelInfo&, const Eigen::MatrixXd&,
    const Eigen::VectorXd&, DominanceFitOptions, int);
COART_PRECOMPILED_LEARN template BlendFit fit_blends<>(const Dataset&, double, const ModelInfo&,
                                                       const BlendFitOptions&);
#endif
}  // namespace coart
