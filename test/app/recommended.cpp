#include <coart/app/recommended.hpp>

#include "../synth/beat_model.hpp"

#include <doctest/doctest.h>

namespace {
// A model's info as `coart learn --preset best` leaves it for ARKit channels: a dominance blend
// with its calibrated articulation, solved keys, context keys.
coart::ModelInfo best_info(std::vector<std::string> channels) {
  coart::ModelInfo info;
  info.key_shapes.emplace();
  info.key_shapes->channels = std::move(channels);
  info.key_shapes->context.keys.resize(1);
  coart::ModelInfo::Blend linear, dominance;
  linear.method = coart::BlendMethod::linear;
  linear.linear = true;
  linear.articulation = 3;  // not the dominance blend's: never chosen
  dominance.method = coart::BlendMethod::dominance;
  dominance.articulation = 1.7;
  info.blends = {linear, dominance};
  return info;
}
using Keys = coart::SynthRequest::Keys;
coart::SynthRequest request(bool paper, std::optional<coart::SynthMethod> method = {},
                            Keys keys = Keys::model) {
  coart::SynthRequest r;
  r.paper = paper;
  r.method = method;
  r.keys = keys;
  return r;
}
}  // namespace

TEST_CASE("recommended for a best model of ARKit channels: its dominance blend, as calibrated") {
  const coart::ModelInfo info = best_info({"jawOpen", "mouthClose", "mouthFunnel"});
  const coart::SynthSettings s = coart::recommended(info);
  CHECK(s.method == coart::SynthMethod::dominance);
  CHECK(s.dominance == info.blend(coart::BlendMethod::dominance));
  CHECK(s.keys == coart::KeySet::Kind::solved);
  CHECK(s.articulation == 1.7);
  CHECK(s.zero_rest);        // blendshape weights: zero is the neutral face
  CHECK(s.distinct_shapes);  // ARKit weights: the bundled bounds apply
  CHECK(s.context_keys);
}

TEST_CASE("recommended: what the request fixes wins") {
  const coart::ModelInfo info = best_info({"jawOpen", "mouthClose"});
  SUBCASE("the paper: n-gram curves, phone means, no articulation or context keys") {
    const coart::SynthSettings s = coart::recommended(info, request(true));
    CHECK(s.method == coart::SynthMethod::ngram);
    CHECK(s.dominance == nullptr);
    CHECK(s.keys == coart::KeySet::Kind::means);
    CHECK(s.articulation == 1);
    CHECK_FALSE(s.context_keys);
    CHECK(s.zero_rest);  // the rest and the bounds belong to the keys, not the method
    CHECK(s.distinct_shapes);
  }
  SUBCASE("the paper with the dominance blend asked for: that blend, no articulation") {
    const coart::SynthSettings s =
        coart::recommended(info, request(true, coart::SynthMethod::dominance));
    CHECK(s.dominance == info.blend(coart::BlendMethod::dominance));
    CHECK(s.keys == coart::KeySet::Kind::means);
    CHECK(s.articulation == 1);
  }
  SUBCASE("the n-gram curves asked for: solved keys without the blend's articulation") {
    const coart::SynthSettings s =
        coart::recommended(info, request(false, coart::SynthMethod::ngram));
    CHECK(s.method == coart::SynthMethod::ngram);
    CHECK(s.dominance == nullptr);
    CHECK(s.keys == coart::KeySet::Kind::solved);
    CHECK(s.articulation == 1);
    CHECK(s.context_keys);
  }
  SUBCASE("the phone means: nothing chosen for the model's own keys") {
    const coart::SynthSettings s = coart::recommended(info, request(false, {}, Keys::means));
    CHECK(s.method == coart::SynthMethod::dominance);
    CHECK(s.keys == coart::KeySet::Kind::means);
    CHECK(s.articulation == 1);
    CHECK_FALSE(s.zero_rest);
    CHECK_FALSE(s.distinct_shapes);
    CHECK_FALSE(s.context_keys);
  }
  SUBCASE("keys from elsewhere (a key-set file): used as given") {
    const coart::SynthSettings s = coart::recommended(info, request(false, {}, Keys::other));
    CHECK(s.method == coart::SynthMethod::dominance);
    CHECK(s.articulation == 1);
    CHECK_FALSE(s.zero_rest);
    CHECK_FALSE(s.distinct_shapes);
    CHECK_FALSE(s.context_keys);
  }
}

TEST_CASE("recommended: the rest and the bounds by the channels' names") {
  CHECK_FALSE(coart::recommended(best_info({"ul.x", "ul.y", "ll.x"})).zero_rest);  // markers
  CHECK_FALSE(coart::recommended(best_info({"lip48.x", "lip48.y"})).distinct_shapes);
  const coart::SynthSettings flame = coart::recommended(best_info({"expr0", "expr1", "jaw.x"}));
  CHECK(flame.zero_rest);              // FLAME parameters: zero is the neutral face
  CHECK_FALSE(flame.distinct_shapes);  // but they are not ARKit weights
  CHECK_FALSE(coart::zero_is_rest({}));
  CHECK_FALSE(coart::zero_is_rest({"jawOpen", "eyeBlinkLeft"}));
  CHECK(coart::zero_is_rest({"jawOpen", "mouthClose", "cheekPuff", "tongueOut"}));
}

TEST_CASE("recommended for the model learned on the BEAT take (curves and phone means only)") {
  const auto& info = coart_test::beat_model().model.info;
  const coart::SynthSettings s = coart::recommended(info);
  CHECK(s.method == coart::SynthMethod::ngram);  // no dominance blend
  CHECK(s.dominance == nullptr);
  CHECK(s.articulation == 1);
  CHECK(s.zero_rest);  // ARKit mouth channels
  CHECK(s.distinct_shapes);
  CHECK_FALSE(s.context_keys);
  // asked for, the missing blend is left to the caller
  const coart::SynthSettings d =
      coart::recommended(info, request(false, coart::SynthMethod::dominance));
  CHECK(d.method == coart::SynthMethod::dominance);
  CHECK(d.dominance == nullptr);
}
