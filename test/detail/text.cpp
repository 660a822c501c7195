#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <doctest/doctest.h>

#include <string>
#include <vector>

using coart::detail::sentences;
using Strings = std::vector<std::string>;

TEST_CASE("sentences: ends at . ! ? ; followed by white space, and at a blank line") {
  CHECK(sentences("Hello there. How are you? Fine!") ==
        Strings{"Hello there.", "How are you?", "Fine!"});
  CHECK(sentences("one; two") == Strings{"one;", "two"});
  CHECK(sentences("  a line\nwith a break\n\nand a paragraph  ") ==
        Strings{"a line with a break", "and a paragraph"});
  CHECK(sentences("It costs 3.50 dollars.") == Strings{"It costs 3.50 dollars."});
  CHECK(sentences("").empty());
  CHECK(sentences(" \n\t ").empty());
}

TEST_CASE("sentences: titles, abbreviations and initials do not end one") {
  CHECK(sentences("Dr. Smith met Mrs. Jones, e.g. at noon. Then J. R. left.") ==
        Strings{"Dr. Smith met Mrs. Jones, e.g. at noon.", "Then J. R. left."});
}

TEST_CASE("sentences: a run-on sentence is cut after a comma before the limit, else at it") {
  std::string run_on;
  for (int i = 0; i < 25; ++i) run_on += "word" + std::to_string(i) + (i == 7 ? ", " : " ");
  const auto s = sentences(run_on, 10);
  REQUIRE(s.size() == 3);
  CHECK(s[0] == "word0 word1 word2 word3 word4 word5 word6 word7,");  // the comma, 8 words
  CHECK(s[1] == "word8 word9 word10 word11 word12 word13 word14 word15 word16 word17");
  CHECK(s[2] == "word18 word19 word20 word21 word22 word23 word24");
  // nothing but white space is lost
  std::string joined;
  for (const auto& x : s) joined += x + " ";
  CHECK(joined == run_on);
}

TEST_CASE("the former private names still name the public helpers") {
  CHECK(coart::detail::trim(" a ") == "a");
  CHECK(coart::detail::format_number(0.5) == "0.5");
  CHECK(coart::detail::extension_of("x.csv") == "csv");
  CHECK(coart::detail::sentences("One. Two.") == Strings{"One.", "Two."});
  CHECK(coart::detail::printable_message("a\x01") == coart::printable_message("a\x01"));
}

TEST_CASE("printable_message: control bytes as \\xNN, tab and newline kept, the middle elided") {
  CHECK(coart::printable_message(std::string("a\0b\x1b\tc\n", 7)) == "a\\x00b\\x1b\tc\n");
  const std::string huge(5000, 'x');
  const std::string shown = coart::printable_message(huge);
  CHECK(shown.size() < coart::max_message_bytes + 40);
  CHECK(shown.find("[... 4000 bytes ...]") != std::string::npos);
}
