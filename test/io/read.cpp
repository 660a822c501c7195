#include <coart/io/read.hpp>
#include <coart/io/write_alignment.hpp>

#include <doctest/doctest.h>

#include <filesystem>

TEST_CASE("read_alignment reads the JSON alignment coart align writes") {
  coart::AlignmentTiers t;
  t.phones = {{0.0, 0.2, "sil", 0}, {0.2, 0.35, "M", 0}, {0.35, 0.6, "AA1", 0}};
  t.end = 0.6;
  const auto path = (std::filesystem::temp_directory_path() / "coart_read_alignment.json").string();
  coart::write_file_atomically(path, coart::alignment_json(t).dump());
  const coart::PhoneSequence s = coart::read_alignment(path);
  REQUIRE(s.phones.size() == 3);
  CHECK(s.phones[1].id == *coart::PhoneSet::arpabet().find("M"));
  CHECK(s.phones[2].start == doctest::Approx(0.35));
  CHECK(s.phones[2].end == doctest::Approx(0.6));
  // a JSON file that is no alignment: the file and the place are named
  coart::write_file_atomically(path, R"({"phone": []})");
  CHECK_THROWS_WITH_AS(coart::read_alignment(path), doctest::Contains("no \"phones\""),
                       coart::ParseError);
  std::filesystem::remove(path);
}
