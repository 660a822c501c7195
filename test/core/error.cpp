#include <coart/core/error.hpp>

#include <doctest/doctest.h>

#include <string>

TEST_CASE("error messages start with coart: and name the file and place") {
  const coart::ParseError e(coart::Location::at_line("take1.TextGrid", 12),
                            "expected 'xmax =', found 'xmin ='");
  CHECK(std::string(e.what()) == "coart: take1.TextGrid:12: expected 'xmax =', found 'xmin ='");
  CHECK(e.where().line == 12);

  const coart::ParseError b(coart::Location::at_byte("take1.c3d", 512), "bad point count");
  CHECK(std::string(b.what()) == "coart: take1.c3d: byte 512: bad point count");

  const coart::DimensionError d("blend: 2 weights for 3 key shapes");
  CHECK(std::string(d.what()) == "coart: blend: 2 weights for 3 key shapes");

  const coart::UnknownLabelError u(coart::Location::at_line("a.lab", 3), "XX");
  CHECK(std::string(u.what()) == "coart: a.lab:3: unknown phone label 'XX'");
  CHECK(u.label() == "XX");
}

TEST_CASE("every coart error is a coart::Error and a std::exception") {
  auto throws = [](auto e) {
    try {
      throw e;
    } catch (const coart::Error& caught) {
      return std::string(caught.what()).rfind("coart: ", 0) == 0;
    }
  };
  CHECK(throws(coart::IoError(coart::Location{"x.csv"}, "cannot open")));
  CHECK(throws(coart::NumericError("nan")));
  CHECK(throws(coart::OptionError("degree 9")));
  CHECK(throws(coart::UnknownLabelError({}, "Q")));
}

TEST_CASE("messages show control bytes and elide the middle of a huge one") {
  const coart::ParseError nul(coart::Location{"a.lab"}, std::string("label 'A\0B\x1b'", 12));
  CHECK(std::string(nul.what()) == "coart: a.lab: label 'A\\x00B\\x1b'");
  const coart::ParseError big(coart::Location{"b.lab"}, std::string(10'000'000, 'x'));
  const std::string m = big.what();
  CHECK(m.size() < 1100);
  CHECK(m.find("bytes ...]") != std::string::npos);
  CHECK(m.rfind("coart: b.lab: xxx", 0) == 0);
}
