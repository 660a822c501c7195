#pragma once
/// \file ngram_table.hpp
/// NgramTable<N, D>: for each n-gram of N phones (or viseme classes) seen in training, its N
/// co-articulation curves F_0..F_{N-1} (degree D, on relative time t in [0, 1]), the
/// co-articulation error of eq. 2-4 (the sum over j of the mean squared residual of F_j), the
/// number of occurrences and of relation points. Keys are std::array<PhoneId, N>; entries are
/// kept sorted by key, so files and reports come out the same every time.

#include <coart/core/polynomial.hpp>
#include <coart/phone/phone_set.hpp>

#include <array>
#include <cstdint>
#include <map>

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

template <int N, int D>
class NgramTable {
 public:
  static constexpr int order = N;
  static constexpr int degree = D;
  using Key = NgramKey<N>;
  using Entry = NgramEntry<N, D>;

  const Entry* find(const Key& k) const {
    auto it = entries_.find(k);
    return it == entries_.end() ? nullptr : &it->second;
  }
  Entry& operator[](const Key& k) { return entries_[k]; }
  std::size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  auto begin() const { return entries_.begin(); }
  auto end() const { return entries_.end(); }
  void clear() { entries_.clear(); }

  /// The sum of the co-articulation errors of all entries (one order's share of C(D)).
  double total_error() const {
    double s = 0;
    for (const auto& [k, e] : entries_) s += e.error;
    return s;
  }

 private:
  std::map<Key, Entry> entries_;
};

}  // namespace coart
