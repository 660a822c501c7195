#include <coart/io/textgrid.hpp>

#include "malformed.hpp"

#include <doctest/doctest.h>

namespace {
const std::string beat_tg =
    coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head.TextGrid");

std::string utf16(const std::string& ascii, bool little, bool bom) {
  std::string out;
  if (bom) out += little ? "\xFF\xFE" : "\xFE\xFF";
  for (char c : ascii) {
    if (little)
      out += c, out += '\0';
    else
      out += '\0', out += c;
  }
  return out;
}

const char* short_form =
    "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n1.5\n<exists>\n2\n"
    "\"IntervalTier\"\n\"words\"\n0\n1.5\n1\n0\n1.5\n\"hello\"\n"
    "\"IntervalTier\"\n\"phones\"\n0\n1.5\n4\n0\n0.2\n\"\"\n0.2\n0.5\n\"HH\"\n0.5\n1.0\n\"AH0\"\n1."
    "0\n1.5\n\"L\"\n";
}  // namespace

TEST_CASE("TextGrid, long form: the bundled BEAT alignment") {
  const auto seq = coart::read_textgrid(beat_tg);
  CHECK(seq.size() == 522);
  CHECK(seq.phones[0].id == coart::PhoneSet::silence());
  CHECK(seq.phones[0].start == 0.0);
  CHECK(seq.phones[0].end == doctest::Approx(1.87));
  CHECK(seq.phones[1].label == "HH");
  CHECK(seq.end() == doctest::Approx(51.0));
  CHECK(seq.format.find("long") != std::string::npos);
  CHECK(seq.unknown_labels.empty());

  coart::TextGridOptions words;
  words.tier = "words";
  words.alignment.unknown = coart::UnknownLabelPolicy::map_to(0);
  const auto w = coart::read_textgrid(beat_tg, words);
  CHECK(w.size() == 182);
  CHECK(w.phones[1].label == "when");

  coart::TextGridOptions by_index;
  by_index.tier_index = 2;
  CHECK(coart::read_textgrid(beat_tg, by_index).size() == 522);
}

TEST_CASE("TextGrid, short form, and UTF-16 in both byte orders") {
  const auto seq = coart::parse_textgrid(short_form, "short.TextGrid");
  REQUIRE(seq.size() == 4);
  CHECK(seq.format.find("short") != std::string::npos);
  CHECK(coart::PhoneSet::arpabet().name(seq.phones[2].id) == "AH");
  CHECK(seq.phones[3].end == 1.5);

  const std::string long_text = coart::detail::read_file(beat_tg);
  for (bool little : {true, false})
    for (bool bom : {true, false}) {
      CAPTURE(little);
      CAPTURE(bom);
      const auto u = coart::parse_textgrid(utf16(long_text, little, bom), "u16.TextGrid");
      CHECK(u.size() == 522);
      CHECK(u.phones[100].label == coart::read_textgrid(beat_tg).phones[100].label);
    }
  const auto s16 = coart::parse_textgrid(utf16(short_form, true, true), "s16.TextGrid");
  CHECK(s16.size() == 4);
}

TEST_CASE("TextGrid: tier errors name the tiers there are") {
  coart::TextGridOptions o;
  o.tier = "syllables";
  CHECK_THROWS_WITH_AS(
      coart::parse_textgrid(short_form, "t.TextGrid", o),
      "coart: t.TextGrid: no tier named \"syllables\"; the tiers are \"words\", \"phones\"",
      coart::OptionError);
  o.tier.clear();
  o.tier_index = 3;
  CHECK_THROWS_AS(coart::parse_textgrid(short_form, "t.TextGrid", o), coart::OptionError);
}

TEST_CASE("TextGrid: malformed inputs give errors naming the file and line") {
  const std::string good = coart::detail::read_file(beat_tg);
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto p = s.find(from);
    REQUIRE(p != std::string::npos);
    return s.replace(p, from.size(), to);
  };
  const std::vector<coart_test::Malformed> cases = {
      {"empty file", "", "file ends where"},
      {"truncated", good.substr(0, good.size() - 40), "file ends where"},
      {"truncated mid-way", good.substr(0, good.size() / 2),
       "the interval count 522 is more than the input can hold"},
      {"not a TextGrid", "File type = \"ooTextFile\"\nObject class = \"Pitch 1\"\n",
       ":2: expected a TextGrid"},
      {"wrong interval count", replace("intervals: size = 182", "intervals: size = 183"),
       ": expected an interval xmin"},
      {"text where a number belongs", replace("xmax = 1.87 ", "xmax = abc "),
       ":17: expected an interval xmax, found 'abc'"},
      {"NaN time", replace("xmax = 1.87 ", "xmax = nan "),
       ":17: expected an interval xmax, found 'nan'"},
      {"negative interval",
       std::string(short_form)
           .replace(std::string(short_form).find("0.2\n0.5\n\"HH"), 7, "0.2\n0.1"),
       ":24: interval ends (0.100000 s) before it starts (0.200000 s)"},
      {"billions of intervals", replace("intervals: size = 182", "intervals: size = 4000000000"),
       "is more than the input can hold"},
      {"unterminated string", short_form + std::string("\"IntervalTier\n"), "unterminated string"},
      {"unknown tier class", replace("class = \"IntervalTier\"", "class = \"Bogus\""),
       ":10: unknown tier class"},
      // once the intervals past the declared count were silently ignored
      {"declared interval count too low", replace("intervals: size = 522", "intervals: size = 521"),
       "more after the 2 declared tiers: a tier or interval count lower than the file holds"},
  };
  coart_test::check_malformed(
      cases, "bad.TextGrid",
      [](const std::string& in, const std::string& src) { coart::parse_textgrid(in, src); });
}

TEST_CASE("TextGrid: overlapping or backwards phone intervals are refused") {
  const std::string overlap =
      std::string(short_form).replace(std::string(short_form).find("0.5\n1.0"), 7, "0.4\n1.0");
  CHECK_THROWS_WITH_AS(coart::parse_textgrid(overlap, "o.TextGrid"),
                       doctest::Contains("intervals overlap or go backwards"), coart::ParseError);
}
