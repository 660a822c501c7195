// Test helper: a small hand-made take with known answers, shared by the tests of learn/dataset,
// learn/key_shapes and learn/blend_keys.
#pragma once

#include <coart/learn/dataset.hpp>

#include "synthetic.hpp"

#include <cmath>

namespace coart_test {

// 100 fps, 0..1 s; jawOpen = t, mouthClose = 2 t; a gap of missing frames 0.5..0.7 s (longer
// than max_gap) splits the take; an unselected channel "eyeBlink"
inline coart::MotionTrack take() {
  coart::MotionTrack m;
  m.channels = {"jawOpen", "eyeBlink", "mouthClose"};
  m.rate = 100;
  m.source = "take";
  m.values.resize(101, 3);
  for (int f = 0; f <= 100; ++f) {
    const double t = f / 100.0;
    m.times.push_back(t);
    m.values.row(f) << t, 0.5, 2 * t;
    if (t > 0.5 && t < 0.7) m.values(f, 0) = m.values(f, 2) = NAN;
  }
  return m;
}
inline coart::DatasetOptions mouth() {
  coart::DatasetOptions o;
  o.channels = "jaw*,mouth*";
  return o;
}
inline coart::PhoneSequence take_phones() {
  coart::PhoneSequence s;
  s.phones = {phone(1, 0.0, 0.2), phone(2, 0.2, 0.4), phone(1, 0.4, 0.5), phone(3, 0.7, 0.8),
              phone(2, 0.8, 1.0)};
  return s;
}

}  // namespace coart_test
