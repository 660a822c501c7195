#pragma once
/// \file polynomial.hpp
/// Polynomial<D, Scalar>: a polynomial of compile-time degree D on relative time t in [0, 1],
/// with Horner evaluation, the derivative, and a numerically stable weighted least-squares fit.
///
/// Coefficients are monomial in t: p(t) = c0 + c1 t + ... + cD t^D (what the paper's curves are
/// and what a model file stores). The fit works in the shifted Legendre basis P_k(2t - 1), whose
/// normal equations stay well conditioned up to degree 8 and beyond, and solves them by a Jacobi
/// eigen-decomposition (pseudo-inverse), so that too few points (or repeated t) give the
/// minimum-norm answer instead of garbage. An optional ridge term pulls the curve toward a prior
/// curve:
///
///     minimize  sum_i w_i (y_i - p(t_i))^2  +  ridge * integral_0^1 (p(t) - prior(t))^2 dt
///
/// The ridge is on the function, not on coefficients, so it means the same for every degree.
/// With fewer than D + 1 distinct points and no ridge, the fit is the curve closest to the prior
/// (in that same L2 sense) among those that fit the points best.
///
/// Example:
///     std::vector<double> t{0, .25, .5, .75, 1}, w{1, .8, .5, .2, 0};
///     auto fit = coart::Polynomial<3>::fit(t, w);
///     double mid = fit.curve(0.5);          // ~0.5
///     double e = fit.mean_squared_error;    // the paper's eq. 3 for this curve

#include <coart/core/error.hpp>

#include <Eigen/Core>

#define COART_DETAIL_INSIDE
#include <coart/detail/small_symmetric.hpp>
#undef COART_DETAIL_INSIDE

#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <type_traits>

namespace coart {

template <int D, class Scalar = double>
class Polynomial;

/// What Polynomial::fit returns: the curve, its mean squared residual (weighted by the point
/// weights when given: sum w r^2 / sum w), and the numerical rank of the design (D + 1 when the
/// points determine the curve).
template <int D, class Scalar>
struct PolynomialFit {
  Polynomial<D, Scalar> curve;
  Scalar mean_squared_error = 0;
  Eigen::Index rank = 0;
};

/// Options of Polynomial::fit. `weights` empty = all ones; `ridge` >= 0; `prior` = zero curve.
template <class P>
struct PolynomialFitOptions {
  std::span<const typename P::Scalar> weights{};
  typename P::Scalar ridge = 0;
  P prior{};
};

template <int D, class Scalar_>
class Polynomial {
  static_assert(D >= 0 && D <= 16, "coart: POLYNOMIAL_DEGREE_MUST_BE_BETWEEN_0_AND_16");
  static_assert(std::is_floating_point_v<Scalar_>,
                "coart: POLYNOMIAL_SCALAR_MUST_BE_FLOATING_POINT");

 public:
  using Scalar = Scalar_;
  static constexpr int degree = D;
  static constexpr int size = D + 1;
  using Coeffs = Eigen::Matrix<Scalar, D + 1, 1>;
  using FitOptions = PolynomialFitOptions<Polynomial>;

  /// The zero polynomial.
  Polynomial() : c_(Coeffs::Zero()) {}
  /// From monomial coefficients c0..cD.
  explicit Polynomial(const Coeffs& c) : c_(c) {}

  const Coeffs& coeffs() const { return c_; }
  Coeffs& coeffs() { return c_; }

  /// p(t), by Horner's rule.
  Scalar operator()(Scalar t) const {
    Scalar r = c_[D];
    for (int k = D - 1; k >= 0; --k) r = r * t + c_[k];
    return r;
  }

  /// p'(t) as a polynomial of degree max(D - 1, 0).
  Polynomial<(D > 0 ? D - 1 : 0), Scalar> derivative() const {
    typename Polynomial<(D > 0 ? D - 1 : 0), Scalar>::Coeffs d;
    if constexpr (D == 0) {
      d.setZero();
    } else {
      for (int k = 1; k <= D; ++k) d[k - 1] = Scalar(k) * c_[k];
    }
    return Polynomial<(D > 0 ? D - 1 : 0), Scalar>(d);
  }

  /// A polynomial of the same degree through a linear map of the coefficient vectors.
  friend Polynomial operator+(const Polynomial& a, const Polynomial& b) {
    return Polynomial(Coeffs(a.c_ + b.c_));
  }
  friend Polynomial operator*(Scalar s, const Polynomial& a) {
    return Polynomial(Coeffs(s * a.c_));
  }
  friend bool operator==(const Polynomial& a, const Polynomial& b) { return a.c_ == b.c_; }

  /// The shifted Legendre values P_0(2t-1) .. P_D(2t-1).
  static Coeffs legendre(Scalar t) {
    Coeffs p;
    const Scalar u = Scalar(2) * t - Scalar(1);
    p[0] = 1;
    if constexpr (D >= 1) p[1] = u;
    for (int k = 1; k < D; ++k)
      p[k + 1] = (Scalar(2 * k + 1) * u * p[k] - Scalar(k) * p[k - 1]) / Scalar(k + 1);
    return p;
  }

