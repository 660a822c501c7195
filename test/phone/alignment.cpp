#include <coart/phone/alignment.hpp>

#include <doctest/doctest.h>

TEST_CASE("to_phone_sequence maps labels, drops zero-length intervals, collects unknown labels") {
  const std::vector<coart::LabelInterval> iv = {
      {0, 0.5, "sil", 1}, {0.5, 0.5, "AA", 2}, {0.5, 0.8, "AA1", 3}, {0.8, 1.0, "XX", 4}};
  coart::AlignmentOptions o;
  o.unknown = coart::UnknownLabelPolicy::map_to(coart::PhoneSet::silence());
  const auto seq = coart::to_phone_sequence(iv, "x.lab", "test", o);
  REQUIRE(seq.size() == 3);
  CHECK(seq.phones[1].label == "AA1");
  CHECK(seq.phones[1].mid() == doctest::Approx(0.65));
  CHECK(seq.unknown_labels == std::vector<std::string>{"XX"});
  CHECK_THROWS_WITH_AS(coart::to_phone_sequence(iv, "x.lab", "test"),
                       "coart: x.lab:4: unknown phone label 'XX'", coart::UnknownLabelError);
}
