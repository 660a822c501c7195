#pragma once
/// \file learn_recipe.hpp
/// LearnRecipe: the settings a preset stands for when a model is learned (`coart learn --preset
/// best|paper`): the degree and order of the curves, the shrinkage lambda, whether key shapes are
/// solved and the blends fitted beside the curves, and how. learn_recipe(name) gives a preset;
/// an application sets the fields its user gave explicitly on top of it, then turns the recipe
/// into the options of learn (learn_options) and fit_blends (blend_fit_options).
///
///     coart::LearnRecipe r = coart::learn_recipe("best");  // lambda 5, key ridge by CV
///     r.shrink = 2;                                        // the user's --shrink wins
///     auto m = coart::learn<Model>(utterances, coart::learn_options(r));
///     if (r.fits_blends()) coart::fit_blends(dataset, lag, m.info, coart::blend_fit_options(r));
///
/// The header is light (a program's option parsing includes it): learn_options and
/// blend_fit_options are templates over the options type, so they need learn/learner.hpp and
/// learn/fit_blends.hpp only where they are called.
///
/// The presets (docs/learning.md, "Presets"):
///   - "best": lambda 5; key shapes solved for every method's own blending with one ridge chosen
///     by 4-fold cross-validation; the baselines and the learned dominance blend fitted beside the
///     curves (blend shrink 0.1, no extra dominance features, no output gain, articulation aimed at
///     a range ratio of 0.9); context-dependent key offsets when cross-validation says they
///     help. The best settings measured (docs/evaluation.md).
///   - "paper": lambda 0 and no blends, solved or context keys: the paper's curves alone.
/// Both: cubic curves (degree 3), orders 2..3.

#include <coart/core/error.hpp>

#include <algorithm>
#include <array>
#include <string>
#include <string_view>

namespace coart {

struct LearnOptions;     // learn/learner.hpp
struct BlendFitOptions;  // learn/fit_blends.hpp

struct LearnRecipe {
  std::string name;                ///< the preset it started from
  int degree = 3;                  ///< polynomial degree of the curves
  int order = 3;                   ///< highest n-gram order
  double shrink = 5;               ///< lambda, the pull toward parent curves (0 = the paper)
  double key_ridge = -1;           ///< key shapes for every method: > 0 this ridge, < 0 chosen by
                                   ///< cross-validation, 0 = none (and no blends)
  double blend_shrink = 0.1;       ///< the blends' pull toward the shared dominance
  std::string dominance = "none";  ///< what the learned dominance learns (dominance_features)
  bool gain = false;               ///< apply each blend's cross-validated output gain
  double range_target = 0.9;       ///< the held-out range ratio the articulation aims at
  double articulation_cost = 0.2;  ///< at most this cross-validated RMSE cost (0.2 = 20%)
  /// Learn context-dependent key offsets (learn/context_keys.hpp), their shrinkage chosen by
  /// cross-validation over the training recordings (kept only when they predict held-out
  /// samples better than the phone means). Needs key shapes.
  bool context = true;

  /// Does the recipe solve key shapes and fit the blends (key_ridge != 0)?
  bool fits_blends() const { return key_ridge != 0; }
};

/// The names learn_recipe knows.
inline constexpr std::array<std::string_view, 2> learn_recipe_names = {"paper", "best"};

/// The recipe of a preset, "best" or "paper"; OptionError for another name.
inline LearnRecipe learn_recipe(std::string_view name) {
  LearnRecipe r;
  r.name = std::string(name);
  if (name == "best") return r;
  if (name == "paper") {
    r.shrink = 0;
    r.key_ridge = 0;
    r.context = false;
    return r;
  }
  throw OptionError("unknown learning preset '" + std::string(name) + "': expected paper or best");
}

/// Set what the learned dominance blend learns beyond per-class alpha and theta from a comma list
/// of c (the exponent per class), auto (c when the training folds say it predicts held-out blocks
/// better), timing (the target's position in the phone), undershoot (short phones reach less of
/// their key) and none. OptionError naming the unknown item:
/// "dominance 'c,x': 'x' is not one of auto, c, timing, undershoot, none".
template <class Options = BlendFitOptions>
void set_dominance_features(Options& o, const std::string& list) {
  using Choice = decltype(o.learned_c);  // Learn, fit_blends.hpp
  bool c = false, by_folds = false, timing = false, undershoot = false;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string f = list.substr(start, comma - start);
    start = comma + 1;
    if (f.empty()) continue;
    if (f == "c")
      c = true;
    else if (f == "auto")
      by_folds = true;
    else if (f == "timing")
      timing = true;
    else if (f == "undershoot")
      undershoot = true;
    else if (f != "none")
      throw OptionError("dominance '" + list + "': '" + f +
                        "' is not one of auto, c, timing, undershoot, none");
  }
  o.learned_c = c ? Choice::yes : by_folds ? Choice::by_folds : Choice::no;
  o.learned_timing = timing;
  o.learned_undershoot = undershoot;
}

/// The options of learn<M>: the recipe's shrinkage.
template <class Options = LearnOptions>
Options learn_options(const LearnRecipe& r) {
  Options o;
  o.shrink = r.shrink;
  return o;
}

/// The options of fit_blends: the key ridge (0 = chosen by cross-validation), the blends'
/// shrinkage, the dominance features, the gain and the range target. OptionError when
/// `dominance` lists an unknown feature.
template <class Options = BlendFitOptions>
Options blend_fit_options(const LearnRecipe& r) {
  Options o;
  o.ridge = std::max(r.key_ridge, 0.0);
  o.shrink = r.blend_shrink;
  o.gain = r.gain;
  o.range_target = r.range_target;
  o.articulation_cost = r.articulation_cost;
  set_dominance_features(o, r.dominance);
  return o;
}

}  // namespace coart
