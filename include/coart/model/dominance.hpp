#pragma once
/// \file dominance.hpp
/// Dominance blending (Cohen & Massaro 1993), at full strength and beyond. Each sample i, of
/// viseme class v, has a dominance D_i(T) = alpha_v exp(-theta_v |T - T_i|^c_v) around its target
/// time T_i, and a frame is sum_i D_i(T) K_i / sum_i D_i(T). The published model gives each
/// segment its own magnitude alpha, rate theta (1/s) and exponent c: here they are per viseme
/// class, and a vector of one value is shared by every class (the classic one-dominance
/// baseline).
///
/// Two learned extensions, both off by default (the published model has neither):
/// - target timing: T_i = start + timing_v * duration instead of the midpoint (timing_v = 0.5);
/// - undershoot: a short phone reaches less of its key shape (Lindblom): its weight is scaled by
///   g_i = (duration_i / reference_duration)^gamma (gamma per vowel / consonant, g clamped to
///   [0.25, 2]); the frame then blends about an origin (BlendMatrix), so g < 1 means "toward the
///   origin".
///
/// Samples whose target is further than `window` seconds from T are ignored. When no sample lies
/// within the window, the nearest is held.
///
///     coart::Dominance d;                      // shared: theta 20/s, c 1, alpha 1
///     d.theta = {12, 30, ...};                 // per class (#classes values)
///     coart::BlendMatrix w = d.blend(samples, times);
///     Eigen::MatrixXd frames = w.apply(keys, origin);   // keys: #samples by #C

#include <coart/core/blend_matrix.hpp>
#include <coart/core/error.hpp>
#include <coart/phone/viseme_map.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace coart {

/// Is an ARPAbet phone name a vowel (AA AE AH AO AW AY EH ER EY IH IY OW OY UH UW)?
inline bool is_vowel_name(const std::string& name) {
  return !name.empty() && std::string("AEIOU").find(name[0]) != std::string::npos;
}

/// The samples a dominance blend needs: #S phone midpoints (increasing), durations, classes, and
/// whether each is a vowel.
struct DominanceSamples {
  std::vector<double> mids, durations;
  std::vector<VisemeId> classes;
  std::vector<std::uint8_t> vowel;
  std::size_t size() const { return mids.size(); }
};

/// The dominance samples of phones `phones` at `mids` (increasing) with `durations` (#S each):
/// each sample's viseme class (class_of[phone]; class 0 for every phone when class_of is empty)
/// and whether its phone is a vowel (is_vowel_name of phone_names[phone]). The one builder of
/// DominanceSamples: learning, evaluation and synthesis all call it.
inline DominanceSamples dominance_samples(std::span<const double> mids,
                                          std::span<const double> durations,
                                          std::span<const PhoneId> phones,
                                          std::span<const std::string> phone_names,
                                          std::span<const std::uint8_t> class_of) {
  if (durations.size() != mids.size() || phones.size() != mids.size())
    throw DimensionError("dominance samples: the times, durations and phones differ in length");
  DominanceSamples s;
  s.mids.assign(mids.begin(), mids.end());
  s.durations.assign(durations.begin(), durations.end());
  s.classes.reserve(phones.size());
  s.vowel.reserve(phones.size());
  for (const PhoneId id : phones) {
    if (id >= phone_names.size() || (!class_of.empty() && id >= class_of.size()))
      throw DimensionError("dominance samples: phone " + std::to_string(id) +
                           " is not in the model's phone set");
    s.classes.push_back(class_of.empty() ? VisemeId{0} : class_of[id]);
    s.vowel.push_back(is_vowel_name(phone_names[id]) ? 1 : 0);
  }
  return s;
}

struct Dominance {
  std::vector<double> alpha{1.0};   ///< magnitude per class (or one shared value)
  std::vector<double> theta{20.0};  ///< rate per class, 1/s
  std::vector<double> c{1.0};       ///< exponent per class (or shared)
  std::vector<double> timing;       ///< target position in the phone per class; empty = 0.5
  std::vector<double> undershoot;   ///< gamma for {vowels, consonants}; empty = none
  double reference_duration = 0.1;  ///< s, where the undershoot gain is 1
  double window = 1.0;              ///< s

  /// The ranges validate() accepts (and a model file loads); the fitter keeps within them.
  static constexpr double alpha_min = 1e-6, alpha_max = 1e6, theta_min = 1e-3, theta_max = 1e4,
                          c_min = 0.05, c_max = 10;

