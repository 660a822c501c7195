// model/model.hpp: one table per order, and the info a model carries.
#include <coart/model/model.hpp>

#include <doctest/doctest.h>

TEST_CASE("Model: one table per order, the info it carries") {
  using M = coart::Model<coart::MaxOrder<4>, coart::Degree<2>>;
  static_assert(M::degree == 2 && M::max_order == 4);
  static_assert(coart::TriphoneModel::degree == 3 && coart::TriphoneModel::max_order == 3);
  M m;
  CHECK(m.table<2>().size() == 0);
  CHECK(m.table<4>().size() == 0);
  CHECK(m.class_table<3>().size() == 0);
  int orders = 0;
  m.for_each_order([&](auto n) { orders += decltype(n)::value; });
  CHECK(orders == 2 + 3 + 4);
  m.info.phones = {"sil", "AA"};
  m.info.class_of = {0, 1};
  CHECK(m.info.class_of_phone(1) == 1);
  CHECK(m.info.blend("linear") == nullptr);
  m.info.blends.push_back({});
  m.info.blends.back().name = "linear";
  CHECK(m.info.blend("linear") == &m.info.blends.back());
}
