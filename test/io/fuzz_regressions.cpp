// Every input a fuzzer ever crashed on is kept in test/fuzz/crashes/<reader>-<name> and replayed
// here: each must now parse or throw coart::Error, nothing else.
#include <coart/io/c3d.hpp>
#include <coart/io/est.hpp>
#include <coart/io/textgrid.hpp>

#include <doctest/doctest.h>

#include <filesystem>

TEST_CASE("fuzzer crash inputs stay fixed") {
  const auto dir = std::filesystem::path(COART_TEST_DATA) / ".." / "fuzz" / "crashes";
  REQUIRE(std::filesystem::is_directory(dir));
  int replayed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.front() == '.') continue;
    const std::string bytes = coart::detail::read_file(entry.path().string());
    CAPTURE(name);
    try {
      if (name.rfind("c3d-", 0) == 0)
        coart::parse_c3d(bytes, name);
      else if (name.rfind("est-", 0) == 0)
        coart::parse_est(bytes, name);
      else if (name.rfind("textgrid-", 0) == 0)
        coart::parse_textgrid(bytes, name);
      else
        FAIL("crash file without a reader prefix (c3d-, est-, textgrid-)");
    } catch (const coart::Error&) {
    }
    ++replayed;
  }
  MESSAGE("replayed " << replayed << " fuzzer crash inputs");
}
