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

#include <Eigen/Core>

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
COART_FUNCTION DominanceSamples dominance_samples(const BlendPiece& p, const ModelInfo& info);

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

/// Fit on `pieces` (#phones by #C `keys` in channel space, about `origin`).
COART_FUNCTION DominanceFitResult fit_dominance(const std::vector<BlendPiece>& pieces,
                                                const ModelInfo& info, const Eigen::MatrixXd& keys,
                                                const Eigen::VectorXd& origin,
                                                const DominanceFitOptions& o = {});
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/fit_dominance.cpp>
#endif
