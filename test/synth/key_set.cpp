// synth/key_set.hpp: names, controls, key_set_of, key_overrides_of, mesh key sets and the clamp,
// with known answers on hand-made key sets; one type for every key shape (KeySet is the key set
// of channel vectors).
#include <coart/synth/key_set.hpp>

#include "key_sets.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

TEST_CASE("resolve_key_name: phones, classes, prefixes, case, and ambiguity") {
  const auto i = coart_test::info();
  CHECK(*coart::resolve_key_name("AA", i).phone == 1);   // the phone (exact) before the class
  CHECK(*coart::resolve_key_name("aa", i).viseme == 1);  // the class (exact)
  CHECK(*coart::resolve_key_name("b", i).phone == 4);    // ignoring case
  CHECK(*coart::resolve_key_name("pp", i).viseme == 3);
  CHECK(*coart::resolve_key_name("phone:th", i).phone == 2);
  CHECK(*coart::resolve_key_name("class:TH", i).viseme == 2);
  CHECK(*coart::resolve_key_name("sil", i).phone == 0);  // a class of one phone: not ambiguous
  CHECK_THROWS_WITH_AS(coart::resolve_key_name("TH", i), doctest::Contains("'phone:TH'"),
                       coart::OptionError);
  CHECK_THROWS_WITH_AS(coart::resolve_key_name("ZZ", i), doctest::Contains("neither"),
                       coart::OptionError);
  CHECK_THROWS_AS(coart::resolve_key_name("phone:PP", i), coart::OptionError);
  CHECK(coart::resolve_key_name("class:TH", i).describe(i) == "the viseme class TH");
}

TEST_CASE("KeySet: gains by phone and class, overrides, articulation, rest pose and clamp") {
  auto k = coart_test::three_channels();
  const auto i = coart_test::info();
  k.set_gain("class:TH", 2, i);  // TH and DH
  k.set_gain("B", 0.5, i);
  CHECK(k.gain == std::vector<double>{1, 1, 2, 2, 0.5});
  // sample_key: gain * (key - origin)
  CHECK(k.sample_key(3).isApprox(2 * (Eigen::Vector3d(3, 30, -3) - k.origin)));
  coart::KeyOverride o{7, Eigen::Vector3d(NAN, 4, NAN), 3};
  CHECK(k.sample_key(1, &o).isApprox(3 * (Eigen::Vector3d(1, 4, -1) - k.origin)));
  coart::KeyOverride bad{2, Eigen::Vector2d(1, 2), 1};
  CHECK_THROWS_WITH_AS(k.sample_key(1, &bad), doctest::Contains("key override for phone 2"),
                       coart::DimensionError);
  CHECK_THROWS_AS(k.sample_key(5), coart::DimensionError);
  CHECK(*k.phone("dh") == 3);
  CHECK_FALSE(k.phone("ZZ"));
  // articulation scales every key about the origin, per channel
  const Eigen::MatrixXd before = k.phone_keys;
  k.articulate(Eigen::Vector3d(2, 1, 0));
  CHECK(k.phone_keys(4, 0) == doctest::Approx(0.5 + 2 * (4 - 0.5)));
  CHECK(k.phone_keys(4, 1) == doctest::Approx(before(4, 1)));
  CHECK(k.phone_keys(4, 2) == doctest::Approx(0));
  CHECK_THROWS_AS(k.articulate(Eigen::Vector2d(1, 1)), coart::DimensionError);
  CHECK_THROWS_AS(k.articulate(Eigen::Vector3d(1, -1, 1)), coart::OptionError);
  // the rest pose replaces the silence key and widens the range to hold it
  k.lo = Eigen::Vector3d(0, 0, -4);
  k.hi = Eigen::Vector3d(4, 40, 0);
  k.set_rest(Eigen::Vector3d(-1, 0, 1));
  CHECK(k.phone_keys.row(0) == Eigen::RowVector3d(-1, 0, 1));
  CHECK(k.lo == Eigen::Vector3d(-1, 0, -4));
  CHECK(k.hi == Eigen::Vector3d(4, 40, 1));
  Eigen::MatrixXd frames(1, 3);
  frames << -5, 50, 0.5;
  k.clamp(frames);
  CHECK(frames == Eigen::RowVector3d(-1, 40, 0.5));
}

