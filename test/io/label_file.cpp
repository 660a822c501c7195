#include <coart/io/label_file.hpp>

#include "malformed.hpp"

#include <doctest/doctest.h>

TEST_CASE("label files in seconds: BEAT and MOCHA") {
  const auto beat = coart::read_label_file(
      coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head.phones.lab"));
  CHECK(beat.size() == 522);
  CHECK(beat.phones[0].label == "sil");
  CHECK(beat.phones[0].end == doctest::Approx(1.87));
  CHECK(beat.dialect == coart::LabelDialect::arpabet);

  const auto& ps = coart::PhoneSet::arpabet();
  const auto mocha = coart::read_label_file(coart_test::data_path("mocha-fsew0-001/fsew0_001.lab"));
  CHECK(mocha.size() == 18);
  CHECK(mocha.dialect == coart::LabelDialect::mocha);
  CHECK(mocha.phones[0].id == ps.silence());
  CHECK(mocha.phones[0].end == doctest::Approx(0.25));
  CHECK(mocha.phones[1].label == "breath");
  CHECK(ps.name(mocha.phones[7].id) == "AH");   // "@"
  CHECK(ps.name(mocha.phones[15].id) == "AH");  // MOCHA "uh" in "us"
  CHECK(ps.name(mocha.phones[9].id) == "IY");   // "ii"
}

TEST_CASE("HTK (100 ns) and ESPS/Festival label files, Festival segments") {
  const auto htk = coart::parse_label_file(
      "0 18700000 sil\n18700000 18800000 HH -12.5\n18800000 19100000 W\n", "a.lab");
  REQUIRE(htk.size() == 3);
  CHECK(htk.format.find("HTK") != std::string::npos);
  CHECK(htk.phones[0].end == doctest::Approx(1.87));
  CHECK(htk.phones[2].start == doctest::Approx(1.88));

  const auto esps = coart::parse_label_file(
      "signal x\nnfields 1\n#\n0.25 125 pau\n0.31 125 hh\n0.42 125 ax\n", "b.lab");
  REQUIRE(esps.size() == 3);
  CHECK(esps.format.find("ESPS") != std::string::npos);
  CHECK(esps.phones[1].start == doctest::Approx(0.25));
  CHECK(esps.phones[1].end == doctest::Approx(0.31));
  CHECK(esps.phones[0].id == coart::PhoneSet::silence());

  const auto seg = coart::parse_festival_segments(
      "pau\t0.000\t0.210\nhh\t0.210\t0.290\n; comment\nax\t0.290\t0.350\n", "c.seg");
  REQUIRE(seg.size() == 3);
  CHECK(coart::PhoneSet::arpabet().name(seg.phones[2].id) == "AH");
}

TEST_CASE("label files: malformed inputs") {
  const std::vector<coart_test::Malformed> cases = {
      {"one field", "0.0 1.0 sil\n1.0\n", ":2: expected 'start end label'"},
      {"text for a number", "0.0 1.0 sil\n1.0 abc AA\n", ":2: expected an end time, found 'abc'"},
      {"NaN", "0.0 nan sil\n", ":1: expected an end time, found 'nan'"},
      {"negative interval", "0.0 1.0 sil\n1.0 0.5 AA\n", ":2: interval ends"},
      {"overlap", "0.0 1.0 sil\n0.5 1.5 AA\n",
       ":2: interval starts at 0.500000 s, before the previous one ends"},
      {"backwards", "0.0 1.0 sil\n1.0 2.0 AA\n0.2 0.3 B\n", ":3: interval starts"},
      {"negative time", "-1 1.0 sil\n", ":1: interval starts before 0 s"},
      {"unknown label", "0 1 sil\n1 2 QQ\n", ":2: unknown phone label 'QQ'"},
      // a second '#' once dropped every interval before it
      {"second ESPS header", "separator ;\n#\n0.5 26 sil\n#\n1.0 26 AA\n",
       ":4: a second '#' header line"},
  };
  coart_test::check_malformed(cases, "bad.lab", [](const std::string& in, const std::string& src) {
    coart::parse_label_file(in, src);
  });
  CHECK(coart::parse_label_file("", "empty.lab").empty());  // an empty alignment is no error
  const std::vector<coart_test::Malformed> segs = {
      {"two fields", "pau 0.0\n", ":1: expected 'phone start end'"},
      {"text", "pau 0.0 x\n", ":1: expected an end time"},
  };
  coart_test::check_malformed(segs, "bad.seg", [](const std::string& in, const std::string& src) {
    coart::parse_festival_segments(in, src);
  });
}
