// io/write_alignment.hpp (TextGrid, label file and JSON writers, read back by the readers) and
// io/target_key.hpp (name matching).
#include <coart/io/label_file.hpp>
#include <coart/io/target_key.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/io/write_alignment.hpp>

#include <doctest/doctest.h>

namespace {
// sil 0-0.1, AA 0.1-0.3, (gap) B 0.35-0.5
coart::AlignmentTiers tiers() {
  coart::AlignmentTiers t;
  t.phones = {{0, 0.1, "sil", 0}, {0.1, 0.3, "AA", 0}, {0.35, 0.5, "B", 0}};
  t.words = {{0.1, 0.5, "ab", 0}};
  t.end = 0.6;
  return t;
}
}  // namespace

TEST_CASE("textgrid_text: gaps become empty intervals, and read_textgrid reads the phones back") {
  const std::string text = coart::textgrid_text(tiers());
  CHECK(text.find("name = \"words\"") < text.find("name = \"phones\""));
  CHECK(text.find("xmax = 0.6") != std::string::npos);
  // phones tier: sil (written empty), AA, the gap 0.3-0.35, B, the tail 0.5-0.6
  CHECK(text.find("intervals: size = 5") != std::string::npos);
  const coart::PhoneSequence back = coart::parse_textgrid(text, "written.TextGrid");
  std::vector<coart::TimedPhone> speech;
  for (const auto& p : back.phones)
    if (p.id != 0) speech.push_back(p);
  REQUIRE(speech.size() == 2);
  CHECK(speech[0].start == doctest::Approx(0.1));
  CHECK(speech[0].end == doctest::Approx(0.3));
  CHECK(speech[1].start == doctest::Approx(0.35));
  CHECK(speech[1].end == doctest::Approx(0.5));
  // the same ids as the label-file round trip
  const coart::PhoneSequence lab =
      coart::parse_label_file(coart::label_file_text(tiers().phones), "written.lab");
  REQUIRE(lab.phones.size() == 3);
  CHECK(lab.phones[1].id == speech[0].id);
  CHECK(lab.phones[2].id == speech[1].id);
  CHECK(lab.phones[0].id == 0);
}

TEST_CASE("textgrid_text: a note is a point tier; quotes are doubled") {
  coart::AlignmentTiers t = tiers();
  t.words.clear();
  t.note = "say \"hi\"";
  const std::string text = coart::textgrid_text(t);
  CHECK(text.find("size = 2\n") != std::string::npos);  // phones + note
  CHECK(text.find("mark = \"say \"\"hi\"\"\"") != std::string::npos);
  CHECK(coart::parse_textgrid(text, "noted.TextGrid").phones.size() >= 3);
}

TEST_CASE("label_file_text and alignment_json: one line / one object per interval") {
  CHECK(coart::label_file_text({{0, 0.25, "AA", 0}, {0.25, 1, "B", 0}}) == "0 0.25 AA\n0.25 1 B\n");
  const auto j = coart::alignment_json(tiers());
  CHECK(j["end"] == 0.6);
  REQUIRE(j["phones"].size() == 3);
  CHECK(j["phones"][1]["label"] == "AA");
  CHECK(j["phones"][2]["start"] == 0.35);
  CHECK(j["words"][0]["label"] == "ab");
  CHECK_FALSE(j.contains("note"));
  coart::PhoneSequence s;
  s.phones.push_back({});
  s.phones[0].start = 1, s.phones[0].end = 2, s.phones[0].label = "M";
  const auto iv = coart::phones_as_intervals(s);
  REQUIRE(iv.size() == 1);
  CHECK(iv[0].label == "M");
  CHECK(iv[0].end == 2);
}

TEST_CASE("target_key: rig spellings of one ARKit name compare equal, others do not") {
  const std::string k = coart::target_key("mouthSmileLeft");
  CHECK(k == "mouthsmileleft");
  for (const char* n : {"mouthSmile_L", "MouthSmileLeft", "mouth_smile_left",
                        "blendShape1.mouthSmileLeft", "mouth-smile-L", "mouthSmile.L"})
    CHECK_MESSAGE(coart::target_key(n) == k, n);
  CHECK(coart::target_key("mouthSmile_R") == "mouthsmileright");
  CHECK(coart::target_key("mouthSmile_R") != k);
  CHECK(coart::target_key("jawOpen") == "jawopen");
  CHECK(coart::target_key("viseme_ih") == coart::target_key("viseme_I"));
  CHECK(coart::target_key("viseme_ou") == "visemeu");
  CHECK(coart::target_key("L") == "l");  // too short to be a side
}
