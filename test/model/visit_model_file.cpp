#include <coart/learn/learner.hpp>
#include <coart/model/visit_model_file.hpp>

#include "../learn/synthetic.hpp"

#include <doctest/doctest.h>

#include <string>

namespace {
template <class M>
std::string bytes_of_learned() {
  const auto s = coart_test::make_synthetic(5, 120, 3, 0.01, 6);
  return coart::model_to_bytes(coart::learn<M>({s.utterance}));
}

template <class F>
std::string parse_error_of(F&& f) {
  try {
    f();
  } catch (const coart::ParseError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("visit_model_file loads the bytes into the type the header names") {
  using Quadratic = coart::Model<coart::Degree<2>, coart::MaxOrder<3>>;
  const std::string bytes = bytes_of_learned<Quadratic>();
  const Quadratic direct = coart::model_from_bytes<Quadratic>(bytes, "q.coart");
  using Part = coart::ModelTypes<2, 3, 2, 3>;
  const auto [degree, order, error] =
      coart::visit_model_file<Part>(bytes, "q.coart", [](const auto& m) {
        return std::tuple{m.degree, m.max_order, coart::total_fitting_error(m)};
      });
  CHECK(degree == 2);
  CHECK(order == 3);
  CHECK(error == coart::total_fitting_error(direct));
  CHECK(error > 0);

  // a part that does not hold the file's type: refused naming the file
  CHECK(parse_error_of([&] {
          coart::visit_model_file<coart::ModelTypes<3, 4, 2, 3>>(bytes, "q.coart",
                                                                 [](const auto&) {});
        }) == "coart: q.coart: degree 2 is not supported (degrees 3..4)");
  // a max order that Model allows but the visitor does not compile (nor the library's learning,
  // core/precompiled.hpp: the phones and classes of a learned model, the curves left empty)
  using Order5 = coart::Model<coart::Degree<1>, coart::MaxOrder<5>>;
  Order5 o5;
  o5.info = coart::model_from_bytes<coart::Model<coart::Degree<1>, coart::MaxOrder<3>>>(
                bytes_of_learned<coart::Model<coart::Degree<1>, coart::MaxOrder<3>>>(), "o3.coart")
                .info;
  const std::string five = coart::model_to_bytes(o5);
  CHECK(parse_error_of([&] {
          coart::visit_model_file<Part>(five, "o5.coart", [](const auto&) {});
        }) == "coart: o5.coart: max order 5 is not supported (orders 2..3)");
  CHECK_THROWS_WITH_AS(coart::check_model_file_type(1, 5, "o5.coart"),
                       "coart: o5.coart: max order 5 is not supported (orders 2..4)",
                       coart::ParseError);
  CHECK_NOTHROW(coart::check_model_file_type(8, 4, "m.coart"));
  // damaged files: the loader's own checks
  CHECK(parse_error_of([&] {
          coart::visit_model_file<Part>(bytes.substr(0, 10), "cut.coart", [](const auto&) {});
        }).find("cut.coart") != std::string::npos);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x40;
  CHECK(parse_error_of([&] {
          coart::visit_model_file<Part>(flipped, "flip.coart", [](const auto&) {});
        }).find("flip.coart") != std::string::npos);
}
