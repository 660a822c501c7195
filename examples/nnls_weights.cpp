// The paper's eq. 1: a frame between two phoneme samples as a non-negative blend of them.
#include <coart/core/nnls.hpp>

#include <cstdio>

int main() {
  // [nnls] Two 5-D phoneme samples (PCA coefficients) and a frame 30% of the way from one to the
  // other, plus a little noise. Columns of A are the samples.
  Eigen::Matrix<double, 5, 2> a;
  a.col(0) << 1.0, 0.2, -0.5, 0.0, 0.3;   // P_s
  a.col(1) << -0.4, 0.9, 0.1, 0.6, -0.2;  // P_e
  const Eigen::Matrix<double, 5, 1> frame =
      0.7 * a.col(0) + 0.3 * a.col(1) + Eigen::Matrix<double, 5, 1>::Constant(0.01);
  const auto r = coart::nnls<2>(a, frame);
  std::printf("W_s = %.3f, W_e = %.3f, residual %.2e\n", r.x[0], r.x[1], r.residual);
  // [nnls]
  return (std::abs(r.x[0] - 0.7) < 0.05 && std::abs(r.x[1] - 0.3) < 0.05) ? 0 : 1;
}
