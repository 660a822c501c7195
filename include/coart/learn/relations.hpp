#pragma once
/// \file relations.hpp
/// Phoneme samples and time-weight relations (paper, sec. 5).
///
/// An Utterance is #frames by K coefficients (PCA space) with frame times and its phones, already
/// in motion time (lag applied). Each phone's sample P is its middle frame: the frame nearest its
/// midpoint (paper: "the middle frame of the sequence"). For every occurrence of n consecutive
/// phones, every frame strictly between the first and the last sample gives a relation: its
/// relative time t = (T - Ts) / (Te - Ts) and weights w >= 0 solving P_T ~ sum_j w_j P_j by NNLS
/// (eq. 1, eq. 5). The n x n Gram matrix is formed once per occurrence.

#include <coart/core/nnls.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/phone/alignment.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace coart {

struct Utterance {
  Eigen::MatrixXd coeffs;     ///< #frames by K
  std::vector<double> times;  ///< #frames, seconds, increasing
  PhoneSequence phones;       ///< in motion time
};

struct PhoneSample {
  PhoneId id = 0;
  Eigen::Index frame = 0;
  double time = 0;        ///< the sample frame's time
  std::size_t phone = 0;  ///< index into Utterance::phones
};

/// The middle frame of each phone whose midpoint lies inside the track.
COART_FUNCTION std::vector<PhoneSample> phone_samples(const std::vector<double>& times,
                                                      const PhoneSequence& phones);

/// Each phone's mean sample: the rows `frames(u)` (#frames by #C, any per-utterance matrix) at
/// the sample frames `samples[u]`, summed per phone over every utterance u and divided by the
/// count. #phone_count by #C; a phone never sampled keeps a zero row and a count of 0.
struct PhoneMeans {
  Eigen::MatrixXd means;
  std::vector<std::uint32_t> counts;
};
template <class Frames>
PhoneMeans phone_means(const std::vector<std::vector<PhoneSample>>& samples, Frames&& frames,
                       std::size_t phone_count, Eigen::Index cols) {
  PhoneMeans r{Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(phone_count), cols),
               std::vector<std::uint32_t>(phone_count, 0)};
  for (std::size_t u = 0; u < samples.size(); ++u)
    for (const auto& s : samples[u]) {
      r.means.row(s.id) += frames(u).row(s.frame);
      ++r.counts[s.id];
    }
  for (std::size_t p = 0; p < phone_count; ++p)
    if (r.counts[p] > 0)
      r.means.row(static_cast<Eigen::Index>(p)) /= static_cast<double>(r.counts[p]);
  return r;
}

template <int N>
struct Relation {
  double t = 0;
  std::array<double, N> w{};
};

/// Calls f(key, first_sample_index, relations) for every occurrence of N consecutive samples with
/// at least one frame strictly between its first and last sample. `scratch` is reused.
template <int N, class F>
void for_each_occurrence(const Utterance& u, const std::vector<PhoneSample>& s,
                         std::vector<Relation<N>>& scratch, F&& f) {
  if (s.size() < static_cast<std::size_t>(N)) return;
  const Eigen::Index k = u.coeffs.cols();
  Eigen::Matrix<double, Eigen::Dynamic, N> a(k, N);
  for (std::size_t i = 0; i + N <= s.size(); ++i) {
    const PhoneSample& first = s[i];
    const PhoneSample& last = s[i + N - 1];
    if (last.frame - first.frame < 2) continue;
    std::array<PhoneId, N> key;
    for (int j = 0; j < N; ++j) {
      key[static_cast<std::size_t>(j)] = s[i + static_cast<std::size_t>(j)].id;
      a.col(j) = u.coeffs.row(s[i + static_cast<std::size_t>(j)].frame).transpose();
    }
    const Eigen::Matrix<double, N, N> g = a.transpose().lazyProduct(a);
    const double span = last.time - first.time;
    scratch.clear();
    for (Eigen::Index fr = first.frame + 1; fr < last.frame; ++fr) {
      const auto p = u.coeffs.row(fr).transpose();
      const Eigen::Matrix<double, N, 1> c = a.transpose().lazyProduct(p);
      const auto r = nnls_gram<N, double>(g, c, p.squaredNorm());
      Relation<N> rel;
      rel.t = (u.times[static_cast<std::size_t>(fr)] - first.time) / span;
      for (int j = 0; j < N; ++j) rel.w[static_cast<std::size_t>(j)] = r.x[j];
      scratch.push_back(rel);
    }
    f(key, i, static_cast<const std::vector<Relation<N>>&>(scratch));
  }
}
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/relations.cpp>
#endif
