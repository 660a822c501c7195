#pragma once
/// \file sample_keys.hpp
/// SampleKeys<K>: the key shapes of a synthesis' samples, one per phone occurrence, about the
/// key set's origin; what the renderer blends. Each sample holds gain * (key - origin) (its
/// phone's emphasis and its override applied; the samples of a phone without an override share
/// one such key, made on its first use); a frame is origin + sum_m w_m * sample_m, in one pass
/// that writes each coefficient once, clamped to the key set's range. Weights that do not sum to
/// 1 therefore move toward the origin, for every key-shape type: no code outside this class adds
/// the origin.
///
///     coart::SampleKeys<Mouth> samples(mouth_keys);            // a KeySetOf<Mouth>
///     for (const auto& p : phones.phones) samples.add(p.id);   // one sample per phone
///     renderer.frame(plan, samples, t, out);                   // out: a Mouth
///
/// synthesize() and Stream do this for you; use SampleKeys with a Renderer of your own plan.

#include <coart/core/concepts.hpp>
#include <coart/core/error.hpp>
#include <coart/synth/key_set.hpp>

#include <array>
#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <vector>

namespace coart {

/// One blend weight of a frame: the key of `phone` (the key set's row) times `weight` (gains
/// included), about the origin.
struct KeyWeight {
  PhoneId phone = 0;
  float weight = 0;
};

template <class K>
class SampleKeys {
  static_assert(KeyShape<K>,
                "coart: SampleKeys<K>: K IS_NOT_A_KEY_SHAPE: make K default-constructible and "
                "copyable, and specialize coart::KeyShapeTraits<K> (Scalar, coeffs, zero_like) "
                "or adapt K with BOOST_HANA_DEFINE_STRUCT using one floating-point member type");

 public:
  /// Keeps a reference to `set`: it must outlive the samples.
  explicit SampleKeys(const KeySetOf<K>& set) : set_(&set), clamp_(set.frame_clamp()) {
    if (set.size() == 0) throw DimensionError(set.source + ": no key shapes");
    phone_keys_.assign(set.size(), nullptr);
    silence_ = &make_key(0, nullptr);
  }
  /// A temporary key set would dangle: samples of a key set made in the call do not compile.
  explicit SampleKeys(const KeySetOf<K>&& the_key_set_must_outlive_the_samples) = delete;
  // The samples point into their own keys: moved, not copied.
  SampleKeys(SampleKeys&&) = default;
  SampleKeys& operator=(SampleKeys&&) = default;
  SampleKeys(const SampleKeys&) = delete;
  SampleKeys& operator=(const SampleKeys&) = delete;

  /// Add the next sample: phone p's key, with `o` (replaced coefficients, a gain) when given.
  /// The samples of a phone without an override share one key, made on the phone's first use.
  void add(PhoneId p, const KeyOverrideOf<K>* o = nullptr) {
    if (p >= set_->size())
      throw DimensionError(set_->source + ": phone id " + std::to_string(p) +
                           " beyond the key set's " + std::to_string(set_->size()));
    ptrs_.push_back(&make_key(p, o));
    phones_.push_back(p);
    gains_.push_back(set_->gain.empty() ? 1.0 : set_->gain[p] * (o ? o->gain : 1.0));
  }

  std::size_t size() const { return ptrs_.size(); }
  PhoneId phone(std::size_t i) const { return phones_[i]; }
  const KeySetOf<K>& key_set() const { return *set_; }

  /// The frame blended by renderer weights `b` (count, sample[], weight[]; count 0 = silence)
  /// into `out`: origin + sum_m w_m * sample_m in one pass that reads each key once and writes
  /// each coefficient of `out` once, then clamped (when the key set has a range). The sum is
  /// that of blend(), the origin added last. No allocation. Throws DimensionError when `out`
  /// does not have the origin's size.
  template <class Weights>
  void frame(const Weights& b, K& out) const {
    using T = KeyShapeTraits<K>;
    using Scalar = typename T::Scalar;
    constexpr int max = static_cast<int>(std::tuple_size_v<decltype(b.sample)>);
    auto o = T::coeffs(out);
    const auto z = T::coeffs(set_->origin);
    if (o.size() != z.size()) [[unlikely]]
      wrong_size(o.size());
    auto c = [&](int m) {
      return T::coeffs(*ptrs_[static_cast<std::size_t>(b.sample[static_cast<std::size_t>(m)])]);
    };
    auto w = [&](int m) { return static_cast<Scalar>(b.weight[static_cast<std::size_t>(m)]); };
    // One expression per count up to the weights' capacity, each one pass over memory (Eigen
    // fuses it); beyond four samples the rest are added in further passes.
    switch (b.count) {
      case 0: o = T::coeffs(*silence_) + z; break;
      case 1: o = w(0) * c(0) + z; break;
      case 2:
        if constexpr (max >= 2) o = (w(0) * c(0) + w(1) * c(1)) + z;
        break;
      case 3:
        if constexpr (max >= 3) o = (w(0) * c(0) + w(1) * c(1) + w(2) * c(2)) + z;
        break;
      case 4:
        if constexpr (max >= 4) o = (w(0) * c(0) + w(1) * c(1) + w(2) * c(2) + w(3) * c(3)) + z;
        break;
      default:
        if constexpr (max > 4) {
          o = w(0) * c(0) + w(1) * c(1) + w(2) * c(2) + w(3) * c(3);
          for (int m = 4; m < b.count; ++m) o += w(m) * c(m);
          o += z;
        }
    }
    clamp_.apply(o);
  }