TEST_CASE("key_set_of: struct members take the channels of their name") {
  auto k = coart_test::three_channels();
  k.lo = Eigen::Vector3d(0, 0, -4);
  k.hi = Eigen::Vector3d(4, 40, 0);
  const auto m = coart::key_set_of<coart_test::LipsJaw>(k);
  CHECK(m.channels == std::vector<std::string>{"lips", "jaw"});
  REQUIRE(m.phone_keys.size() == 5);
  CHECK(m.phone_keys[2].lips == 20);
  CHECK(m.phone_keys[2].jaw == 2);
  CHECK(m.origin.jaw == 0.5);
  REQUIRE(m.lo);
  CHECK(m.hi->lips == 40);
  // a member with no channel: refused, or left at 0 and reported
  CHECK_THROWS_WITH_AS(coart::key_set_of<coart_test::WithTongue>(k), doctest::Contains("'tongue'"),
                       coart::OptionError);
  std::vector<std::string> missing;
  const auto t = coart::key_set_of<coart_test::WithTongue>(k, &missing);
  CHECK(missing == std::vector<std::string>{"tongue"});
  CHECK(t.phone_keys[3].jaw == 3);
  CHECK(t.phone_keys[3].tongue == 0);
  // fixed-size K without names: all channels in order, sizes must agree
  CHECK(coart::key_set_of<Eigen::Vector3d>(k).phone_keys[1] == Eigen::Vector3d(1, 10, -1));
  CHECK_THROWS_AS(coart::key_set_of<Eigen::Vector2d>(k), coart::DimensionError);
}

TEST_CASE("key_overrides_of: channel overrides act on K as they act on the channels") {
  auto k = coart_test::three_channels();
  k.gain[1] = 1.5;
  const std::vector<coart::KeyOverride> ov{{4, Eigen::Vector3d(2, NAN, 9), 2}, {5, {}, 0.5}};
  const auto m = coart::key_set_of<coart_test::LipsJaw>(k);
  const auto mo = coart::key_overrides_of<coart_test::LipsJaw>(k, ov);
  REQUIRE(mo.size() == 2);
  CHECK(mo[0].index == 4);
  CHECK(mo[0].gain == 2);
  REQUIRE(mo[0].values);
  CHECK(mo[0].values->jaw == 2);
  CHECK(std::isnan(mo[0].values->lips));  // NaN: keep the key's
  CHECK_FALSE(mo[1].values);
  // the sampled key equals the channel key's sample, member by member
  for (std::size_t i = 0; i < ov.size(); ++i) {
    coart_test::LipsJaw out{};
    m.sample_key(1, &mo[i], out);
    const Eigen::VectorXd c = k.sample_key(1, &ov[i]);
    CHECK(out.jaw == doctest::Approx(c[0]));
    CHECK(out.lips == doctest::Approx(c[1]));
  }
  // a member without a channel keeps the key
  std::vector<std::string> missing;
  const auto t = coart::key_set_of<coart_test::WithTongue>(k, &missing);
  const auto to = coart::key_overrides_of<coart_test::WithTongue>(k, ov);
  CHECK(to[0].values->jaw == 2);
  CHECK(std::isnan(to[0].values->tongue));
  coart_test::WithTongue out{};
  t.sample_key(2, &to[0], out);
  CHECK(out.tongue == 0);
  // dynamic vectors: the values as they are
  const auto vo = coart::key_overrides_of<Eigen::VectorXd>(k, ov);
  CHECK(vo[0].values.size() == 3);
  CHECK(vo[0].values[2] == 9);
  const std::vector<coart::KeyOverride> bad{{0, Eigen::Vector2d(1, 2), 1}};
  CHECK_THROWS_WITH_AS(coart::key_overrides_of<coart_test::LipsJaw>(k, bad),
                       doctest::Contains("2 values for 3 channels"), coart::DimensionError);
}

