// Synthetic ARKit-like tracks with known answers, for the metric and bootstrap tests and the
// evaluation benchmark.
#pragma once

#include <coart/eval/channel_metrics.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace coart::test {

/// #frames x #channels at `fps`: column 0 jawOpen, 1 mouthClose, the rest sines of different
/// rates. The aperture jawOpen - mouthClose = 0.2 (1 - cos(2 pi 2 t)) closes (0) every 0.5 s;
/// `rows` gets those frames.
inline Eigen::MatrixXd arkit_track(Eigen::Index frames, Eigen::Index channels, double fps,
                                   std::vector<Eigen::Index>* rows = nullptr) {
  const double pi = std::numbers::pi;
  Eigen::MatrixXd x(frames, channels);
  for (Eigen::Index f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / fps;
    const double aperture = 0.2 * (1 - std::cos(2 * pi * 2 * t));
    x(f, 0) = 0.3 + 0.1 * std::sin(2 * pi * 0.7 * t) + aperture;
    x(f, 1) = x(f, 0) - aperture;
    for (Eigen::Index c = 2; c < channels; ++c) {
      const auto k = static_cast<double>(c);
      x(f, c) = 0.1 * k + 0.2 * std::sin(2 * pi * (0.3 + 0.4 * k) * t + k);
    }
  }
  if (rows)
    for (Eigen::Index f = 0; f < frames; f += static_cast<Eigen::Index>(fps / 2))
      rows->push_back(f);
  return x;
}

/// `x` plus white Gaussian noise of standard deviation `sigma` (deterministic for a seed).
inline Eigen::MatrixXd noisy(const Eigen::MatrixXd& x, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  Eigen::MatrixXd y = x;
  for (Eigen::Index i = 0; i < y.size(); ++i) y.data()[i] += g(rng);
  return y;
}

/// The ARKit lip aperture of these tracks: jawOpen - mouthClose.
inline Aperture arkit_aperture() {
  Aperture ap;
  ap.a = {0};
  ap.b = {1};
  return ap;
}

}  // namespace coart::test
