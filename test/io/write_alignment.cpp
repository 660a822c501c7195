#include <coart/io/write_alignment.hpp>

#include <coart/io/label_file.hpp>
#include <coart/io/textgrid.hpp>

#include <doctest/doctest.h>

#include <algorithm>

namespace {
coart::AlignmentTiers tiers() {
  coart::AlignmentTiers t;
  t.phones = {{0.0, 0.2, "sil", 0},
              {0.2, 0.35, "HH", 0},
              {0.35, 0.5, "AH0", 0},
              {0.6, 0.8, "L", 0}};  // a gap 0.5-0.6
  t.words = {{0.2, 0.5, "a \"quoted\" word", 0}};
  t.end = 1.0;
  return t;
}
}  // namespace

TEST_CASE("TextGrid: gaps and silence written empty, quotes doubled, read back by read_textgrid") {
  const coart::AlignmentTiers t = tiers();
  const std::string text = coart::textgrid_text(t);
  CHECK(text.find("size = 2\n") != std::string::npos);  // words and phones
  CHECK(text.find("text = \"a \"\"quoted\"\" word\"") != std::string::npos);
  CHECK(text.find("xmax = 1\n") != std::string::npos);
  const coart::PhoneSequence back = coart::parse_textgrid(text, "take.TextGrid");
  const auto& ps = coart::PhoneSet::arpabet();
  // sil 0-0.2, HH, AH, the gap as silence, L, then silence to the end
  REQUIRE(back.phones.size() >= 5);
  CHECK(back.phones[0].id == ps.silence());
  CHECK(back.phones[1].id == ps.map("HH"));
  CHECK(back.phones[2].id == ps.map("AH"));
  CHECK(back.phones[2].end == doctest::Approx(0.5));
  const auto l = std::find_if(back.phones.begin(), back.phones.end(),
                              [&](const coart::TimedPhone& p) { return p.id == ps.map("L"); });
  REQUIRE(l != back.phones.end());
  CHECK(l->start == doctest::Approx(0.6));
  CHECK(back.phones.back().end == doctest::Approx(1.0));
}

TEST_CASE("a note becomes a point tier that phone readers skip") {
  coart::AlignmentTiers t = tiers();
  t.words.clear();
  t.note = "phones recognized without a transcript";
  const std::string text = coart::textgrid_text(t);
  CHECK(text.find("class = \"TextTier\"") != std::string::npos);
  CHECK(text.find("mark = \"phones recognized without a transcript\"") != std::string::npos);
  const coart::PhoneSequence back = coart::parse_textgrid(text, "take.TextGrid");
  CHECK(back.phones[1].id == coart::PhoneSet::arpabet().map("HH"));
}

TEST_CASE("label files and JSON: the intervals as given") {
  const coart::AlignmentTiers t = tiers();
  const std::string lab = coart::label_file_text(t.phones);
  CHECK(lab.substr(0, lab.find('\n')) == "0 0.2 sil");
  const coart::PhoneSequence back = coart::parse_label_file(lab, "take.lab");
  CHECK(back.phones.at(3).start == doctest::Approx(0.6));
  const nlohmann::json j = coart::alignment_json(t);
  CHECK(j["end"] == 1.0);
  CHECK(j["phones"].size() == 4);
  CHECK(j["phones"][2]["label"] == "AH0");
  CHECK(j["words"][0]["start"] == 0.2);
  CHECK_FALSE(j.contains("note"));
}
