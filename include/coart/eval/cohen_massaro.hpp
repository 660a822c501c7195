#pragma once
/// \file cohen_massaro.hpp
/// The Cohen-Massaro dominance-blending baseline: each phone i has a dominance
/// D_i(T) = exp(-theta |T - T_i|^c) around its sample time T_i, and a frame is
/// sum_i D_i K_i / sum_i D_i (Cohen & Massaro 1993, with one alpha for all phones). theta (1/s)
/// and the exponent c are fitted on training data by grid search.

#include <Eigen/Core>

#include <cmath>
#include <span>
#include <vector>

namespace coart {

struct CohenMassaro {
  double theta = 20;  ///< 1/s
  double c = 1;
  double window = 1.0;  ///< phones further than this (s) are ignored

  /// #times by #C frames; keys: #samples by #C.
  Eigen::MatrixXd render(std::span<const double> sample_times, const Eigen::MatrixXd& keys,
                         std::span<const double> times) const {
    Eigen::MatrixXd out =
        Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(times.size()), keys.cols());
    std::size_t lo = 0;
    for (std::size_t f = 0; f < times.size(); ++f) {
      const double t = times[f];
      while (lo < sample_times.size() && sample_times[lo] < t - window) ++lo;
      double wsum = 0;
      for (std::size_t i = lo; i < sample_times.size() && sample_times[i] <= t + window; ++i) {
        const double w = std::exp(-theta * std::pow(std::abs(t - sample_times[i]), c));
        out.row(static_cast<Eigen::Index>(f)) += w * keys.row(static_cast<Eigen::Index>(i));
        wsum += w;
      }
      if (wsum > 0) out.row(static_cast<Eigen::Index>(f)) /= wsum;
    }
    return out;
  }
};

}  // namespace coart
