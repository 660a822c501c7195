#include <coart/model/visit_model_type.hpp>

#include <doctest/doctest.h>

#include <array>
#include <string>
#include <type_traits>
#include <utility>

namespace {
// a visitor that reports the type it was called with
struct Which {
  template <class M>
  std::pair<int, int> operator()() const {
    return {M::degree, M::max_order};
  }
};

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const coart::OptionError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("every spelling of a model's options is one type, the one visit_model_type visits") {
  using coart::Degree, coart::MaxOrder, coart::Model;
  static_assert(std::is_same_v<Model<MaxOrder<4>, Degree<2>>, Model<Degree<2>, MaxOrder<4>>>);
  static_assert(std::is_same_v<Model<>, Model<Degree<3>, MaxOrder<3>>>);
  static_assert(std::is_same_v<Model<MaxOrder<2>>, coart::DiphoneModel>);
  static_assert(std::is_same_v<Model<Degree<5>>, coart::BasicModel<5, 3>>);
  bool same = false;
  coart::visit_model_type(
      2, 4, [&]<class M>() { same = std::is_same_v<M, Model<MaxOrder<4>, Degree<2>>>; });
  CHECK(same);
}

TEST_CASE("visit_model_type calls the visitor with Model<Degree<d>, MaxOrder<n>> for every pair") {
  int calls = 0;
  for (int n = coart::model_order_min; n <= coart::model_order_max; ++n)
    for (int d = coart::model_degree_min; d <= coart::model_degree_max; ++d) {
      CAPTURE(d);
      CAPTURE(n);
      const auto [degree, order] = coart::visit_model_type(d, n, Which{});
      CHECK(degree == d);
      CHECK(order == n);
      ++calls;
    }
  CHECK(calls == coart::AllModelTypes::size);
  CHECK(coart::AllModelTypes::size == 24);
  // a generic lambda with a template head, as the tool writes them; void results work too
  int seen = 0;
  coart::visit_model_type(5, 3, [&]<class M>() {
    seen = std::is_same_v<M, coart::Model<coart::Degree<5>, coart::MaxOrder<3>>> ? 53 : -1;
  });
  CHECK(seen == 53);
}

TEST_CASE("visit_model_type refuses a degree or order outside the supported ranges") {
  CHECK(error_of([] { coart::visit_model_type(9, 3, Which{}); }) ==
        "coart: the degree must be 1..8, not 9");
  CHECK(error_of([] { coart::visit_model_type(0, 3, Which{}); }) ==
        "coart: the degree must be 1..8, not 0");
  CHECK(error_of([] { coart::visit_model_type(3, 5, Which{}); }) ==
        "coart: the order must be 2..4, not 5");
  CHECK(error_of([] { coart::visit_model_type(3, 1, Which{}); }) ==
        "coart: the order must be 2..4, not 1");
  CHECK_NOTHROW(coart::AllModelTypes::check(8, 4));
}

TEST_CASE("ModelTypes visits a part of the grid; ModelTypeParts picks the part of a pair") {
  using High3 = coart::ModelTypes<5, 8, 3, 3>;
  CHECK(High3::size == 4);
  CHECK(High3::contains(5, 3));
  CHECK(High3::contains(8, 3));
  CHECK_FALSE(High3::contains(4, 3));
  CHECK_FALSE(High3::contains(6, 2));
  CHECK(High3::visit(7, 3, Which{}) == std::pair{7, 3});
  CHECK(error_of([] { High3::visit(4, 3, Which{}); }) == "coart: the degree must be 5..8, not 4");
  CHECK(error_of([] { High3::visit(6, 4, Which{}); }) == "coart: the order must be 3..3, not 4");

  // the coart tool's split: one order and four degrees per part
  using Parts = coart::ModelTypeParts<coart::ModelTypes<1, 4, 2, 2>, coart::ModelTypes<5, 8, 2, 2>,
                                      coart::ModelTypes<1, 4, 3, 4>, coart::ModelTypes<5, 8, 3, 4>>;
  CHECK(Parts::size == 4);
  static_assert(std::is_same_v<Parts::Part<3>, coart::ModelTypes<5, 8, 3, 4>>);
  CHECK(Parts::of(1, 2) == 0);
  CHECK(Parts::of(4, 2) == 0);
  CHECK(Parts::of(5, 2) == 1);
  CHECK(Parts::of(3, 3) == 2);
  CHECK(Parts::of(3, 4) == 2);
  CHECK(Parts::of(8, 4) == 3);
  // every supported pair lands in a part that holds it
  const std::array contains = {+[](int d, int n) { return Parts::Part<0>::contains(d, n); },
                               +[](int d, int n) { return Parts::Part<1>::contains(d, n); },
                               +[](int d, int n) { return Parts::Part<2>::contains(d, n); },
                               +[](int d, int n) { return Parts::Part<3>::contains(d, n); }};
  for (int n = 2; n <= 4; ++n)
    for (int d = 1; d <= 8; ++d) CHECK(contains[Parts::of(d, n)](d, n));
  CHECK(error_of([] { Parts::of(9, 2); }) == "coart: the degree must be 1..8, not 9");
  // a split that leaves types out says so
  using Gappy = coart::ModelTypeParts<coart::ModelTypes<1, 4, 2, 4>>;
  CHECK(error_of([] { Gappy::of(6, 3); }) ==
        "coart: degree 6, order 3: no part of the model types holds it");
}
