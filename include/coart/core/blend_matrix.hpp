#pragma once
/// \file blend_matrix.hpp
/// BlendMatrix: how a blending method mixes the samples' key shapes at each frame, as a sparse
/// #frames by #samples matrix (CSR). Every method (a learned plan, linear interpolation,
/// dominance blending) can be written as one, so rendering, key-shape solving and evaluation
/// share one code path whatever produced the weights.
///
/// A frame is origin + sum_i w_fi (K_i - origin): blending about an origin (the training mean),
/// so that weights that do not sum to 1 mean "toward the origin", never toward all-zero channels.
/// Weights that sum to 1 give the same frame for any origin.
///
///     coart::BlendMatrix w;
///     w.add(0, 0.7); w.add(1, 0.3); w.end_row();           // frame 0
///     Eigen::MatrixXd frames = w.apply(keys, origin);       // keys: #samples by #C

#include <coart/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace coart {

struct BlendMatrix {
  std::vector<std::size_t> row_start{0};  ///< #frames + 1
  std::vector<std::uint32_t> sample;      ///< per nonzero
  std::vector<double> weight;             ///< per nonzero

  void add(std::size_t i, double w) {
    sample.push_back(static_cast<std::uint32_t>(i));
    weight.push_back(w);
  }
  void end_row() { row_start.push_back(sample.size()); }
  std::size_t rows() const { return row_start.size() - 1; }

  /// #frames by #C: origin + sum_i w_fi (keys_i - origin). keys: #samples by #C; origin: #C.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& keys, const Eigen::VectorXd& origin) const {
    if (origin.size() != keys.cols())
      throw DimensionError("blend: the origin and the key shapes differ in width");
    Eigen::MatrixXd out(static_cast<Eigen::Index>(rows()), keys.cols());
    for (std::size_t f = 0; f < rows(); ++f) {
      auto row = out.row(static_cast<Eigen::Index>(f));
      row = origin.transpose();
      for (std::size_t k = row_start[f]; k < row_start[f + 1]; ++k) {
        if (static_cast<Eigen::Index>(sample[k]) >= keys.rows())
          throw DimensionError("blend: a weight names a missing key");
        row += weight[k] * (keys.row(sample[k]) - origin.transpose());
      }
    }
    return out;
  }
};

/// Linear interpolation between consecutive samples (the classic baseline): each frame blends the
/// two samples around it by (1 - u, u); before the first and after the last sample, the nearest
/// is held. sample_times: #S increasing (#S >= 1); times: #T increasing.
inline BlendMatrix linear_blend(std::span<const double> sample_times,
                                std::span<const double> times) {
  if (sample_times.empty()) throw DimensionError("linear blend: no samples");
  BlendMatrix w;
  std::size_t j = 0;
  const std::size_t n = sample_times.size();
  for (double t : times) {
    while (j + 2 < n && t > sample_times[j + 1]) ++j;
    if (n == 1 || t <= sample_times.front()) {
      w.add(0, 1.0);
    } else if (t >= sample_times.back()) {
      w.add(n - 1, 1.0);
    } else {
      const double a = sample_times[j], b = sample_times[j + 1];
      const double u = b > a ? std::clamp((t - a) / (b - a), 0.0, 1.0) : 0.0;
      w.add(j, 1 - u);
      w.add(j + 1, u);
    }
    w.end_row();
  }
  return w;
}

/// origin + gain (m - origin), row by row, per column: m #rows by #C, origin and gain #C. How
/// key shapes (and frames, since blending is linear about the origin) are scaled.
inline Eigen::MatrixXd scale_about(const Eigen::MatrixXd& m, const Eigen::VectorXd& origin,
                                   const Eigen::VectorXd& gain) {
  if (origin.size() != m.cols() || gain.size() != m.cols())
    throw DimensionError("scale: the origin, the gains and the rows differ in width");
  return ((m.rowwise() - origin.transpose()) * gain.asDiagonal()).rowwise() + origin.transpose();
}

/// Clamp every row of m to [lo, hi] per column; no-op when lo or hi is empty.
template <class Derived>
void clamp_rows(Eigen::DenseBase<Derived>& m, const Eigen::VectorXd& lo,
                const Eigen::VectorXd& hi) {
  if (lo.size() == 0 || hi.size() == 0) return;
  if (lo.size() != m.cols() || hi.size() != m.cols())
    throw DimensionError("clamp: the range and the rows differ in width");
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    m.row(r) = m.row(r).cwiseMax(lo.transpose()).cwiseMin(hi.transpose());
}

}  // namespace coart
