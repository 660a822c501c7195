// model/model.hpp: the model's tables per order, its options, and what a model carries beside
// its curves (CurveInfo, ModelBundle, the blends keyed by BlendMethod); on a hand-made model and
// on the bundled one.
#include <coart/core/text.hpp>
#include <coart/model/model.hpp>
#include <coart/model/visit_model_file.hpp>

#include "../io/malformed.hpp"

#include <doctest/doctest.h>

#include <type_traits>
#include <vector>

TEST_CASE("a model has one table, class table and pooled curve per order 2..N") {
  using M = coart::Model<coart::MaxOrder<4>, coart::Degree<2>>;
  static_assert(std::is_same_v<M, coart::BasicModel<2, 4>>);
  static_assert(std::is_same_v<coart::Model<>, coart::TriphoneModel>);
  static_assert(M::degree == 2 && M::max_order == 4);
  static_assert(std::is_same_v<M::Table<3>, coart::NgramTable<3, 2>>);
  M m;
  std::vector<int> orders;
  M::for_each_order([&](auto n) { orders.push_back(decltype(n)::value); });
  CHECK(orders == std::vector<int>{2, 3, 4});
  m.table<2>()[{1, 2}].count = 5;
  m.table<4>()[{1, 2, 3, 4}].count = 1;
  m.table<4>()[{4, 3, 2, 1}].count = 1;
  m.class_table<3>()[{0, 1, 0}].count = 2;  // class tables are not counted
  m.pooled<3>().count = 7;
  CHECK(m.counts() == std::vector<std::size_t>{1, 0, 2});
  CHECK(m.class_table<3>().size() == 1);
  CHECK(m.pooled<3>().count == 7);
  CHECK(m.pooled<2>().count == 0);
  const M& c = m;
  CHECK(c.table<2>().find({1, 2})->count == 5);
}

TEST_CASE("blend methods by name: every name parses back; others are nothing") {
  for (coart::BlendMethod b : {coart::BlendMethod::linear, coart::BlendMethod::cohen_massaro_shared,
                               coart::BlendMethod::cohen_massaro, coart::BlendMethod::dominance})
    CHECK(coart::parse_blend_method(coart::blend_method_name(b)) == b);
  CHECK(coart::blend_method_name(coart::BlendMethod::cohen_massaro_shared) ==
        "cohen_massaro_shared");
  CHECK_FALSE(coart::parse_blend_method("Dominance"));
  CHECK_FALSE(coart::parse_blend_method("learned"));
  CHECK_FALSE(coart::parse_blend_method(""));
}

TEST_CASE("the bundle's blends are looked up by method; the info is its curve part and bundle") {
  coart::ModelInfo info;
  info.phones = {"sil", "AA", "B"};
  info.classes = {"sil", "aa", "PP"};
  info.class_of = {0, 1, 2};
  CHECK(info.class_of_phone(2) == 2);
  CHECK_THROWS_AS(info.class_of_phone(3), std::out_of_range);
  CHECK(info.blend(coart::BlendMethod::dominance) == nullptr);
  coart::ModelInfo::Blend lin, dom;
  lin.method = coart::BlendMethod::linear;
  lin.linear = true;
  dom.method = coart::BlendMethod::dominance;
  dom.articulation = 1.25;
  info.blends = {lin, dom};
  REQUIRE(info.blend(coart::BlendMethod::dominance));
  CHECK(info.blend(coart::BlendMethod::dominance)->articulation == 1.25);
  CHECK(info.blend(coart::BlendMethod::linear)->linear);
  CHECK(info.blend(coart::BlendMethod::cohen_massaro) == nullptr);
  CHECK(info.find_blend("dominance") == info.blend(coart::BlendMethod::dominance));
  CHECK(info.find_blend("nonsense") == nullptr);
  CHECK(dom.name() == "dominance");
  // the two parts are the same object's: a function of one part takes a ModelInfo
  const coart::CurveInfo& curves = info.curves();
  const coart::ModelBundle& bundle = info.bundle();
  CHECK(curves.phones.size() == 3);
  CHECK(&bundle.blends == &info.blends);
  auto blends_of = [](const coart::ModelBundle& b) { return b.blends.size(); };
  CHECK(blends_of(info) == 2);
}

TEST_CASE("the bundled model: its curves' phones and classes, its bundle's keys and blends") {
  const std::string path = coart_test::data_path("../../examples/assets/default.coart");
  coart::visit_model_file(coart::read_file(path), path, [&]<class M>(const M& m) {
    const coart::CurveInfo& c = m.info.curves();
    CHECK(c.phones.front() == "sil");
    CHECK(c.class_of.size() == c.phones.size());
    for (std::size_t p = 0; p < c.phones.size(); ++p)
      CHECK(c.class_of_phone(static_cast<coart::PhoneId>(p)) < c.classes.size());
    const coart::ModelBundle& b = m.info.bundle();
    REQUIRE(b.key_shapes);
    CHECK(b.key_shapes->means.rows() == static_cast<Eigen::Index>(c.phones.size()));
    // every blend is one method, once, named as the file names it
    for (const auto& bl : b.blends) {
      CHECK(b.blend(bl.method) == &bl);
      CHECK(bl.linear == (bl.method == coart::BlendMethod::linear));
    }
    CHECK(b.blend(coart::BlendMethod::dominance) != nullptr);
  });
}
