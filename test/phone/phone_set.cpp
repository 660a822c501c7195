#include <coart/phone/phone_set.hpp>

#include <doctest/doctest.h>

#include <string>
#include <vector>

TEST_CASE("ARPAbet: silence plus 39 phones, stress digits stripped, case-insensitive") {
  const auto& ps = coart::PhoneSet::arpabet();
  CHECK(ps.size() == 40);
  CHECK(ps.name(ps.silence()) == "sil");
  CHECK(ps.name(ps.map("AH0")) == "AH");
  CHECK(ps.name(ps.map("IY1")) == "IY");
  CHECK(ps.name(ps.map("er2")) == "ER");
  CHECK(ps.map("aa") == ps.map("AA"));
  CHECK(ps.map(" ZH ") == ps.map("ZH"));
  CHECK(ps.normalize("AH0") == "AH");
  CHECK(ps.normalize("A2") == "A");
  CHECK(ps.normalize("2") == "2");
}

TEST_CASE("silence aliases from MFA, Festival, TIMIT and empty labels") {
  const auto& ps = coart::PhoneSet::arpabet();
  for (const char* s : {"", "sil", "SIL", "sp", "spn", "pau", "h#", "#", "breath"})
    CHECK(ps.map(s) == ps.silence());
  CHECK(ps.name(ps.map("ax")) == "AH");
  CHECK(ps.name(ps.map("dx")) == "D");
}

TEST_CASE("the MOCHA set, and the one label that clashes with ARPAbet") {
  const auto& ps = coart::PhoneSet::arpabet();
  CHECK(ps.name(ps.map("@")) == "AH");
  CHECK(ps.name(ps.map("ii")) == "IY");
  CHECK(ps.name(ps.map("e@")) == "EH");
  CHECK(ps.name(ps.map("uu")) == "UW");
  // "uh": MOCHA's strut vowel (AH) vs ARPAbet's UH
  CHECK(ps.name(ps.map("uh")) == "UH");
  CHECK(ps.name(ps.map("uh", {}, {}, coart::LabelDialect::mocha)) == "AH");
  CHECK(ps.name(ps.map("UH", {}, {}, coart::LabelDialect::mocha)) == "AH");

  // the real MOCHA fsew0_001 labels ("This was easy for us.")
  const std::vector<std::string> mocha{"sil", "breath", "sil", "dh", "i", "s", "w",  "@", "z",
                                       "ii",  "z",      "iy",  "f",  "@", "r", "uh", "s", "sil"};
  CHECK(ps.detect_dialect(mocha) == coart::LabelDialect::mocha);
  const std::vector<std::string> mfa{"sil", "HH", "W", "EH1", "N", "AY1", "UH1"};
  CHECK(ps.detect_dialect(mfa) == coart::LabelDialect::arpabet);
  const std::vector<std::string> festival{"pau", "hh", "ax", "l", "ow", "pau"};
  CHECK(ps.detect_dialect(festival) == coart::LabelDialect::arpabet);
}

TEST_CASE("unknown labels: an error naming the label and place, or a fallback") {
  const auto& ps = coart::PhoneSet::arpabet();
  CHECK_FALSE(ps.find("XYZ").has_value());
  try {
    ps.map("XYZ", coart::Location::at_line("take.lab", 7));
    FAIL("no exception");
  } catch (const coart::UnknownLabelError& e) {
    CHECK(std::string(e.what()) == "coart: take.lab:7: unknown phone label 'XYZ'");
  }
  CHECK(ps.map("XYZ", {}, coart::UnknownLabelPolicy::map_to(ps.silence())) == ps.silence());
  CHECK_THROWS_AS(ps.map("XYZ", {}, coart::UnknownLabelPolicy::map_to(999)), coart::Error);
}

TEST_CASE("custom phone sets") {
  coart::PhoneSet ps({"sil", "a", "b"});
  CHECK(ps.size() == 3);
  CHECK(ps.map("A") == 1);
  ps.add_alias("bee", "b");
  CHECK(ps.map("BEE") == 2);
  CHECK_THROWS_AS(coart::PhoneSet({"sil", "a", "A"}), coart::Error);
  CHECK_THROWS_AS(ps.add_alias("x", "nope"), coart::Error);
  CHECK(ps == coart::PhoneSet({"sil", "a", "b"}));
}

TEST_CASE("require_phone_set: a phone list of another set, order or size is refused by name") {
  const auto& ps = coart::PhoneSet::arpabet();
  std::vector<std::string> phones(ps.names().begin(), ps.names().end());
  const coart::Location where{"model.coart"};
  CHECK_NOTHROW(coart::require_phone_set(phones, ps, "ARPAbet", where));
  phones[12] = "XX";
  CHECK_THROWS_WITH_AS(coart::require_phone_set(phones, ps, "ARPAbet", where),
                       doctest::Contains(("model.coart: phones[12] is 'XX', the ARPAbet phone set "
                                          "has '" +
                                          std::string(ps.name(12)) + "' there")
                                             .c_str()),
                       coart::ParseError);
  std::swap(phones[12], phones[13]);
  CHECK_THROWS_AS(coart::require_phone_set(phones, ps, "ARPAbet", where), coart::ParseError);
  phones.pop_back();
  CHECK_THROWS_WITH_AS(coart::require_phone_set(phones, ps, "", where),
                       doctest::Contains("model.coart: 39 phones; the phone set has 40"),
                       coart::ParseError);
}
