#pragma once
/// \file recommended.hpp
/// recommended(info, request): the synthesis settings `coart synth`, `say` and `animate` use by
/// default for a model, decided from what its file carries: which method blends the keys (the
/// learned dominance blend when the model has one, else the paper's n-gram curves), which keys
/// (solved for that blending when the model has them, else the phone means), the articulation
/// gain calibrated for the dominance blend's keys, whether silence holds the neutral face (all
/// channels zero: blendshape weights and face parameters, not marker positions), whether keys are
/// kept inside the bundled distinct shape bounds (ARKit weights), and whether the model's
/// context-dependent keys are used. What the user fixed in `request` wins.
///
///     const coart::SynthSettings s = coart::recommended(model.info);
///     coart::KeySet keys = coart::KeySet::from_model(model.info, s.keys,
///                                                    s.dominance ? "dominance" : "");
///     const auto n = static_cast<Eigen::Index>(keys.channels.size());
///     if (s.articulation != 1) keys.articulate(Eigen::VectorXd::Constant(n, s.articulation));
///     if (s.zero_rest) keys.set_rest(Eigen::VectorXd::Zero(n));
///     coart::SynthOptions o;
///     if (s.dominance) o.dominance = s.dominance->dominance;
///     auto anim = coart::synthesize(model, phones, keys, o);

#include <coart/model/model.hpp>
#include <coart/synth/key_set.hpp>

#include <optional>
#include <string>
#include <vector>

namespace coart {

/// How synthesis blends the keys: the paper's n-gram curves, or the model's learned dominance
/// blend (ModelBundle::blend(BlendMethod::dominance)).
enum class SynthMethod { ngram, dominance };

/// What the user fixed; the rest recommended() decides.
struct SynthRequest {
  /// The paper's method: the n-gram curves unless `method` says otherwise, the phone means, no
  /// articulation and no context keys.
  bool paper = false;
  std::optional<SynthMethod> method;  ///< empty: dominance when the model has it (and not paper)
  /// Where the keys come from: the model (its solved keys when it has them), the model's phone
  /// means, or elsewhere (a key-set file: no articulation, rest, bounds or context chosen for it).
  enum class Keys { model, means, other } keys = Keys::model;
};

/// The settings synthesis uses.
struct SynthSettings {
  SynthMethod method = SynthMethod::ngram;
  /// The model's dominance blend when `method` is dominance and the model has one, else nullptr
  /// (points into the ModelBundle given).
  const ModelInfo::Blend* dominance = nullptr;
  KeySet::Kind keys = KeySet::Kind::solved;  ///< for keys from the model
  /// The articulation gain about the origin: the dominance blend's calibrated one for its keys
  /// from the model (ModelBundle::Blend::articulation), else 1.
  double articulation = 1;
  bool zero_rest = false;        ///< silence holds all-zero channels (zero_is_rest)
  bool distinct_shapes = false;  ///< keys clamped into the bundled distinct shape bounds
  bool context_keys = false;     ///< the model's context-dependent key offsets
};

/// Do all-zero channel values mean the neutral face (blendshape weights, FLAME parameters), so
/// that silence can hold them? By the names: every channel starts jaw, mouth, cheek, expr or
/// tongue, and none is a point coordinate (`x.y` but `jaw.x`). Not for markers or EMA coils.
inline bool zero_is_rest(const std::vector<std::string>& channels) {
  for (const auto& c : channels) {
    const bool blendshape = c.rfind("jaw", 0) == 0 || c.rfind("mouth", 0) == 0 ||
                            c.rfind("cheek", 0) == 0 || c.rfind("expr", 0) == 0 ||
                            c.rfind("tongue", 0) == 0;
    const bool point = c.size() > 2 && c[c.size() - 2] == '.' && c.rfind("jaw.", 0) != 0;
    if (!blendshape || point) return false;
  }
  return !channels.empty();
}

/// The settings for synthesis with the model whose bundle is `info` (see the file comment). A
/// dominance method asked for and missing from the model gives `dominance` nullptr: the caller
/// decides whether that is an error.
inline SynthSettings recommended(const ModelBundle& info, const SynthRequest& r = {}) {
  SynthSettings s;
  s.method = r.method                                         ? *r.method
             : !r.paper && info.blend(BlendMethod::dominance) ? SynthMethod::dominance
                                                              : SynthMethod::ngram;
  if (s.method == SynthMethod::dominance) s.dominance = info.blend(BlendMethod::dominance);
  const bool model_keys = r.keys == SynthRequest::Keys::model;
  s.keys =
      r.keys != SynthRequest::Keys::means && !r.paper ? KeySet::Kind::solved : KeySet::Kind::means;
  if (s.dominance && model_keys && !r.paper) s.articulation = s.dominance->articulation;
  const std::vector<std::string> none;
  const std::vector<std::string>& channels = info.key_shapes ? info.key_shapes->channels : none;
  s.zero_rest = model_keys && zero_is_rest(channels);
  s.distinct_shapes = model_keys && blendshape_weight_channels(channels);
  s.context_keys = model_keys && !r.paper && info.key_shapes && !info.key_shapes->context.empty();
  return s;
}

}  // namespace coart
