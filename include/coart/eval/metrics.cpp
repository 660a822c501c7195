// The bodies of coart/eval/metrics.hpp (core/precompiled.hpp).
#include <coart/eval/metrics.hpp>

#include <cmath>

namespace coart {

COART_FUNCTION_BODY
Scores score(const Eigen::MatrixXd& predicted, const Eigen::MatrixXd& truth, Eigen::Index first,
             Eigen::Index last, const std::vector<Eigen::Index>& bilabial_rows,
             const Aperture& aperture) {
  if (predicted.rows() != truth.rows() || predicted.cols() != truth.cols())
    throw DimensionError("score: predicted and truth differ in shape");
  Scores s;
  if (last < first) return s;
  const auto n = last - first + 1;
  const Eigen::MatrixXd p = predicted.middleRows(first, n), t = truth.middleRows(first, n);
  s.frames = static_cast<std::size_t>(n);
  s.rmse = std::sqrt((p - t).squaredNorm() / static_cast<double>(p.size()));
  double corr = 0;
  int used = 0;
  for (Eigen::Index c = 0; c < t.cols(); ++c) {
    const Eigen::VectorXd a = p.col(c).array() - p.col(c).mean(),
                          b = t.col(c).array() - t.col(c).mean();
    const double den = a.norm() * b.norm();
    if (b.norm() < 1e-12) continue;
    corr += den > 0 ? a.dot(b) / den : 0;
    ++used;
  }
  s.corr = used ? corr / used : 0;
  double se = 0;
  for (auto r : bilabial_rows) {
    if (r < first || r > last) continue;
    se += std::pow(aperture(predicted.row(r)) - aperture(truth.row(r)), 2);
    ++s.bilabials;
  }
  s.bilabial = s.bilabials ? std::sqrt(se / static_cast<double>(s.bilabials)) : 0;
  return s;
}
}  // namespace coart
