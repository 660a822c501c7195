#include <coart/io/csv_frames.hpp>

#include <coart/core/text.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>

namespace {
// a reader's row function: column 0 the time, the rest the values
auto time_first = [](const auto& cells, const coart::Location&, std::vector<double>& v) {
  double x = 0;
  for (std::size_t i = 1; i < cells.size(); ++i)
    v.push_back(coart::try_parse_double(cells[i], x) ? x : NAN);
  return coart::try_parse_double(cells[0], x) ? x : NAN;
};

coart::MotionTrack read(const std::string& text, double rate = 0) {
  coart::detail::CsvFrames csv(text, "take.csv");
  coart::MotionTrack t;
  t.source = "take.csv";
  for (std::size_t i = 1; i < csv.header().size(); ++i) t.channels.emplace_back(csv.header()[i]);
  csv.read(t, rate, time_first);
  return t;
}
}  // namespace

TEST_CASE("CsvFrames: the header, then a frame a row; blank rows skipped, a BOM dropped") {
  const auto t =
      read("\xEF\xBB\xBFtime,jawOpen,mouthClose\n0,0.1,0.2\n\n0.5,0.3,0.4\n1.0,0.5,0.6\n");
  CHECK(t.channels == std::vector<std::string>{"jawOpen", "mouthClose"});
  REQUIRE(t.values.rows() == 3);
  CHECK(t.values(1, 0) == 0.3);
  CHECK(t.values(2, 1) == 0.6);
  CHECK(t.times == std::vector<double>{0, 0.5, 1.0});
  CHECK(t.rate == doctest::Approx(2));  // estimated from the times
  CHECK(read("t,a\n0,1\n0.1,2\n", 30).rate == 30);
}

TEST_CASE("CsvFrames: an empty file, a short row and times that do not increase are refused") {
  CHECK_THROWS_WITH_AS(read(""), doctest::Contains("take.csv:1: empty file"), coart::ParseError);
  CHECK_THROWS_WITH_AS(read("t,a,b\n0,1,2\n0.1,3\n"),
                       doctest::Contains("take.csv:3: expected 3 fields, found 2"),
                       coart::ParseError);
  CHECK_THROWS_WITH_AS(read("t,a\n0,1\n0.2,2\n0.2,3\n"),
                       doctest::Contains("take.csv:4: time 0.2 does not come after 0.2"),
                       coart::ParseError);
}