  /// One value for every class, targets at the midpoints, no undershoot: the classic baseline.
  bool shared() const {
    return alpha.size() <= 1 && theta.size() <= 1 && c.size() <= 1 && timing.empty() &&
           undershoot.empty();
  }

  /// The dominance of a sample of class v at distance d >= 0 (s).
  double operator()(VisemeId v, double d) const {
    return pick(alpha, v) * std::exp(-pick(theta, v) * std::pow(d, pick(c, v)));
  }

  /// Sample i's target time.
  double target(const DominanceSamples& s, std::size_t i) const {
    if (timing.empty()) return s.mids[i];
    return s.mids[i] + (pick(timing, s.classes[i]) - 0.5) * s.durations[i];
  }
  /// Sample i's undershoot gain.
  double gain(const DominanceSamples& s, std::size_t i) const {
    if (undershoot.empty()) return 1.0;
    const double gamma = undershoot[s.vowel[i] ? 0 : 1];
    const double d = std::max(s.durations[i], 1e-3) / reference_duration;
    return std::clamp(std::pow(d, gamma), 0.25, 2.0);
  }

  /// The blend of the samples at `times` (increasing): #times rows over #samples.
  BlendMatrix blend(const DominanceSamples& s, std::span<const double> times) const {
    BlendMatrix w;
    const std::size_t n = s.size();
    if (n == 0) throw DimensionError("dominance: no samples to blend");
    std::vector<double> t(n), g(n);
    double shift = 0;
    for (std::size_t i = 0; i < n; ++i) {
      t[i] = target(s, i);
      g[i] = gain(s, i);
      shift = std::max(shift, std::abs(t[i] - s.mids[i]));
    }
    std::size_t lo = 0;
    for (double x : times) {
      while (lo < n && s.mids[lo] < x - window - shift) ++lo;
      double sum = 0;
      std::size_t hi = lo;
      for (; hi < n && s.mids[hi] <= x + window + shift; ++hi)
        if (std::abs(x - t[hi]) <= window) sum += (*this)(s.classes[hi], std::abs(x - t[hi]));
      if (!(sum > 0)) {  // nothing within the window: hold the nearest target
        std::size_t best = 0;
        for (std::size_t i = 0; i < n; ++i)
          if (std::abs(t[i] - x) < std::abs(t[best] - x)) best = i;
        w.add(best, g[best]);
      } else {
        for (std::size_t i = lo; i < hi; ++i)
          if (std::abs(x - t[i]) <= window)
            w.add(i, g[i] * (*this)(s.classes[i], std::abs(x - t[i])) / sum);
      }
      w.end_row();
    }
    return w;
  }

  /// Throws OptionError naming `what` unless every parameter is finite and in range and the
  /// per-class vectors have one or `classes` values.
  void validate(std::size_t classes, const std::string& what) const {
    auto check = [&](const std::vector<double>& v, const char* name, bool may_be_empty,
                     std::size_t size, double lo, double hi) {
      if (v.empty() && may_be_empty) return;
      if (v.empty() || (v.size() != 1 && v.size() != size))
        throw OptionError(what + ": " + name + " has " + std::to_string(v.size()) + " values for " +
                          std::to_string(size) + " classes");
      for (double x : v)
        if (!std::isfinite(x) || x < lo || x > hi)
          throw OptionError(what + ": " + name + " must lie in [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "]");
    };
    check(alpha, "alpha", false, classes, alpha_min, alpha_max);
    check(theta, "theta", false, classes, theta_min, theta_max);
    check(c, "c", false, classes, c_min, c_max);
    check(timing, "timing", true, classes, 0, 1);
    check(undershoot, "undershoot", true, 2, -4, 4);
    if (!undershoot.empty() && undershoot.size() != 2)
      throw OptionError(what + ": undershoot needs 2 values (vowels, consonants)");
    if (!std::isfinite(window) || !(window > 0) || window > 10)
      throw OptionError(what + ": the window must be in (0, 10] s");
    if (!std::isfinite(reference_duration) || !(reference_duration > 0))
      throw OptionError(what + ": the reference duration must be > 0");
  }

 private:
  static double pick(const std::vector<double>& v, std::size_t k) {
    return v.size() == 1 ? v[0] : v.at(k);
  }
};

}  // namespace coart
