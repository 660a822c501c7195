// phone/compare.hpp: phone error rate and boundary differences of one alignment against another.
#include <coart/phone/compare.hpp>

#include <doctest/doctest.h>

#include <cmath>

namespace {
coart::PhoneSequence seq(std::initializer_list<std::tuple<const char*, double, double>> phones) {
  const auto& ps = coart::PhoneSet::arpabet();
  coart::PhoneSequence s;
  for (const auto& [label, start, end] : phones) {
    coart::TimedPhone p;
    p.id = *ps.find(label);
    p.start = start;
    p.end = end;
    p.label = label;
    s.phones.push_back(p);
  }
  return s;
}
}  // namespace

TEST_CASE("compare_alignments: identical alignments have no edits and zero boundary errors") {
  const auto a = seq({{"sil", 0, 0.1}, {"AA", 0.1, 0.3}, {"B", 0.3, 0.4}, {"sil", 0.4, 0.6}});
  const auto c = coart::compare_alignments(a, a);
  CHECK(c.reference_phones == 2);  // silences are left out
  CHECK(c.hypothesis_phones == 2);
  CHECK(c.edits == 0);
  CHECK(c.matched == 2);
  REQUIRE(c.errors.size() == 4);
  CHECK(c.median() == 0);
  CHECK(c.within(0) == 1);
  CHECK(c.phone_error_rate() == 0);
}

TEST_CASE("compare_alignments: a substitution, a deletion and shifted boundaries") {
  const auto ref = seq({{"AA", 0.0, 0.2}, {"B", 0.2, 0.3}, {"M", 0.3, 0.5}, {"IY", 0.5, 0.7}});
  // B became P (substitution), IY is missing (deletion), AA and M are 10 / 30 ms late
  const auto hyp = seq({{"AA", 0.01, 0.21}, {"P", 0.21, 0.33}, {"M", 0.33, 0.53}});
  const auto c = coart::compare_alignments(ref, hyp);
  CHECK(c.edits == 2);
  CHECK(c.phone_error_rate() == doctest::Approx(0.5));
  CHECK(c.matched == 2);  // AA and M
  REQUIRE(c.errors.size() == 4);
  CHECK(c.errors[0] == doctest::Approx(0.01));  // in time order: AA start, AA end, M start, M end
  CHECK(c.errors[2] == doctest::Approx(0.03));
  CHECK(c.bias() == doctest::Approx(0.02));
  CHECK(c.within(0.02) == doctest::Approx(0.5));
  CHECK(c.median() == doctest::Approx(0.03));
}

TEST_CASE("compare_alignments: a phone matched by id but not overlapping counts no boundary") {
  const auto ref = seq({{"AA", 0.0, 0.2}});
  const auto hyp = seq({{"AA", 0.5, 0.7}});
  const auto c = coart::compare_alignments(ref, hyp);
  CHECK(c.edits == 0);
  CHECK(c.matched == 0);
  CHECK(std::isnan(c.median()));
  CHECK(c.within(1) == 0);
}

TEST_CASE("AlignmentComparison::add pools counts and boundaries") {
  const auto a = seq({{"AA", 0, 0.2}});
  auto c = coart::compare_alignments(a, a);
  c.add(coart::compare_alignments(a, seq({{"IY", 0, 0.2}})));
  CHECK(c.reference_phones == 2);
  CHECK(c.edits == 1);
  CHECK(c.matched == 1);
  CHECK(c.errors.size() == 2);
  CHECK(c.phone_error_rate() == doctest::Approx(0.5));
}
