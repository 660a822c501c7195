#pragma once
/// \file sample_keys.hpp
/// SampleKeys<K>: the key shapes of a synthesis' samples, one per phone occurrence, about the
/// key set's origin; what the renderer blends. Each sample holds gain * (key - origin) (its
/// phone's emphasis and its override applied); a frame is origin + sum_m w_m * sample_m, clamped
/// to the key set's range. Weights that do not sum to 1 therefore move toward the origin, for
/// every key-shape type: no code outside this class adds the origin.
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
                "coart: SampleKeys<K>: K IS_NOT_A_KEY_SHAPE: specialize coart::KeyShapeTraits<K> "
                "(Scalar, coeffs, zero_like), or adapt K with BOOST_HANA_DEFINE_STRUCT using one "
                "floating-point member type");

 public:
  /// Keeps a reference to `set`: it must outlive the samples.
  explicit SampleKeys(const KeySetOf<K>& set) : set_(&set) {
    if (set.phone_keys.empty()) throw DimensionError(set.source + ": no key shapes");
    set.sample_key(0, nullptr, silence_);
    scratch_ = silence_;
  }

  /// Add the next sample: phone p's key, with `o` (replaced coefficients, a gain) when given.
  void add(PhoneId p, const KeyOverrideOf<K>* o = nullptr) {
    if (p >= set_->phone_keys.size())
      throw DimensionError(set_->source + ": phone id " + std::to_string(p) +
                           " beyond the key set's " + std::to_string(set_->phone_keys.size()));
    K k = silence_;
    set_->sample_key(p, o, k);
    keys_.push_back(std::move(k));
    ptrs_.push_back(&keys_.back());
    phones_.push_back(p);
    gains_.push_back(set_->gain.empty() ? 1.0 : set_->gain[p] * (o ? o->gain : 1.0));
  }

  std::size_t size() const { return keys_.size(); }
  PhoneId phone(std::size_t i) const { return phones_[i]; }
  const KeySetOf<K>& key_set() const { return *set_; }

  /// The frame blended by renderer weights `b` (count, sample[], weight[]; count 0 = silence)
  /// into `out`: origin + sum_m w_m * sample_m, clamped. No allocation.
  template <class Weights>
  void frame(const Weights& b, K& out) const {
    using T = KeyShapeTraits<K>;
    if (b.count == 0) {
      T::coeffs(scratch_) = T::coeffs(silence_);
    } else {
      std::array<const K*, std::tuple_size_v<decltype(b.sample)>> k{};
      for (int m = 0; m < b.count; ++m)
        k[static_cast<std::size_t>(m)] =
            ptrs_[static_cast<std::size_t>(b.sample[static_cast<std::size_t>(m)])];
      blend(std::span<const double>(b.weight.data(), static_cast<std::size_t>(b.count)),
            std::span<const K* const>(k.data(), static_cast<std::size_t>(b.count)), scratch_);
    }
    T::coeffs(out) = T::coeffs(scratch_) + T::coeffs(set_->origin);
    set_->clamp(out);
  }

  /// The frame of sparse sample weights (sample index, weight) into `out`, clamped.
  void frame(std::span<const std::uint32_t> sample, std::span<const double> weight, K& out) const {
    using T = KeyShapeTraits<K>;
    using Scalar = typename T::Scalar;
    auto v = T::coeffs(out);
    v = T::coeffs(set_->origin);
    for (std::size_t k = 0; k < sample.size(); ++k)
      v += static_cast<Scalar>(weight[k]) * T::coeffs(*ptrs_[sample[k]]);
    set_->clamp(out);
  }

  /// The silence frame (the key set's phone 0) into `out`.
  void silence(K& out) const {
    using T = KeyShapeTraits<K>;
    T::coeffs(out) = T::coeffs(silence_) + T::coeffs(set_->origin);
    set_->clamp(out);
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
  std::deque<K> keys_;  ///< stable addresses as samples are added
  std::vector<const K*> ptrs_;
  std::vector<PhoneId> phones_;
  std::vector<double> gains_;
  K silence_{};
  mutable K scratch_{};
};

}  // namespace coart
