// Test helper for synth/key_set.hpp, sample_keys.hpp and render.hpp: small hand-made key sets
// with known answers, key-shape structs named like some of their channels, and a linear plan.
#pragma once

#include <coart/synth/render.hpp>
#include <coart/synth/sample_keys.hpp>

#include <boost/hana/define_struct.hpp>

namespace coart_test {
struct LipsJaw {  // the channels "jaw" and "lips" by name; "tongue" has no channel
  BOOST_HANA_DEFINE_STRUCT(LipsJaw, (double, lips), (double, jaw));
};
struct WithTongue {
  BOOST_HANA_DEFINE_STRUCT(WithTongue, (double, jaw), (double, tongue));
};
struct FiveFloats {  // a small struct key of float coefficients
  BOOST_HANA_DEFINE_STRUCT(FiveFloats, (float, a), (float, b), (float, c), (float, d), (float, e));
};

// phones sil AA TH DH B; classes sil aa TH PP, TH holding TH and DH
inline coart::ModelInfo info() {
  coart::ModelInfo i;
  i.phones = {"sil", "AA", "TH", "DH", "B"};
  i.classes = {"sil", "aa", "TH", "PP"};
  i.class_of = {0, 1, 2, 2, 3};
  return i;
}

// channels jaw, lips, other; key of phone p = (p, 10 p, -p); origin (0.5, 0.5, 0)
inline coart::KeySet three_channels() {
  coart::KeySet k;
  k.channels = {"jaw", "lips", "other"};
  k.phones = info().phones;
  k.phone_keys.resize(5, 3);
  for (Eigen::Index p = 0; p < 5; ++p) {
    const double d = static_cast<double>(p);
    k.phone_keys.row(p) << d, 10 * d, -d;
  }
  k.origin = Eigen::Vector3d(0.5, 0.5, 0);
  k.gain.assign(5, 1.0);
  k.source = "test keys";
  return k;
}

// a plan of linear segments between consecutive samples (the renderer's plan requirements only)
struct LinearSegment {
  int first = 0, order = 2;
  double weight(int m, double t) const { return m == 0 ? 1 - t : t; }
};
struct LinearPlan {
  static constexpr int max_order = 2;
  using Segment = LinearSegment;
  std::vector<double> times;
  std::vector<LinearSegment> segments;
};
}  // namespace coart_test
