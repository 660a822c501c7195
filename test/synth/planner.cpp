#include <coart/learn/learner.hpp>
#include <coart/synth/planner.hpp>
#include <coart/synth/render.hpp>

#include "../learn/synthetic.hpp"

#include <doctest/doctest.h>
#include <boost/hana/define_struct.hpp>

namespace {
using DiModel = coart::Model<coart::Degree<3>, coart::MaxOrder<2>>;

struct Sampled {
  std::vector<double> times;
  std::vector<coart::PhoneId> ids;
};
Sampled samples_of(const coart::Utterance& u) {
  Sampled s;
  for (const auto& p : coart::phone_samples(u.times, u.phones))
    s.times.push_back(p.time), s.ids.push_back(p.id);
  return s;
}
}  // namespace

TEST_CASE("plan + render reproduce noise-free synthetic motion exactly (known answer)") {
  const auto syn = coart_test::make_synthetic(6, 200, 6, 0.0, 17);
  const auto model = coart::learn<DiModel>({syn.utterance});
  const auto s = samples_of(syn.utterance);
  coart::Planner<DiModel> planner(model, coart::PlanOptions::paper());
  const auto plan = planner.plan(s.times, s.ids);
  CHECK(plan.segments.size() == s.times.size() - 1);
  CHECK(plan.coverage()[0] == 1.0);  // every diphone seen: all exact
  coart::KeySet set;                 // the synthetic keys, about a zero origin
  set.phone_keys = syn.keys;
  set.origin = Eigen::VectorXd::Zero(syn.keys.cols());
  coart::SampleKeys<Eigen::VectorXd> keys(set);
  for (auto id : s.ids) keys.add(id);
  coart::Renderer<coart::Plan<DiModel>> r;
  Eigen::VectorXd frame(6);
  double worst = 0;
  for (std::size_t f = 0; f < syn.utterance.times.size(); ++f) {
    const double t = syn.utterance.times[f];
    if (t < s.times.front() || t > s.times.back()) continue;
    r.frame(plan, keys, t, frame);
    worst =
        std::max(worst, (frame.transpose() - syn.utterance.coeffs.row(static_cast<Eigen::Index>(f)))
                            .cwiseAbs()
                            .maxCoeff());
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("back-off: exact, class, pooled, linear, recorded per segment") {
  const auto syn = coart_test::make_synthetic(4, 100, 5, 0.0, 3);  // phones 1..4 = AA AE AH AO
  const auto model = coart::learn<coart::TriphoneModel>({syn.utterance});
  const auto& ps = coart::PhoneSet::arpabet();
  const coart::PhoneId aa = ps.map("AA"), ae = ps.map("AE"), ay = ps.map("AY"), b = ps.map("B");
  const std::vector<double> t{0.0, 0.1, 0.2};
  // AA-AY is unseen but in the seen class pair (aa, aa); AY-B: unseen class pair
  coart::Planner<coart::TriphoneModel> full(model);
  const std::vector<coart::PhoneId> ids{aa, ay, b};
  const auto p = full.plan(t, ids);
  REQUIRE(p.segments.size() == 2);
  CHECK(p.segments[0].level == coart::Level::class_ngram);
  CHECK(p.segments[1].level == coart::Level::pooled);
  coart::Planner<coart::TriphoneModel> paper(model, coart::PlanOptions::paper());
  const auto q = paper.plan(t, ids);
  CHECK(q.segments[0].level == coart::Level::linear);
  CHECK(q.segments[1].level == coart::Level::linear);
  CHECK(q.coverage()[3] == 1.0);
  // a seen triphone is one segment of order 3 when it is cheaper than its two diphones
  const auto& ph = syn.utterance.phones.phones;
  const std::vector<coart::PhoneId> tri{ph[10].id, ph[11].id, ph[12].id};
  const auto r = paper.plan(t, tri);
  CHECK(!r.segments.empty());
  CHECK(r.segments[0].level == coart::Level::exact);
  (void)ae;
}

TEST_CASE("the linear plan interpolates between samples") {
  const std::vector<double> t{0.0, 1.0, 3.0};
  const std::vector<coart::PhoneId> ids{1, 2, 3};
  const auto plan = coart::linear_plan<coart::TriphoneModel>(t, ids);
  coart::Renderer<coart::Plan<coart::TriphoneModel>> r;
  const auto w = r.weights(plan, 2.0);
  REQUIRE(w.count == 2);
  CHECK(w.sample[0] == 1);
  CHECK(w.weight[0] == doctest::Approx(0.5));
  CHECK(w.weight[1] == doctest::Approx(0.5));
  CHECK(r.weights(plan, -1.0).count == 0);  // outside: silence
}

namespace {
struct ArkitFloats {
  BOOST_HANA_DEFINE_STRUCT(ArkitFloats, (float, jawOpen), (float, mouthClose),
                           (float, mouthPucker));
};
}  // namespace

TEST_CASE_TEMPLATE("rendering to any key-shape type gives the same numbers", K, Eigen::Vector3f,
                   std::array<float, 3>, ArkitFloats) {
  const std::vector<double> t{0.0, 1.0};
  const std::vector<coart::PhoneId> ids{1, 2};
  const auto plan = coart::linear_plan<coart::DiphoneModel>(t, ids);
  using T = coart::KeyShapeTraits<K>;
  coart::KeySetOf<K> set;  // silence, then phones 1 and 2, about an origin off zero
  set.phone_keys.resize(3);
  T::coeffs(set.origin) = Eigen::Vector3f(0.5f, 0.5f, 0.5f);
  T::coeffs(set.phone_keys[0]) = T::coeffs(set.origin);
  T::coeffs(set.phone_keys[1]) = Eigen::Vector3f(1, 0, 0);
  T::coeffs(set.phone_keys[2]) = Eigen::Vector3f(0, 1, 2);
  coart::SampleKeys<K> keys(set);
  for (auto id : ids) keys.add(id);
  K out{};
  coart::Renderer<coart::Plan<coart::DiphoneModel>> r;
  r.frame(plan, keys, 0.25, out);
  CHECK(T::coeffs(out).isApprox(Eigen::Vector3f(0.75f, 0.25f, 0.5f)));
  r.frame(plan, keys, 5.0, out);  // after the last sample: silence, the origin here
  CHECK(T::coeffs(out).isApprox(T::coeffs(set.origin)));
  // a weight sum below 1 moves toward the origin, for every K: 2 x the delta of phone 1
  set.gain = {1, 2, 1};
  coart::SampleKeys<K> emphasized(set);
  for (auto id : ids) emphasized.add(id);
  r.frame(plan, emphasized, 0.0, out);
  CHECK(T::coeffs(out).isApprox(Eigen::Vector3f(1.5f, -0.5f, -0.5f)));
}
