// The bodies of coart/synth/key_set.hpp (core/precompiled.hpp).
#include <coart/synth/key_set.hpp>

namespace coart {

template <class K>
COART_FUNCTION_BODY KeySetOf<K> KeySetOf<K>::from_model(
    const ModelInfo& info, Kind kind,
    const std::string& blend) requires std::same_as<K, Eigen::VectorXd> {
  if (!info.key_shapes)
    throw OptionError("the model has no key shapes: give a key-shape file (--keys FILE)");
  const auto& ks = *info.key_shapes;
  KeySetOf s;
  s.channels = ks.channels;
  s.phones = info.phones;
  const auto* b = blend.empty() ? nullptr : info.find_blend(blend);
  const bool for_blend = kind == Kind::solved && b && b->keys.size() > 0;
  const bool solved = kind == Kind::solved && (for_blend || has_solved(info));
  s.phone_keys = for_blend ? b->keys : solved ? ks.solved : data_key_shapes(info);
  s.origin = ks.pca_mean;
  s.lo = ks.lo;
  s.hi = ks.hi;
  s.gain.assign(info.phones.size(), 1.0);
  s.source = for_blend ? "the model's key shapes solved for " + blend
             : solved  ? "the model's solved key shapes"
                       : "the model's phone means";
  return s;
}

#ifdef COART_PRECOMPILED
template KeySet KeySet::from_model(const ModelInfo&, KeyKind, const std::string&);
#endif
}  // namespace coart