  /// The frame of sparse sample weights (sample index, weight) into `out`, clamped.
  void frame(std::span<const std::uint32_t> sample, std::span<const double> weight, K& out) const {
    using T = KeyShapeTraits<K>;
    using Scalar = typename T::Scalar;
    auto v = T::coeffs(out);
    v = T::coeffs(set_->origin);
    for (std::size_t k = 0; k < sample.size(); ++k)
      v += static_cast<Scalar>(weight[k]) * T::coeffs(*ptrs_[sample[k]]);
    clamp_.apply(v);
  }

  /// The silence frame (the key set's phone 0) into `out`.
  void silence(K& out) const {
    using T = KeyShapeTraits<K>;
    auto v = T::coeffs(out);
    v = T::coeffs(*silence_) + T::coeffs(set_->origin);
    clamp_.apply(v);
  }

  /// The weights of a blend (renderer weights, or sparse sample weights) per phone, gains
  /// included, appended to `out`.
  template <class Weights>
  void weights(const Weights& b, std::vector<KeyWeight>& out) const {
    const std::size_t first = out.size();
    for (int m = 0; m < b.count; ++m)
      add_weight(static_cast<std::size_t>(b.sample[static_cast<std::size_t>(m)]),
                 b.weight[static_cast<std::size_t>(m)], first, out);
  }
  void weights(std::span<const std::uint32_t> sample, std::span<const double> weight,
               std::vector<KeyWeight>& out) const {
    const std::size_t first = out.size();
    for (std::size_t k = 0; k < sample.size(); ++k) add_weight(sample[k], weight[k], first, out);
  }

 private:
  /// The key of phone p at one occurrence (about the origin, gains applied): the phone's shared
  /// key when there is no override (made on first use), else a key of its own.
  const K& make_key(PhoneId p, const KeyOverrideOf<K>* o) {
    using T = KeyShapeTraits<K>;
    if (!o && phone_keys_[p]) return *phone_keys_[p];
    const auto size = KeyStorage<K>::coeffs(set_->phone_keys, p).size();
    if (size != T::coeffs(set_->origin).size())
      throw DimensionError(set_->source + ": the key of phone " + std::to_string(p) + " has " +
                           std::to_string(size) + " coefficients, the origin " +
                           std::to_string(T::coeffs(set_->origin).size()));
    keys_.emplace_back(set_->origin);
    set_->sample_key(p, o, keys_.back());
    if (!o) phone_keys_[p] = &keys_.back();
    return keys_.back();
  }

  [[noreturn]] void wrong_size(Eigen::Index size) const {
    throw DimensionError(set_->source + ": a frame of " + std::to_string(size) +
                         " coefficients for keys of " +
                         std::to_string(KeyShapeTraits<K>::coeffs(set_->origin).size()));
  }

  void add_weight(std::size_t s, double weight, std::size_t first,
                  std::vector<KeyWeight>& out) const {
    const auto w = static_cast<float>(weight * gains_[s]);
    for (std::size_t k = first; k < out.size(); ++k)
      if (out[k].phone == phones_[s]) {
        out[k].weight += w;
        return;
      }
    out.push_back({phones_[s], w});
  }

  const KeySetOf<K>* set_;
  FrameClamp<typename KeyShapeTraits<K>::Scalar> clamp_;  ///< the key set's, made once
  std::deque<K> keys_;                ///< the distinct keys, stable addresses as they are added
  std::vector<const K*> phone_keys_;  ///< per phone, its shared key once made (no override)
  std::vector<const K*> ptrs_;        ///< per sample, its key
  std::vector<PhoneId> phones_;
  std::vector<double> gains_;
  const K* silence_ = nullptr;  ///< phone 0's key
};

}  // namespace coart
