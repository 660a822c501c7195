// Test helper: a model learned on the bundled BEAT take (0-39.9 s, lag 0.15 s, lambda 5, the
// tool's best settings without the Cohen-Massaro fit), built once per test run.
#pragma once

#include <coart/io/beat_json.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/learner.hpp>

#include "../io/malformed.hpp"

namespace coart_test {

struct BeatModel {
  coart::MotionTrack motion;
  coart::PhoneSequence phones;
  coart::Dataset dataset;
  coart::TriphoneModel model;
  double lag = 0.15;
};

inline const BeatModel& beat_model() {
  static const BeatModel m = [] {
    const std::string b = data_path("beat-reamey-26-103/26_reamey_0_103_103_head");
    BeatModel s{coart::read_beat_json(b + ".json"), coart::read_textgrid(b + ".TextGrid"), {}, {}};
    s.dataset = coart::build_dataset({coart::TakeInput{s.motion, s.phones, -INFINITY, 39.9}});
    coart::LearnOptions lo;
    lo.shrink = 5;
    s.model = coart::learn<coart::TriphoneModel>(s.dataset.utterances(s.lag), lo);
    s.model.info.lag = s.lag;
    s.model.info.key_shapes =
        coart::phone_mean_key_shapes(s.dataset, s.lag, s.model.info.phones.size());
    return s;
  }();
  return m;
}

/// The phones of the held-out part (39.9 s on), as a sequence.
inline coart::PhoneSequence held_out_phones() {
  coart::PhoneSequence p = beat_model().phones;
  std::erase_if(p.phones, [](const coart::TimedPhone& x) { return x.start < 39.9; });
  return p;
}

}  // namespace coart_test
