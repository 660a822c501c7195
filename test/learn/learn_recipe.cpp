#include <coart/learn/fit_blends.hpp>
#include <coart/learn/learn_recipe.hpp>
#include <coart/learn/learner.hpp>

#include "synthetic.hpp"

#include <doctest/doctest.h>

#include <string>

namespace {
std::string dominance_error(const std::string& list) {
  coart::BlendFitOptions o;
  try {
    coart::set_dominance_features(o, list);
  } catch (const coart::OptionError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("the presets: best shrinks and fits the blends, paper is the paper's curves alone") {
  const coart::LearnRecipe best = coart::learn_recipe("best");
  CHECK(best.name == "best");
  CHECK(best.degree == 3);
  CHECK(best.order == 3);
  CHECK(best.shrink == 5);
  CHECK(best.key_ridge < 0);  // chosen by cross-validation
  CHECK(best.fits_blends());
  CHECK(best.blend_shrink == 0.1);
  CHECK(best.dominance == "none");
  CHECK_FALSE(best.gain);
  CHECK(best.range_target == 0.9);

  const coart::LearnRecipe paper = coart::learn_recipe("paper");
  CHECK(paper.name == "paper");
  CHECK(paper.degree == 3);
  CHECK(paper.order == 3);
  CHECK(paper.shrink == 0);
  CHECK(paper.key_ridge == 0);
  CHECK_FALSE(paper.fits_blends());

  CHECK(coart::learn_recipe_names.size() == 2);
  for (auto name : coart::learn_recipe_names) CHECK(coart::learn_recipe(name).name == name);
  CHECK_THROWS_WITH_AS(coart::learn_recipe("fast"),
                       "coart: unknown learning preset 'fast': expected paper or best",
                       coart::OptionError);
}

TEST_CASE("a recipe gives the options of learn and fit_blends") {
  coart::LearnRecipe r = coart::learn_recipe("best");
  CHECK(coart::learn_options(r).shrink == 5);
  coart::BlendFitOptions b = coart::blend_fit_options(r);
  CHECK(b.ridge == 0);  // 0 = fit_blends chooses it by cross-validation
  CHECK(b.shrink == 0.1);
  CHECK(b.learned_c == coart::Learn::no);
  CHECK_FALSE(b.learned_timing);
  CHECK_FALSE(b.learned_undershoot);
  CHECK_FALSE(b.gain);
  CHECK(b.range_target == 0.9);
  r.key_ridge = 12;
  r.blend_shrink = 0.5;
  r.gain = true;
  r.range_target = 0.7;
  r.dominance = "c,timing";
  b = coart::blend_fit_options(r);
  CHECK(b.ridge == 12);
  CHECK(b.shrink == 0.5);
  CHECK(b.gain);
  CHECK(b.range_target == 0.7);
  CHECK(b.learned_c == coart::Learn::yes);
  CHECK(b.learned_timing);
  CHECK_FALSE(b.learned_undershoot);

  // the recipe's lambda reaches the learner: shrinkage changes the curves of rare n-grams
  const auto s = coart_test::make_synthetic(6, 60, 4, 0.05, 4);
  using M = coart::Model<coart::Degree<3>, coart::MaxOrder<3>>;
  const M shrunk =
      coart::learn<M>({s.utterance}, coart::learn_options(coart::learn_recipe("best")));
  const M exact =
      coart::learn<M>({s.utterance}, coart::learn_options(coart::learn_recipe("paper")));
  CHECK(shrunk.info.shrink == 5);
  CHECK(exact.info.shrink == 0);
  CHECK(coart::total_fitting_error(shrunk) > coart::total_fitting_error(exact));
}

TEST_CASE("the dominance features: a comma list of c, auto, timing, undershoot, none") {
  coart::BlendFitOptions o;
  coart::set_dominance_features(o, "auto");
  CHECK(o.learned_c == coart::Learn::by_folds);
  coart::set_dominance_features(o, "auto,c");  // c asked for: always
  CHECK(o.learned_c == coart::Learn::yes);
  coart::set_dominance_features(o, "undershoot,,timing");
  CHECK(o.learned_c == coart::Learn::no);
  CHECK(o.learned_timing);
  CHECK(o.learned_undershoot);
  coart::set_dominance_features(o, "none");
  CHECK(o.learned_c == coart::Learn::no);
  CHECK_FALSE(o.learned_timing);
  CHECK_FALSE(o.learned_undershoot);
  coart::set_dominance_features(o, "");
  CHECK(o.learned_c == coart::Learn::no);
  CHECK(dominance_error("c,tmiing") ==
        "coart: dominance 'c,tmiing': 'tmiing' is not one of auto, c, timing, undershoot, none");
  CHECK(dominance_error("c, timing") ==
        "coart: dominance 'c, timing': ' timing' is not one of auto, c, timing, undershoot, none");
}
