#include <coart/phone/viseme_map.hpp>

#include <doctest/doctest.h>

#include <set>
#include <string>

TEST_CASE("Oculus 15: every ARPAbet phone in exactly one of 15 classes") {
  const auto& ps = coart::PhoneSet::arpabet();
  const auto& vm = coart::VisemeMap::oculus15();
  CHECK(vm.size() == 15);
  std::set<int> used;
  for (std::size_t p = 0; p < ps.size(); ++p) used.insert(vm.of(static_cast<coart::PhoneId>(p)));
  CHECK(used.size() == 15);
  CHECK(vm.class_name(vm.of(ps.map("B"))) == "PP");
  CHECK(vm.of(ps.map("P")) == vm.of(ps.map("M")));
  CHECK(vm.class_name(vm.of(ps.map("F"))) == "FF");
  CHECK(vm.class_name(vm.of(ps.silence())) == "sil");
  CHECK(vm.class_name(vm.of(ps.map("UW1"))) == "ou");
  CHECK(vm.of(ps.map("S")) != vm.of(ps.map("SH")));
}

TEST_CASE("viseme tables are data: parse errors name the table and line") {
  const coart::PhoneSet ps({"sil", "a", "b", "c"});
  const auto vm =
      coart::VisemeMap::parse("# two classes\nquiet: sil\nopen: a b  # vowels\nshut: c\n", ps);
  CHECK(vm.size() == 3);
  CHECK(vm.class_name(vm.of(2)) == "open");

  auto message = [&](const char* text) {
    try {
      coart::VisemeMap::parse(text, ps, "mine.txt");
    } catch (const coart::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message("quiet: sil\nopen a b c\n") ==
        "coart: mine.txt:2: expected 'Class: PHONE ...', found 'open a b c'");
  CHECK(message("q: sil\no: a b c z\n") == "coart: mine.txt:2: unknown phone label 'z'");
  CHECK(message("q: sil a\no: a b c\n") == "coart: mine.txt:2: phone 'a' is already in class 'q'");
  CHECK(message("q: sil\no: a\n") == "coart: mine.txt: phones in no viseme class: b c");
}