TEST_CASE("the clamp applies to any K: per coefficient, also for meshes, when lo/hi are given") {
  using Mesh = Eigen::Matrix<float, Eigen::Dynamic, 3>;
  auto k = coart_test::three_channels();
  k.lo = Eigen::Vector3d(0, 0, -4);
  k.hi = Eigen::Vector3d(1, 1, 0);
  const Mesh neutral = Mesh::Zero(2, 3);
  Mesh jaw = neutral, lips = neutral;
  jaw(0, 1) = 1;   // vertex 0 moves in y with the jaw
  lips(1, 0) = 1;  // vertex 1 moves in x with the lips
  auto meshes = coart::mesh_key_set(k, neutral, {"jaw", "lips"}, std::vector<Mesh>{jaw, lips});
  // the channel range has no per-vertex counterpart: a mesh key set has none, frames are linear
  CHECK_FALSE(meshes.lo);
  CHECK_FALSE(meshes.hi);
  coart::SampleKeys<Mesh> unclamped(meshes);
  unclamped.add(4);
  Mesh out = neutral;
  unclamped.frame(std::vector<std::uint32_t>{0}, std::vector<double>{1.0}, out);
  CHECK(out(0, 1) == doctest::Approx(4 - 0.5));  // jaw channel 4, origin 0.5: unclamped
  CHECK(out(1, 0) == doctest::Approx(40 - 0.5));
  // a range the caller gives in mesh space clamps every coordinate
  Mesh lo = Mesh::Constant(2, 3, -1), hi = Mesh::Constant(2, 3, 2);
  meshes.lo = lo;
  meshes.hi = hi;
  coart::SampleKeys<Mesh> clamped(meshes);
  clamped.add(4);
  clamped.frame(std::vector<std::uint32_t>{0}, std::vector<double>{1.0}, out);
  CHECK(out(0, 1) == 2);
  CHECK(out(1, 0) == 2);
  CHECK(out(0, 0) == 0);
}

namespace {
struct KeySetMouth {  // two ARKit weights, named as the channels of key_set_test_weights()
  BOOST_HANA_DEFINE_STRUCT(KeySetMouth, (double, mouthClose), (double, jawOpen));
};
// the channels jawOpen, mouthClose (blendshape weights by their names), keys of phone p = p / 4
coart::KeySet key_set_test_weights() {
  coart::KeySet k;
  k.channels = {"jawOpen", "mouthClose"};
  k.phones = coart_test::info().phones;
  k.phone_keys.resize(5, 2);
  for (Eigen::Index p = 0; p < 5; ++p) {
    const auto d = static_cast<double>(p);
    k.phone_keys.row(p) << 0.25 * d, 0.25 * (4 - d);
  }
  k.origin = Eigen::Vector2d::Zero();
  k.gain.assign(5, 1.0);
  k.source = "weights";
  return k;
}
}  // namespace

