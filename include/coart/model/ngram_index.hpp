#pragma once
/// \file ngram_index.hpp
/// NgramIndex<N, Value>: a flat open-addressing map from an n-gram key (std::array<PhoneId, N>)
/// to a 32-bit position, with an optional value kept beside the key (linear probing, load <= 1/2).
/// A lookup is a hash and one or two probes in a small array. It is the one index over n-gram
/// keys: NgramTable::find, the learner's buckets and the planner's errors (Value = double, so
/// that pricing a candidate reads the slot and not the table entry) all go through it.
///
/// Template parameters:
///   N      the n-gram order (the key's length)
///   Value  what each slot holds beside the key and the position; NgramIndexNoValue (the
///          default) takes no room
///
///     coart::NgramIndex<2, double> index;
///     index.insert({aa, k}, 0, 1, 0.25);        // key -> position 0, value 0.25; 1 key now
///     if (const auto* s = index.find_slot({aa, k})) use(s->index, s->value);
///     index.find({k, aa});                        // NgramIndex<2, double>::npos: absent

#include <coart/phone/phone_set.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace coart {

/// A 64-bit hash of an n-gram key: the ids packed (exact for N <= 4), then a multiplicative mix.
template <std::size_t N>
inline std::uint64_t ngram_hash(const std::array<PhoneId, N>& k) {
  std::uint64_t h = 0;
  for (std::size_t j = 0; j < N; ++j) h = (h << 16 | k[j]) ^ (j >= 4 ? h >> 29 : 0);
  h ^= h >> 31;
  return h * 0x9E3779B97F4A7C15ull;
}

/// The Value of an NgramIndex that keeps nothing beside its keys.
struct NgramIndexNoValue {};

template <int N, class Value = NgramIndexNoValue>
class NgramIndex {
 public:
  using Key = std::array<PhoneId, N>;
  /// The position find() returns for a key that is not in the index.
  static constexpr std::uint32_t npos = 0xFFFFFFFFu;
  struct Slot {
    [[no_unique_address]] Value value{};
    Key key{};
    std::uint32_t index = npos;  ///< npos: an empty slot
  };

  /// The position of k, or npos.
  std::uint32_t find(const Key& k) const {
    if (slots_.empty()) return npos;
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t s = slot_of(k);; s = (s + 1) & mask) {
      const Slot& x = slots_[s];
      if (x.index == npos || same(x.key, k)) return x.index;
    }
  }
  /// The slot of k (its position and value), or nullptr. The planner prices every candidate
  /// through it: its own loop, an empty slot tested first (the one shared with find() cost 6%
  /// more instructions in planning).
  const Slot* find_slot(const Key& k) const {
    if (slots_.empty()) return nullptr;
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t s = slot_of(k);; s = (s + 1) & mask) {
      const Slot& x = slots_[s];
      if (x.index == npos) return nullptr;
      if (same(x.key, k)) return &x;
    }
  }
  /// Add k -> index (k must be absent); `size` is the number of keys after it, for the growth.
  void insert(const Key& k, std::uint32_t index, std::size_t size, const Value& value = {}) {
    if (2 * size > slots_.size()) grow(2 * size);
    put({value, k, index});
  }
  /// The position of k, inserting `next` when absent (then `inserted` is set).
  std::uint32_t find_or_insert(const Key& k, std::uint32_t next, bool& inserted) {
    inserted = false;
    if (const std::uint32_t i = find(k); i != npos) return i;
    insert(k, next, static_cast<std::size_t>(next) + 1);
    inserted = true;
    return next;
  }
  /// Rebuild for key_of(i), i < n, key i -> i (with value value_of(i)).
  template <class KeyOf, class ValueOf>
  void rebuild(std::size_t n, KeyOf&& key_of, ValueOf&& value_of) {
    slots_.clear();
    grow(2 * n);
    for (std::size_t i = 0; i < n; ++i)
      put({Value(value_of(i)), key_of(i), static_cast<std::uint32_t>(i)});
  }
  template <class KeyOf>
  void rebuild(std::size_t n, KeyOf&& key_of) {
    rebuild(n, key_of, [](std::size_t) { return Value{}; });
  }
  void clear() { slots_.clear(); }
  /// The number of slots (0, or a power of two at least twice the number of keys).
  std::size_t capacity() const { return slots_.size(); }

 private:
  std::size_t slot_of(const Key& k) const {
    return static_cast<std::size_t>(ngram_hash(k) >> shift_);
  }
  /// Element by element, without branches (std::array's == calls memcmp for a few bytes).
  static bool same(const Key& a, const Key& b) {
    bool eq = true;
    for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) eq &= a[j] == b[j];
    return eq;
  }
  void put(const Slot& slot) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t s = slot_of(slot.key);
    while (slots_[s].index != npos) s = (s + 1) & mask;
    slots_[s] = slot;
  }
  void grow(std::size_t at_least) {
    std::size_t cap = 8;
    int bits = 3;
    while (cap < at_least) cap *= 2, ++bits;
    if (cap <= slots_.size()) return;
    std::vector<Slot> old;
    old.swap(slots_);
    shift_ = 64 - bits;
    slots_.assign(cap, Slot{});
    for (const Slot& x : old)
      if (x.index != npos) put(x);
  }

  std::vector<Slot> slots_;  ///< empty, or a power of two >= 2 * keys
  int shift_ = 61;
};

}  // namespace coart