  /// sqrt(2k + 1) P_k(2t - 1): orthonormal on [0, 1].
  static Coeffs orthonormal_legendre(Scalar t) {
    Coeffs p = legendre(t);
    for (int k = 0; k <= D; ++k) p[k] *= std::sqrt(Scalar(2 * k + 1));
    return p;
  }

  /// Column k holds the monomial coefficients (in t) of the shifted Legendre polynomial P_k(2t-1).
  /// Integers below 2^53 for D <= 16, so exact in double.
  static const Eigen::Matrix<Scalar, D + 1, D + 1>& legendre_to_monomial() {
    static const Eigen::Matrix<Scalar, D + 1, D + 1> m = [] {
      Eigen::Matrix<Scalar, D + 1, D + 1> l = Eigen::Matrix<Scalar, D + 1, D + 1>::Zero();
      l(0, 0) = 1;
      if constexpr (D >= 1) {
        l(0, 1) = -1;
        l(1, 1) = 2;
      }
      for (int k = 1; k < D; ++k) {
        // (k+1) P_{k+1} = (2k+1)(2t-1) P_k - k P_{k-1}
        for (int i = 0; i <= k + 1; ++i) {
          Scalar v = -Scalar(2 * k + 1) * l(i, k) - Scalar(k) * l(i, k - 1);
          if (i > 0) v += Scalar(2 * (2 * k + 1)) * l(i - 1, k);
          l(i, k + 1) = v / Scalar(k + 1);
        }
      }
      return l;
    }();
    return m;
  }

  /// Eigenvalues of the normal equations below this fraction of the largest count as zero: the
  /// directions that rounding alone makes nonzero when points repeat (singular-value ratio 3e-5).
  static constexpr Scalar min_norm_tolerance() {
    return std::is_same_v<Scalar, float> ? Scalar(1e-5) : Scalar(1e-9);
  }

  /// Weighted least-squares fit of (t_i, y_i), t in [0, 1]; see the file comment.
  /// Throws NumericError for non-finite input or negative weights, DimensionError for size
  /// mismatches. Zero points give the prior with rank 0.
  static PolynomialFit<D, Scalar> fit(std::span<const Scalar> t, std::span<const Scalar> y,
                                      const FitOptions& options = {}) {
    const auto m = static_cast<Eigen::Index>(t.size());
    if (y.size() != t.size())
      throw DimensionError("polynomial fit: " + std::to_string(t.size()) + " times but " +
                           std::to_string(y.size()) + " values");
    if (!options.weights.empty() && options.weights.size() != t.size())
      throw DimensionError("polynomial fit: " + std::to_string(t.size()) + " points but " +
                           std::to_string(options.weights.size()) + " weights");
    if (!(options.ridge >= 0) || !std::isfinite(options.ridge))
      throw NumericError("polynomial fit: ridge must be finite and >= 0");
    // Normal equations in the orthonormal shifted Legendre basis, for delta = p - prior.
    using Gram = Eigen::Matrix<Scalar, D + 1, D + 1>;
    Gram g = Gram::Zero();
    Coeffs rhs = Coeffs::Zero();
    Scalar wsum = 0;
    for (Eigen::Index i = 0; i < m; ++i) {
      const Scalar ti = t[i], yi = y[i];
      const Scalar wi = options.weights.empty() ? Scalar(1) : options.weights[i];
      if (!std::isfinite(ti) || !std::isfinite(yi) || !std::isfinite(wi))
        throw NumericError("polynomial fit: point " + std::to_string(i) + " is not finite");
      if (wi < 0)
        throw NumericError("polynomial fit: weight " + std::to_string(i) + " is negative");
      const Coeffs phi = orthonormal_legendre(ti);
      const Scalar r = yi - options.prior(ti);
      for (int j = 0; j <= D; ++j) {
        rhs[j] += wi * r * phi[j];
        for (int k = 0; k <= j; ++k) g(j, k) += wi * phi[j] * phi[k];
      }
      wsum += wi;
    }
    for (int j = 0; j <= D; ++j)
      for (int k = 0; k < j; ++k) g(k, j) = g(j, k);
    // The basis is orthonormal on [0, 1], so the ridge integral is ridge * |delta|^2.
    for (int k = 0; k <= D; ++k) g(k, k) += options.ridge;

    PolynomialFit<D, Scalar> out{options.prior, 0, 0};
    if (m == 0 && options.ridge == 0) return out;
    Coeffs delta;
    out.rank = detail::psd_solve_min_norm<D + 1, Scalar>(g, rhs, delta, min_norm_tolerance());
    for (int k = 0; k <= D; ++k) delta[k] *= std::sqrt(Scalar(2 * k + 1));
    out.curve = Polynomial(Coeffs(options.prior.c_ + legendre_to_monomial() * delta));

    if (m > 0 && wsum > 0) {
      Scalar sse = 0;
      for (Eigen::Index i = 0; i < m; ++i) {
        const Scalar wi = options.weights.empty() ? Scalar(1) : options.weights[i];
        const Scalar r = y[i] - out.curve(t[i]);
        sse += wi * r * r;
      }
      out.mean_squared_error = sse / wsum;
    }
    return out;
  }

 private:
  Coeffs c_;
};

}  // namespace coart