TEST_CASE("one key set type: KeySet is KeySetOf of channel vectors; every K has the controls") {
  static_assert(std::is_same_v<coart::KeySet, coart::KeySetOf<Eigen::VectorXd>>);
  static_assert(std::is_same_v<coart::KeyOverride, coart::KeyOverrideOf<Eigen::VectorXd>>);
  static_assert(std::is_same_v<coart::KeySet::Storage::Sequence, Eigen::MatrixXd>);
  static_assert(std::is_same_v<coart::KeySetOf<coart_test::LipsJaw>::Storage::Sequence,
                               std::vector<coart_test::LipsJaw>>);
  static_assert(coart::NamedChannels<Eigen::VectorXd> && coart::NamedChannels<coart_test::LipsJaw>);
  static_assert(!coart::NamedChannels<Eigen::Vector3d>);  // no names: not written as curves
  auto k = coart_test::three_channels();
  const auto same = coart::key_set_of<Eigen::VectorXd>(k);  // the key set itself
  CHECK(same.phone_keys == k.phone_keys);
  CHECK(same.origin == k.origin);
  CHECK(same.channels == k.channels);
  CHECK(k.size() == 5);
  // articulation of a struct key set: what articulating the channels does, member by member
  auto m = coart::key_set_of<coart_test::LipsJaw>(k);
  m.articulate(Eigen::Vector2d(2, 1));  // lips x2, jaw as it is
  auto c = k;
  c.articulate(Eigen::Vector3d(1, 2, 1));  // the same on the channels jaw, lips, other
  const auto mc = coart::key_set_of<coart_test::LipsJaw>(c);
  for (std::size_t p = 0; p < 5; ++p) {
    CHECK(m.phone_keys[p].lips == mc.phone_keys[p].lips);
    CHECK(m.phone_keys[p].jaw == mc.phone_keys[p].jaw);
  }
  CHECK(m.phone_keys[4].lips == 0.5 + 2 * (40 - 0.5));
  CHECK_THROWS_AS(m.articulate(Eigen::Vector3d(1, 1, 1)), coart::DimensionError);
  // the rest pose and the range, in K's own terms
  m.lo = coart_test::LipsJaw{0, 0};
  m.hi = coart_test::LipsJaw{40, 4};
  m.set_rest(coart_test::LipsJaw{-1, 5});
  CHECK(m.phone_keys[0].lips == -1);
  CHECK(m.phone_keys[0].jaw == 5);
  CHECK(m.lo->lips == -1);
  CHECK(m.hi->jaw == 5);
  coart_test::LipsJaw f{100, -100};
  m.clamp(f);
  CHECK(f.lips == 40);  // the range's top
  CHECK(f.jaw == 0);
}

TEST_CASE("frame_clamp: blendshape weights keep [0, 1] and mouthClose <= jawOpen in every K") {
  auto k = key_set_test_weights();
  CHECK(k.frame_rules().weights);
  const auto c = k.frame_clamp();
  REQUIRE(c.lo.size() == 2);
  CHECK(c.lo == Eigen::Vector2d(0, 0));  // no range: [0, 1]
  CHECK(c.hi == Eigen::Vector2d(1, 1));
  CHECK(c.close == 1);
  CHECK(c.jaw == 0);
  Eigen::VectorXd v(2);
  v << 0.25, 0.75;  // the lips closed further than the jaw opened
  k.clamp(v);
  CHECK(v == Eigen::Vector2d(0.25, 0.25));
  v << 1.5, -0.5;
  k.clamp(v);
  CHECK(v == Eigen::Vector2d(1, 0));
  // the same rules for a struct of those weights (by its members' names), and a range within
  // [0, 1]
  k.lo = Eigen::Vector2d(-1, 0.1);
  k.hi = Eigen::Vector2d(0.5, 2);
  const auto m = coart::key_set_of<KeySetMouth>(k);
  CHECK(m.weights == true);
  KeySetMouth f{0.9, 0.95};
  m.clamp(f);
  CHECK(f.jawOpen == 0.5);     // the range's top
  CHECK(f.mouthClose == 0.5);  // at most jawOpen
  f = {-1, -1};
  m.clamp(f);
  CHECK(f.jawOpen == 0);     // the range's bottom -1, within [0, 1]
  CHECK(f.mouthClose == 0);  // its bottom 0.1, then at most jawOpen
  // not weights: no rules, the range only
  k.weights = false;
  v << 0.25, 0.75;
  k.clamp(v);
  CHECK(v == Eigen::Vector2d(0.25, 0.75));
  const Eigen::MatrixXd rows = (Eigen::MatrixXd(2, 2) << 3, 3, -3, -3).finished();
  Eigen::MatrixXd r = rows;
  k.clamp(r);  // the rows of a matrix of channel frames
  CHECK(r.row(0) == Eigen::RowVector2d(0.5, 2));
  CHECK(r.row(1) == Eigen::RowVector2d(-1, 0.1));
}
