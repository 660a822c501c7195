// synth/render.hpp: a plan's weights and frames, on a hand-made linear plan.
#include <coart/synth/render.hpp>

#include "key_sets.hpp"

#include <doctest/doctest.h>

TEST_CASE("Renderer: weights and frames of a plan, silence outside it") {
  coart_test::LinearPlan plan;
  plan.times = {1.0, 2.0, 4.0};
  plan.segments = {{0, 2}, {1, 2}};
  coart::Renderer<coart_test::LinearPlan> r;
  CHECK(r.weights(plan, 0.5).count == 0);
  CHECK(r.weights(plan, 4.5).count == 0);
  auto b = r.weights(plan, 1.25);
  REQUIRE(b.count == 2);
  CHECK(b.sample[0] == 0);
  CHECK(b.weight[0] == doctest::Approx(0.75));
  b = r.weights(plan, 3.5);  // the second segment: 2..4
  CHECK(b.sample[0] == 1);
  CHECK(b.weight[1] == doctest::Approx(0.75));
  b = r.weights(plan, 1.5);  // back in time: the cursor starts over
  CHECK(b.sample[0] == 0);
  CHECK(b.weight[1] == doctest::Approx(0.5));
  const auto k = coart_test::three_channels();
  const auto set = coart::key_set_of<Eigen::VectorXd>(k);
  coart::SampleKeys<Eigen::VectorXd> keys(set);
  for (int p : {1, 4, 2}) keys.add(static_cast<coart::PhoneId>(p));
  Eigen::VectorXd out(3);
  r.frame(plan, keys, 3.0, out);  // halfway between phone 4 and phone 2
  CHECK(out.isApprox(Eigen::Vector3d(3, 30, -3)));
  r.frame(plan, keys, 0.0, out);  // before the first sample: silence (phone 0)
  CHECK(out.isApprox(Eigen::Vector3d(0, 0, 0)));
}

namespace {
struct RenderLipsJaw {  // a struct of two of three_channels()'s channels, in float
  BOOST_HANA_DEFINE_STRUCT(RenderLipsJaw, (float, lips), (float, jaw));
};
}  // namespace

TEST_CASE("Renderer: a struct key set renders the channel frames' members, at every time") {
  coart_test::LinearPlan plan;
  plan.times = {1.0, 2.0, 4.0, 4.5};
  plan.segments = {{0, 2}, {1, 2}, {2, 2}};
  const auto k = coart_test::three_channels();
  const auto m = coart::key_set_of<RenderLipsJaw>(k);
  coart::SampleKeys<Eigen::VectorXd> channels(k);
  coart::SampleKeys<RenderLipsJaw> mouth(m);
  for (int p : {1, 4, 2, 3}) {
    channels.add(static_cast<coart::PhoneId>(p));
    mouth.add(static_cast<coart::PhoneId>(p));
  }
  coart::Renderer<coart_test::LinearPlan> rc, rm;
  Eigen::VectorXd c(3);
  RenderLipsJaw f{};
  for (double t = 0.5; t <= 5; t += 0.125) {
    CAPTURE(t);
    rc.frame(plan, channels, t, c);
    rm.frame(plan, mouth, t, f);
    CHECK(f.jaw == doctest::Approx(c[0]).epsilon(1e-6));
    CHECK(f.lips == doctest::Approx(c[1]).epsilon(1e-6));
  }
  rc.frame(plan, channels, 4.25, c);  // halfway between phone 2 and phone 3
  CHECK(c.isApprox(Eigen::Vector3d(2.5, 25, -2.5)));
}
