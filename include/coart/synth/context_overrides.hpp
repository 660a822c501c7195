#pragma once
/// \file context_overrides.hpp
/// Context-dependent keys in a synthesis: each phone occurrence whose context the model knows
/// (model/context_keys.hpp) gets an override (KeyOverride) holding its key moved by the context
/// offset, so every method and every key-shape type downstream blends it like any other key.
///
///     auto ov = coart::context_overrides(keys, model.info.key_shapes->context, phones);
///     auto anim = coart::synthesize(model, phones, keys, options, ov);
///
/// The key set must be in the model's key-shape channels (KeySet::from_model). `gain` (#C, or
/// empty) scales the offsets as KeySet::articulate scaled the keys. Silences keep their key
/// (the rest pose).

#include <coart/model/context_keys.hpp>
#include <coart/phone/alignment.hpp>
#include <coart/phone/phone_set.hpp>
#include <coart/synth/key_set.hpp>

#include <vector>

namespace coart {

template <class = void>
std::vector<KeyOverride> context_overrides(const KeySet& keys, const ContextKeys& context,
                                           const PhoneSequence& phones,
                                           const Eigen::VectorXd& gain = {}) {
  std::vector<KeyOverride> out;
  if (context.empty()) return out;
  const Eigen::Index C = keys.phone_keys.cols();
  if (context.channels() != C || (gain.size() != 0 && gain.size() != C))
    throw DimensionError(keys.source + ": context keys of " + std::to_string(context.channels()) +
                         " channels for a key set of " + std::to_string(C));
  std::vector<PhoneId> ids;
  for (const auto& p : phones.phones) ids.push_back(p.id);
  const Eigen::MatrixXd offsets = context.sample_offsets(ids, PhoneSet::silence());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    if (ids[i] == PhoneSet::silence() || ids[i] >= keys.phone_keys.rows() ||
        offsets.row(row).isZero())
      continue;
    Eigen::VectorXd d = offsets.row(row).transpose();
    if (gain.size() == C) d = d.cwiseProduct(gain);
    out.push_back({i, keys.phone_keys.row(ids[i]).transpose() + d, 1.0});
  }
  return out;
}

}  // namespace coart
