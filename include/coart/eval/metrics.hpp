#pragma once
/// \file metrics.hpp
/// Held-out scores of a synthesized track against the truth, over the frames from the first to
/// the last sample: RMSE over the channels, mean per-channel Pearson correlation (channels whose
/// truth is constant are skipped), and the lip-aperture error at bilabial (P, B, M) sample times.
///
/// Aperture: for ARKit channels `jawOpen - mouthClose`; for markers and EMA the distance between
/// an upper and a lower lip point (`ul`, `ll`: `ul.x/.y[/.z]`). Configurable by channel names.
///
///     predicted, truth: #frames by #C (same frames)

#include <coart/core/error.hpp>

#include <Eigen/Core>

#include <cmath>
#include <string>
#include <vector>

namespace coart {

struct Scores {
  double rmse = 0, corr = 0, bilabial = 0;
  std::size_t frames = 0, bilabials = 0;
};

/// How to read lip aperture off a frame.
struct Aperture {
  enum Kind { difference, distance } kind = difference;
  std::vector<Eigen::Index> a, b;  ///< difference: a[0] - b[0]; distance: |point a - point b|

  double operator()(const Eigen::Ref<const Eigen::RowVectorXd>& f) const {
    if (kind == difference) return f[a[0]] - f[b[0]];
    double s = 0;
    for (std::size_t k = 0; k < a.size(); ++k) s += std::pow(f[a[k]] - f[b[k]], 2);
    return std::sqrt(s);
  }

  /// ARKit (jawOpen - mouthClose) or lip points `ul`/`ll` (EMA, markers); throws when neither.
  static Aperture for_channels(const std::vector<std::string>& channels) {
    auto find = [&](const std::string& n) -> Eigen::Index {
      for (std::size_t i = 0; i < channels.size(); ++i)
        if (channels[i] == n) return static_cast<Eigen::Index>(i);
      return -1;
    };
    Aperture ap;
    if (find("jawOpen") >= 0 && find("mouthClose") >= 0) {
      ap.a = {find("jawOpen")};
      ap.b = {find("mouthClose")};
      return ap;
    }
    ap.kind = distance;
    for (const char* axis : {".x", ".y", ".z"}) {
      for (const char* upper : {"ul", "UL", "ULip", "UpperLip"})
        for (const char* lower : {"ll", "LL", "LLip", "LowerLip"})
          if (find(std::string(upper) + axis) >= 0 && find(std::string(lower) + axis) >= 0 &&
              ap.a.size() == static_cast<std::size_t>(axis[1] - 'x')) {
            ap.a.push_back(find(std::string(upper) + axis));
            ap.b.push_back(find(std::string(lower) + axis));
          }
    }
    if (ap.a.empty())
      throw OptionError("lip aperture: no jawOpen/mouthClose and no ul/ll lip channels");
    return ap;
  }
};

/// Scores over rows [first, last] of predicted vs truth; `bilabial_rows` are the frames nearest
/// the P/B/M sample times.
inline Scores score(const Eigen::MatrixXd& predicted, const Eigen::MatrixXd& truth,
                    Eigen::Index first, Eigen::Index last,
                    const std::vector<Eigen::Index>& bilabial_rows, const Aperture& aperture) {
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
