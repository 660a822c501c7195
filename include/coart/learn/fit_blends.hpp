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

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

namespace coart {

/// The pieces cut at [t0, t1): `inside` holds the samples and frames within, `outside` the parts
/// before and after (each a piece of its own when it keeps two samples or more).
struct PieceSplit {
  std::vector<BlendPiece> inside, outside;
};

/// `pieces` cut at [t0, t1) (PieceSplit).
COART_FUNCTION PieceSplit split_pieces(const std::vector<BlendPiece>& pieces, double t0, double t1);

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
COART_FUNCTION KeyRidgeSearch choose_key_ridge(const std::vector<BlendPiece>& pieces,
                                               const Eigen::MatrixXd& prior,
                                               const Eigen::VectorXd& origin, int folds = 4,
                                               std::vector<double> ridges = {3, 10, 30, 100, 300,
                                                                             1000, 3000});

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
COART_FUNCTION ExponentChoice choose_dominance_exponent(const std::vector<BlendPiece>& pieces,
                                                        const ModelInfo& info,
                                                        const Eigen::MatrixXd& prior,
                                                        const Eigen::VectorXd& origin,
                                                        DominanceFitOptions d, int folds = 4);

struct BlendFit {
  std::vector<ModelInfo::Blend> blends;
  double ridge = 0;
  KeyRidgeSearch search;                   ///< empty when the ridge was given
  std::optional<ExponentChoice> exponent;  ///< when learned_c was Learn::by_folds
};

/// Fit every blending method of the table above on the dataset (phones moved by +lag); `info`
/// needs the phone-mean key shapes (phone_mean_key_shapes). Key shapes go through the training
/// PCA, like the phone means.
COART_FUNCTION BlendFit fit_blends(const Dataset& ds, double lag, const ModelInfo& info,
                                   const BlendFitOptions& o = {});
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/fit_blends.cpp>
#endif
