#pragma once
/// \file metrics.hpp
/// Held-out scores of a synthesized track against the truth, over the frames from the first to
/// the last sample: RMSE over the channels, mean per-channel Pearson correlation (channels whose
/// truth is constant are skipped), and the lip-aperture error at bilabial (P, B, M) sample times.
///
/// Aperture: for ARKit channels `jawOpen - mouthClose`; for markers and EMA the distance between
/// an upper and a lower lip point (`ul`, `ll`: `ul.x/.y[/.z]`); for FLAME (BEAT2) the jaw opening
/// rotation `jaw.x`. Configurable by an expression: Aperture::parse("jawOpen - mouthClose", ...),
/// "jaw.x", "0.5*jawOpen - mouthClose", "dist(ul, ll)".
///
///     predicted, truth: #frames by #C (same frames)

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>

#include <Eigen/Core>

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace coart {

struct Scores {
  double rmse = 0, corr = 0, bilabial = 0;
  std::size_t frames = 0, bilabials = 0;
};

/// How to read lip aperture off a frame.
struct Aperture {
  enum Kind { difference, distance, linear } kind = difference;
  std::vector<Eigen::Index> a, b;  ///< difference: a[0] - b[0]; distance: |point a - point b|
  std::vector<double> weights;     ///< linear: sum of weights[k] * f[a[k]]
  std::string expression;          ///< what it reads: "jawOpen - mouthClose", "dist(ul, ll)"

  double operator()(const Eigen::Ref<const Eigen::RowVectorXd>& f) const {
    if (kind == difference) return f[a[0]] - f[b[0]];
    if (kind == linear) {
      double s = 0;
      for (std::size_t k = 0; k < a.size(); ++k) s += weights[k] * f[a[k]];
      return s;
    }
    double s = 0;
    for (std::size_t k = 0; k < a.size(); ++k) s += std::pow(f[a[k]] - f[b[k]], 2);
    return std::sqrt(s);
  }

  /// ARKit (jawOpen - mouthClose), else lip points `ul`/`ll` (EMA, markers) or the inner-lip
  /// midpoints `lip62`/`lip66` (68-point face landmarks), else FLAME jaw opening (`jaw.x`,
  /// radians); throws when none.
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
      ap.expression = "jawOpen - mouthClose";
      return ap;
    }
    ap.kind = distance;
    std::string upper_name, lower_name;
    for (const char* axis : {".x", ".y", ".z"}) {
      for (const char* upper : {"ul", "UL", "ULip", "UpperLip", "lip62"})
        for (const char* lower : {"ll", "LL", "LLip", "LowerLip", "lip66"})
          if (find(std::string(upper) + axis) >= 0 && find(std::string(lower) + axis) >= 0 &&
              ap.a.size() == static_cast<std::size_t>(axis[1] - 'x')) {
            ap.a.push_back(find(std::string(upper) + axis));
            ap.b.push_back(find(std::string(lower) + axis));
            upper_name = upper, lower_name = lower;
          }
    }
    if (!ap.a.empty()) {
      ap.expression = "dist(" + upper_name + ", " + lower_name + ")";
      return ap;
    }
    if (find("jaw.x") >= 0) {
      ap.kind = linear;
      ap.a = {find("jaw.x")};
      ap.weights = {1.0};
      ap.expression = "jaw.x";
      return ap;
    }
    throw OptionError(
        "lip aperture: no jawOpen/mouthClose, no ul/ll or lip62/lip66 lip points and no jaw.x "
        "(give an "
        "expression: Aperture::parse, EvalOptions::aperture)");
  }

  /// An aperture from an expression over channel names: a sum or difference of channels with
  /// optional coefficients (`jawOpen - mouthClose`, `jaw.x`, `0.5*jawOpen - 2 mouthClose`), or
  /// the distance between two points with `.x/.y/.z` channels (`dist(ul, ll)`). Throws
  /// OptionError naming an unknown channel or the place of a syntax error.
  static Aperture parse(std::string_view expr, const std::vector<std::string>& channels);
};

namespace detail {
/// Aperture::parse's reader: the text, the place p in it, the channels it names.
class ApertureParser {
 public:
  ApertureParser(std::string_view expr, const std::vector<std::string>& channels)
      : text_(expr), channels_(channels) {}

  Aperture parse() {
    Aperture ap;
    ap.expression = text_;
    skip();
    if (text_.compare(p_, 5, "dist(") == 0) {
      p_ += 5;
      distance(ap);
    } else {
      sum(ap);
    }
    return ap;
  }

