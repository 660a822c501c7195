#pragma once
/// \file visemes.hpp
/// Oculus viseme weights from channel curves: a rig whose morph targets are the 15 Oculus
/// visemes (Ready Player Me, TalkingHead: `viseme_sil`, `viseme_PP`, ... `viseme_U`) is driven by
/// weights fitted to the model's output.
///
/// Each viseme's key shape is the model's phone-mean key shape of that viseme class (the phone
/// means of its phones, weighted by their training counts, through the training PCA: the shapes
/// data_key_shapes() gives). Every frame y (#C channel values, about the rig's neutral 0) is
/// fitted as a non-negative blend of the 14 speech visemes' key shapes, by exact NNLS
/// (core/nnls.hpp): y ~ sum_v w_v k_v, w_v >= 0; `viseme_sil` takes what is left,
/// max(0, 1 - sum_v w_v), so silence reads as sil = 1 and the weights of a frame sum to at least 1.
/// The fit's reconstruction RMSE against the curves it came from is returned.
///
///     const auto keys = coart::oculus_viseme_keys(model.info);
///     const auto fit = coart::fit_visemes(keys, animation.channels, animation.values);
///     // fit.weights: #frames by 15, columns named fit.names; fit.rmse

#include <coart/core/error.hpp>
#include <coart/core/nnls.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/model/data_key_shapes.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

/// The Oculus 15 visemes as Ready Player Me and TalkingHead name their morph targets, in the
/// order of VisemeMap::oculus15() (sil PP FF TH DD kk CH SS nn RR aa E ih oh ou).
inline constexpr std::array<std::string_view, 15> oculus_viseme_targets = {
    "viseme_sil", "viseme_PP", "viseme_FF", "viseme_TH", "viseme_DD",
    "viseme_kk",  "viseme_CH", "viseme_SS", "viseme_nn", "viseme_RR",
    "viseme_aa",  "viseme_E",  "viseme_I",  "viseme_O",  "viseme_U"};

/// The key shape of each Oculus viseme in the model's channels: 15 by #C, row v for
/// oculus_viseme_targets[v].
struct VisemeKeys {
  std::vector<std::string> names;     ///< oculus_viseme_targets
  std::vector<std::string> channels;  ///< #C
  Eigen::MatrixXd keys;               ///< 15 by #C
};

/// The model's phone-mean key shape of each Oculus viseme class. OptionError when the model has
/// no key shapes or its classes are not the Oculus 15.
template <class = void>
VisemeKeys oculus_viseme_keys(const ModelInfo& info) {
  if (!info.key_shapes) throw OptionError("visemes: the model has no key shapes (phone means)");
  const auto& oculus = VisemeMap::oculus15().class_names();
  bool same = info.classes.size() == oculus.size();
  for (std::size_t v = 0; same && v < oculus.size(); ++v) same = info.classes[v] == oculus[v];
  if (!same) throw OptionError("visemes: the model's viseme classes are not the Oculus 15");
  const Eigen::MatrixXd phone_keys = data_key_shapes(info);
  const auto& counts = info.key_shapes->counts;
  VisemeKeys k;
  k.names.assign(oculus_viseme_targets.begin(), oculus_viseme_targets.end());
  k.channels = info.key_shapes->channels;
  k.keys = Eigen::MatrixXd::Zero(15, phone_keys.cols());
  for (Eigen::Index v = 0; v < 15; ++v) {
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(phone_keys.cols()), plain = sum;
    double n = 0, m = 0;
    for (Eigen::Index p = 0; p < phone_keys.rows(); ++p) {
      if (info.class_of.at(static_cast<std::size_t>(p)) != v) continue;
      const double c = counts.at(static_cast<std::size_t>(p));
      sum += c * phone_keys.row(p);
      plain += phone_keys.row(p);
      n += c;
      m += 1;
    }
    k.keys.row(v) = n > 0   ? Eigen::RowVectorXd(sum / n)
                    : m > 0 ? Eigen::RowVectorXd(plain / m)
                            : sum;
  }
  return k;
}

/// Viseme weights per frame and how well they reconstruct the curves.
struct VisemeFit {
  std::vector<std::string> names;  ///< the visemes, as VisemeKeys::names
  Eigen::MatrixXd weights;         ///< #frames by 15
  double rmse = 0;  ///< RMS over frames and channels of curves - sum_v w_v k_v (sil excluded)
  double rms = 0;   ///< RMS of the curves themselves, for scale
};

/// Fit each frame of `values` (#frames by channels named `channels`, which must include every
/// channel of the keys) as described in the file comment.
template <class = void>
VisemeFit fit_visemes(const VisemeKeys& k, const std::vector<std::string>& channels,
                      const Eigen::MatrixXd& values) {
  constexpr int V = 14;  // the speech visemes; sil takes the rest
  if (k.keys.rows() != V + 1 || k.keys.cols() != static_cast<Eigen::Index>(k.channels.size()))
    throw DimensionError("visemes: the key shapes are not 15 by #channels");
  if (values.cols() != static_cast<Eigen::Index>(channels.size()))
    throw DimensionError("visemes: the values are not #frames by #channels");
  std::vector<Eigen::Index> col(k.channels.size());
  for (std::size_t c = 0; c < k.channels.size(); ++c) {
    Eigen::Index found = -1;
    for (std::size_t d = 0; d < channels.size() && found < 0; ++d)
      if (channels[d] == k.channels[c]) found = static_cast<Eigen::Index>(d);
    if (found < 0)
      throw OptionError("visemes: the curves have no channel '" + k.channels[c] +
                        "' of the model's key shapes");
    col[c] = found;
  }
  const auto nc = static_cast<Eigen::Index>(col.size());
  const Eigen::Matrix<double, Eigen::Dynamic, V> a = k.keys.bottomRows(V).transpose();  // #C by 14
  const Eigen::Matrix<double, V, V> g = a.transpose() * a;
  VisemeFit fit;
  fit.names = k.names;
  fit.weights = Eigen::MatrixXd::Zero(values.rows(), V + 1);
  double err = 0, mag = 0;
  Eigen::VectorXd y(nc);
  for (Eigen::Index f = 0; f < values.rows(); ++f) {
    for (Eigen::Index c = 0; c < nc; ++c) y[c] = values(f, col[static_cast<std::size_t>(c)]);
    if (!y.allFinite())
      throw NumericError("visemes: frame " + std::to_string(f) + " is not finite");
    const Eigen::Matrix<double, V, 1> rhs = a.transpose() * y;
    const auto r = nnls_gram<V, double>(g, rhs, y.squaredNorm());
    fit.weights.block(f, 1, 1, V) = r.x.transpose();
    fit.weights(f, 0) = std::max(0.0, 1.0 - r.x.sum());
    err += (a * r.x - y).squaredNorm();
    mag += y.squaredNorm();
  }
  const double n = static_cast<double>(values.rows() * nc);
  fit.rmse = n > 0 ? std::sqrt(err / n) : 0;
  fit.rms = n > 0 ? std::sqrt(mag / n) : 0;
  return fit;
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_SYNTH template VisemeKeys oculus_viseme_keys<>(const ModelInfo&);
COART_PRECOMPILED_SYNTH template VisemeFit fit_visemes<>(const VisemeKeys&,
                                                         const std::vector<std::string>&,
                                                         const Eigen::MatrixXd&);
#endif
}  // namespace coart
