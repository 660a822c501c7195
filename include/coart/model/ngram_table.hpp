#pragma once
/// \file ngram_table.hpp
/// NgramTable<N, D>: for each n-gram of N phones (or viseme classes) seen in training, its N
/// co-articulation curves F_0..F_{N-1} (degree D, on relative time t in [0, 1]), the
/// co-articulation error of eq. 2-4 (the sum over j of the mean squared residual of F_j), the
/// number of occurrences and of relation points. Keys are std::array<PhoneId, N>.
///
/// Layout: the entries are one vector sorted by key (iteration, files and reports come out the
/// same every time), and find() goes through a flat open-addressing index over the keys
/// (NgramIndex, model/ngram_index.hpp), so a lookup is a hash and one or two probes in a small
/// array, not a walk of tree nodes. Entry addresses and indices stay valid until the table is next
/// modified.
///
///     coart::NgramTable<3, 3> t;
///     t[{aa, k, t}].error = 0.1;        // keys in increasing order append in O(1)
///     const auto* e = t.find({aa, k, t});   // the entry or nullptr
///     for (const auto& [key, entry] : t) ...   // in key order
///
/// operator[] with a key below the last one inserts in place (O(size)); assign() takes any
/// number of entries in any order in O(n log n).

#include <coart/core/polynomial.hpp>
#include <coart/model/ngram_index.hpp>
#include <coart/phone/phone_set.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace coart {

template <int N>
using NgramKey = std::array<PhoneId, N>;

template <int N, int D>
struct NgramEntry {
  std::array<Polynomial<D>, N> curves{};
  double error = 0;          ///< sum_j mean squared residual (paper eq. 2-4)
  std::uint32_t count = 0;   ///< occurrences in training
  std::uint32_t points = 0;  ///< relation points (frames) fitted

  /// The N weights at relative time t.
  std::array<double, N> weights(double t) const {
    std::array<double, N> w;
    for (int j = 0; j < N; ++j)
      w[static_cast<std::size_t>(j)] = curves[static_cast<std::size_t>(j)](t);
    return w;
  }
};

namespace detail {
/// The positions of `keys` in key order, of equal keys the last one only. Of the order only (not
/// of the curves' degree), so the tables of every degree share one sort.
template <int N>
std::vector<std::uint32_t> last_of_each_key(const std::vector<NgramKey<N>>& keys) {
  std::vector<std::uint32_t> order(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  std::vector<std::uint32_t> kept;
  kept.reserve(order.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    if (i + 1 == order.size() || keys[order[i + 1]] != keys[order[i]]) kept.push_back(order[i]);
  return kept;
}
}  // namespace detail

template <int N, int D>
class NgramTable {
 public:
  static constexpr int order = N;
  static constexpr int degree = D;
  using Key = NgramKey<N>;
  using Entry = NgramEntry<N, D>;
  using value_type = std::pair<Key, Entry>;
  /// What index_of returns for a key that is not in the table.
  static constexpr std::uint32_t npos = NgramIndex<N>::npos;

  /// The entry of `k`, or nullptr.
  const Entry* find(const Key& k) const {
    const std::uint32_t i = index_of(k);
    return i == npos ? nullptr : &entries_[i].second;
  }
  /// The position of `k` in key order (what begin()[i] holds), or npos.
  std::uint32_t index_of(const Key& k) const { return index_.find(k); }
  /// The entry of `k`, inserted (value-initialized) when absent.
  Entry& operator[](const Key& k) {
    if (const std::uint32_t i = index_of(k); i != npos) return entries_[i].second;
    if (entries_.empty() || entries_.back().first < k) {
      entries_.emplace_back(k, Entry{});
      index_.insert(k, static_cast<std::uint32_t>(entries_.size() - 1), entries_.size());
      return entries_.back().second;
    }
    const auto it =
        std::lower_bound(entries_.begin(), entries_.end(), k,
                         [](const value_type& e, const Key& key) { return e.first < key; });
    const auto pos = it - entries_.begin();
    entries_.insert(it, value_type(k, Entry{}));
    rebuild_index();
    return entries_[static_cast<std::size_t>(pos)].second;
  }
  /// Replace the contents by `entries` in any order; of equal keys the last one stays (as a run
  /// of operator[] assignments would leave it).
  void assign(std::vector<value_type> entries) {
    std::vector<Key> keys;
    keys.reserve(entries.size());
    for (const auto& e : entries) keys.push_back(e.first);
    const std::vector<std::uint32_t> kept = detail::last_of_each_key<N>(keys);
    entries_.clear();
    entries_.reserve(kept.size());
    for (const std::uint32_t i : kept) entries_.push_back(std::move(entries[i]));
    rebuild_index();
  }
  /// Room for n entries (no reallocation while appending up to n).
  void reserve(std::size_t n) { entries_.reserve(n); }
  std::size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  auto begin() const { return entries_.cbegin(); }
  auto end() const { return entries_.cend(); }
  /// The i-th entry in key order (i < size()).
  const value_type& at_index(std::uint32_t i) const { return entries_[i]; }
  void clear() {
    entries_.clear();
    index_.clear();
  }

  /// The sum of the co-articulation errors of all entries (one order's share of C(D)).
  double total_error() const {
    double s = 0;
    for (const auto& [k, e] : entries_) s += e.error;
    return s;
  }

 private:
  void rebuild_index() {
    index_.rebuild(entries_.size(), [this](std::size_t i) { return entries_[i].first; });
  }

  std::vector<value_type> entries_;  ///< sorted by key
  NgramIndex<N> index_;
};

}  // namespace coart
