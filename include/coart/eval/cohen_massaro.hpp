#pragma once
/// \file cohen_massaro.hpp
/// The Cohen-Massaro dominance-blending baseline: each phone i has a dominance
/// D_i(T) = exp(-theta |T - T_i|^c) around its sample time T_i, and a frame is
/// sum_i D_i K_i / sum_i D_i (Cohen & Massaro 1993, with one alpha for all phones). theta (1/s)
/// and the exponent c are fitted on training data by grid search.

#include <coart/core/blend_matrix.hpp>

#include <Eigen/Core>

#include <cmath>
#include <span>
#include <vector>

namespace coart {

struct CohenMassaro {
  double theta = 20;  ///< 1/s
  double c = 1;
  double window = 1.0;  ///< phones further than this (s) are ignored

  /// The blend at `times` (increasing) of the samples at `sample_times` (increasing): each
  /// frame's weights D_i / sum_i D_i over the samples within the window; a frame with none has
  /// no weights (an empty row: the origin).
  BlendMatrix blend(std::span<const double> sample_times, std::span<const double> times) const {
    BlendMatrix w;
    std::size_t lo = 0;
    for (const double t : times) {
      while (lo < sample_times.size() && sample_times[lo] < t - window) ++lo;
      const std::size_t first = w.weight.size();
      double wsum = 0;
      for (std::size_t i = lo; i < sample_times.size() && sample_times[i] <= t + window; ++i) {
        const double d = std::exp(-theta * std::pow(std::abs(t - sample_times[i]), c));
        w.add(i, d);
        wsum += d;
      }
      if (wsum > 0)
        for (std::size_t k = first; k < w.weight.size(); ++k) w.weight[k] /= wsum;
      else
        w.sample.resize(first), w.weight.resize(first);
      w.end_row();
    }
    return w;
  }

  /// #times by #C frames; keys: #samples by #C. A frame with no sample within the window is zero.
  Eigen::MatrixXd render(std::span<const double> sample_times, const Eigen::MatrixXd& keys,
                         std::span<const double> times) const {
    return blend(sample_times, times).apply(keys, Eigen::VectorXd::Zero(keys.cols()));
  }
};

}  // namespace coart