 private:
  /// dist(UPPER, LOWER): the points UPPER.x/.y/.z and LOWER.x/.y/.z, after "dist(".
  void distance(Aperture& ap) {
    const std::string_view upper = name();
    skip();
    if (p_ >= text_.size() || text_[p_] != ',') fail("expected 'dist(UPPER, LOWER)'");
    ++p_;
    const std::string_view lower = name();
    skip();
    if (p_ >= text_.size() || text_[p_] != ')') fail("expected ')' after dist(UPPER, LOWER");
    ++p_;
    skip();
    if (p_ != text_.size()) fail("unexpected text after dist(...)");
    ap.kind = Aperture::distance;
    for (const char* axis : {".x", ".y", ".z"}) {
      const Eigen::Index u = find(std::string(upper) + axis), l = find(std::string(lower) + axis);
      if ((u >= 0) != (l >= 0))
        unknown(u >= 0 ? std::string(lower) + axis : std::string(upper) + axis);
      if (u >= 0) ap.a.push_back(u), ap.b.push_back(l);
    }
    if (ap.a.empty()) unknown(std::string(upper) + ".x");
  }
  /// [+-] [coefficient[*]] name, then more terms joined by + or -.
  void sum(Aperture& ap) {
    ap.kind = Aperture::linear;
    double sign = 1;
    for (;;) {
      skip();
      if (p_ < text_.size() && (text_[p_] == '+' || text_[p_] == '-')) {
        if (text_[p_] == '-') sign = -sign;
        ++p_;
        skip();
      }
      const double coef = coefficient();
      const std::string_view n = name();
      const Eigen::Index i = find(n);
      if (i < 0) unknown(n);
      ap.a.push_back(i);
      ap.weights.push_back(sign * coef);
      skip();
      if (p_ == text_.size()) break;
      if (text_[p_] != '+' && text_[p_] != '-')
        fail("expected '+' or '-' at character " + std::to_string(p_ + 1) + ", found '" +
             text_[p_] + "'");
      sign = 1;
    }
  }
  /// An optional coefficient: a number followed by '*' or a space (1 when there is none).
  double coefficient() {
    double coef = 1;
    if (p_ < text_.size() && ((text_[p_] >= '0' && text_[p_] <= '9') || text_[p_] == '.')) {
      double v = 0;
      const auto r = std::from_chars(text_.data() + p_, text_.data() + text_.size(), v);
      const std::size_t e = static_cast<std::size_t>(r.ptr - text_.data());
      std::size_t q = e;
      while (q < text_.size() && is_space(text_[q])) ++q;
      if (r.ec == std::errc() && std::isfinite(v) && e < text_.size() &&
          (text_[q] == '*' || q > e)) {
        coef = v;
        p_ = q < text_.size() && text_[q] == '*' ? q + 1 : q;
      }
    }
    return coef;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw OptionError("aperture '" + text_ + "': " + why);
  }
  Eigen::Index find(std::string_view n) const {
    for (std::size_t i = 0; i < channels_.size(); ++i)
      if (channels_[i] == n) return static_cast<Eigen::Index>(i);
    return -1;
  }
  [[noreturn]] void unknown(std::string_view n) const {
    std::string known;
    for (std::size_t i = 0; i < channels_.size() && i < 12; ++i)
      known += (i ? ", " : "") + channels_[i];
    if (channels_.size() > 12) known += ", ...";
    fail("no channel '" + std::string(n) + "' (the channels are " + known + ")");
  }
  static bool is_space(char c) { return c == ' ' || c == '\t'; }
  static bool is_name(char c) {
    return !is_space(c) && c != '+' && c != '-' && c != '*' && c != '(' && c != ')' && c != ',';
  }
  void skip() {
    while (p_ < text_.size() && is_space(text_[p_])) ++p_;
  }
  std::string_view name() {
    skip();
    const std::size_t b = p_;
    while (p_ < text_.size() && is_name(text_[p_])) ++p_;
    if (p_ == b)
      fail("expected a channel name at character " + std::to_string(b + 1) +
           (b < text_.size() ? std::string(", found '") + text_[b] + "'" : std::string()));
    return std::string_view(text_).substr(b, p_ - b);
  }

  std::string text_;
  const std::vector<std::string>& channels_;
  std::size_t p_ = 0;
};
}  // namespace detail

inline Aperture Aperture::parse(std::string_view expr, const std::vector<std::string>& channels) {
  return detail::ApertureParser(expr, channels).parse();
}

/// Scores over rows [first, last] of predicted vs truth; `bilabial_rows` are the frames nearest
/// the P/B/M sample times.
COART_FUNCTION Scores score(const Eigen::MatrixXd& predicted, const Eigen::MatrixXd& truth,
                            Eigen::Index first, Eigen::Index last,
                            const std::vector<Eigen::Index>& bilabial_rows,
                            const Aperture& aperture);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/eval/metrics.cpp>
#endif
