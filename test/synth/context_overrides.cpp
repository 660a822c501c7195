// synth/context_overrides.hpp: context offsets as key overrides, with known answers on a
// hand-made context table, and a synthesis with them equal to one with the keys moved.
#include <coart/learn/learner.hpp>
#include <coart/synth/context_overrides.hpp>
#include <coart/synth/synthesize.hpp>

#include <doctest/doctest.h>

#include <vector>

namespace {
// three phones (sil, A, B) over two channels; A's key (1, 2), B's (3, 4); A's own offset (0.5,
// -1) in every context
coart::KeySet context_test_keys() {
  coart::KeySet k;
  k.channels = {"x", "y"};
  k.phones = {"sil", "A", "B"};
  k.phone_keys.resize(3, 2);
  k.phone_keys << 0, 0, 1, 2, 3, 4;
  k.origin = Eigen::Vector2d::Zero();
  k.gain.assign(3, 1.0);
  k.source = "context test keys";
  return k;
}
coart::ContextKeys context_test_table() {
  coart::ContextKeys c;
  c.keys = {{coart::ContextKeys::any, 1, coart::ContextKeys::any}};
  c.offsets = Eigen::RowVector2d(0.5, -1);
  c.counts = {10};
  return c;
}
coart::PhoneSequence context_test_phones() {
  coart::PhoneSequence s;
  s.source = "context test";
  s.phones = {{0, 0.0, 0.1, "sil"},
              {1, 0.1, 0.2, "A"},
              {2, 0.2, 0.3, "B"},
              {1, 0.3, 0.4, "A"},
              {0, 0.4, 0.5, "sil"}};
  return s;
}
}  // namespace

TEST_CASE("context_overrides: each occurrence of a phone with an offset gets its moved key") {
  const auto keys = context_test_keys();
  const auto table = context_test_table();
  const auto phones = context_test_phones();
  const auto ov = coart::context_overrides(keys, table, phones);
  REQUIRE(ov.size() == 2);  // the two A's; B has no offset, silences keep theirs
  CHECK(ov[0].index == 1);
  CHECK(ov[1].index == 3);
  CHECK(ov[0].values == Eigen::Vector2d(1.5, 1));
  CHECK(ov[0].gain == 1);
  // the gain scales the offsets
  const auto scaled = coart::context_overrides(keys, table, phones, Eigen::Vector2d(2, 0));
  REQUIRE(scaled.size() == 2);
  CHECK(scaled[1].values == Eigen::Vector2d(2, 2));
  // no table: no overrides; a table of other channels: refused
  CHECK(coart::context_overrides(keys, coart::ContextKeys{}, phones).empty());
  auto wide = table;
  wide.offsets = Eigen::RowVector3d(1, 2, 3);
  CHECK_THROWS_AS(coart::context_overrides(keys, wide, phones), coart::DimensionError);
  CHECK_THROWS_AS(coart::context_overrides(keys, table, phones, Eigen::Vector3d(1, 1, 1)),
                  coart::DimensionError);
}

TEST_CASE("context_overrides: synthesis with them is synthesis with the keys moved") {
  const auto model = coart::learn<coart::TriphoneModel>({});  // no curves: linear blends
  auto keys = context_test_keys();
  keys.phones = model.info.phones;
  const auto n = static_cast<Eigen::Index>(model.info.phones.size());
  keys.phone_keys.conservativeResize(n, Eigen::NoChange);
  for (Eigen::Index p = 3; p < n; ++p) {
    const auto d = static_cast<double>(p);
    keys.phone_keys.row(p) << 0.1 * d, 0.2 * d;
  }
  keys.gain.assign(model.info.phones.size(), 1.0);
  const auto phones = context_test_phones();
  coart::SynthOptions o;
  o.fps = 100;
  o.plan = coart::PlanOptions::paper();
  const auto ov = coart::context_overrides(keys, context_test_table(), phones);
  const coart::Animation with = coart::synthesize(model, phones, keys, o, ov);
  auto moved = keys;
  moved.phone_keys.row(1) += Eigen::RowVector2d(0.5, -1);  // every A moved by its offset
  const coart::Animation same = coart::synthesize(model, phones, moved, o);
  CHECK(with.values == same.values);
  CHECK(with.values != coart::synthesize(model, phones, keys, o).values);
}
