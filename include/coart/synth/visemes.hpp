#pragma once
/// \file visemes.hpp
/// Oculus viseme weights for a rig whose morph targets are the 15 Oculus visemes (Ready Player Me,
/// TalkingHead: `viseme_sil`, `viseme_PP`, ... `viseme_U`; or Oculus' own `sil PP ... ou`).
///
/// blend_visemes(): the weights of a synthesized animation come from its blend, not from a fit.
/// Every frame blends per-phone key shapes with weights (synth/synthesize.hpp's Animation keeps
/// them); a viseme's weight is the sum of the blend weights of its phones (VisemeMap::oculus15()
/// over ARPAbet: PP = P + B + M), negative sums read as 0, a frame whose weights sum above 1
/// scaled down to 1, and `viseme_sil` takes the rest, so that the 15 weights of every frame are
/// in [0, 1] and sum to 1, silence reads sil = 1, and at a phone's midpoint its own viseme weighs
/// most wherever the blend gives the phone the most weight.
///
///     const auto v = coart::blend_visemes(animation, model.info.phones);
///     // v.weights: #frames by 15, columns named v.names (oculus_viseme_targets)
///
/// fit_visemes(): for curves with no blend behind them (a capture), weights fitted to the channel
/// values. Each viseme's key shape is the model's phone-mean key shape of that viseme class (the
/// phone means of its phones, weighted by their training counts, through the training PCA: the
/// shapes data_key_shapes() gives). Every frame y (#C channel values, about the rig's neutral 0)
/// is fitted as a non-negative blend of the 14 speech visemes' key shapes, by exact NNLS
/// (core/nnls.hpp): y ~ sum_v w_v k_v, w_v >= 0; `viseme_sil` takes what is left,
/// max(0, 1 - sum_v w_v). The fit's reconstruction RMSE against the curves it came from is
/// returned.
///
///     const auto keys = coart::oculus_viseme_keys(model.info);
///     const auto fit = coart::fit_visemes(keys, capture.channels, capture.values);

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/model/data_key_shapes.hpp>
#include <coart/phone/phone_set.hpp>
#include <coart/phone/viseme_map.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

/// Viseme weights per frame.
struct VisemeWeights {
  std::vector<std::string> names;  ///< oculus_viseme_targets
  Eigen::MatrixXd weights;         ///< #frames by 15, each in [0, 1], each row summing to 1
};

/// The Oculus viseme class of each of `phones` (names of ARPAbet phones, stress digits and case
/// ignored). OptionError naming a phone that is not an ARPAbet phone.
COART_FUNCTION std::vector<VisemeId> oculus_viseme_classes(std::span<const std::string> phones);

/// The Oculus viseme weights of an animation from its blend weights (the file comment): `a` has
/// `times`, `weight_begin` and `weights` as synthesize()'s Animation and AnimationOf<K>;
/// `phones` names the key set's phones its weights index (the model's phones).
template <class A>
VisemeWeights blend_visemes(const A& a, std::span<const std::string> phones) {
  const std::vector<VisemeId> cls = oculus_viseme_classes(phones);
  const auto frames = static_cast<Eigen::Index>(a.times.size());
  if (a.weight_begin.size() != a.times.size() + 1)
    throw DimensionError("visemes: the animation has no blend weights for each frame");
  VisemeWeights v;
  v.names.assign(oculus_viseme_targets.begin(), oculus_viseme_targets.end());
  v.weights = Eigen::MatrixXd::Zero(frames, 15);
  for (Eigen::Index f = 0; f < frames; ++f) {
    auto row = v.weights.row(f);
    const auto b = a.weight_begin[static_cast<std::size_t>(f)];
    const auto e = a.weight_begin[static_cast<std::size_t>(f) + 1];
    for (auto k = b; k < e; ++k) {
      const auto& w = a.weights[k];
      if (w.phone >= cls.size())
        throw DimensionError("visemes: frame " + std::to_string(f) + " weighs key " +
                             std::to_string(w.phone) + " of " + std::to_string(cls.size()));
      row[cls[w.phone]] += w.weight;
    }
    row = row.cwiseMax(0.0);
    if (!row.allFinite())
      throw NumericError("visemes: frame " + std::to_string(f) + " is not finite");
    const double sum = row.sum();
    if (sum > 1) row /= sum;
    row[0] = std::clamp(1.0 - row.tail(14).sum(), 0.0, 1.0);
  }
  return v;
}

/// The key shape of each Oculus viseme in the model's channels: 15 by #C, row v for
/// oculus_viseme_targets[v].
struct VisemeKeys {
  std::vector<std::string> names;     ///< oculus_viseme_targets
  std::vector<std::string> channels;  ///< #C
  Eigen::MatrixXd keys;               ///< 15 by #C
};

/// The model's phone-mean key shape of each Oculus viseme class. OptionError when the model has
/// no key shapes or its classes are not the Oculus 15.
COART_FUNCTION VisemeKeys oculus_viseme_keys(const ModelInfo& info);

/// Viseme weights per frame and how well they reconstruct the curves.
struct VisemeFit {
  std::vector<std::string> names;  ///< the visemes, as VisemeKeys::names
  Eigen::MatrixXd weights;         ///< #frames by 15
  double rmse = 0;  ///< RMS over frames and channels of curves - sum_v w_v k_v (sil excluded)
  double rms = 0;   ///< RMS of the curves themselves, for scale
};

/// Fit each frame of `values` (#frames by channels named `channels`, which must include every
/// channel of the keys) as described in the file comment.
COART_FUNCTION VisemeFit fit_visemes(const VisemeKeys& k, const std::vector<std::string>& channels,
                                     const Eigen::MatrixXd& values);

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/synth/visemes.cpp>
#endif
