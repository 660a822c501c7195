// learn/relations.hpp: phone samples, phone means and the time-weight relations, with known
// answers.
#include <coart/learn/relations.hpp>
#include <coart/model/ngram_table.hpp>

#include "synthetic.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {
using coart_test::phone;
}  // namespace

TEST_CASE("phone_samples: the frame nearest each midpoint inside the track") {
  const std::vector<double> times{0, 0.1, 0.2, 0.3};
  coart::PhoneSequence s;
  s.phones = {phone(1, -0.2, 0.0), phone(2, 0.0, 0.14), phone(3, 0.14, 0.3), phone(4, 0.3, 0.5)};
  const auto samples = coart::phone_samples(times, s);
  // mids -0.1 (outside), 0.07 (-> 0.1), 0.22 (-> 0.2), 0.4 (outside)
  REQUIRE(samples.size() == 2);
  CHECK(samples[0].id == 2);
  CHECK(samples[0].frame == 1);
  CHECK(samples[0].phone == 1);
  CHECK(samples[1].frame == 2);
  CHECK(samples[1].time == 0.2);
  CHECK(coart::phone_samples({}, s).empty());
}

TEST_CASE("phone_means: per-phone means of the sample frames over every utterance") {
  Eigen::MatrixXd a(3, 2), b(2, 2);
  a << 1, 2, 3, 4, 5, 6;
  b << 10, 20, 30, 40;
  const std::vector<const Eigen::MatrixXd*> frames{&a, &b};
  const std::vector<std::vector<coart::PhoneSample>> samples{
      {{1, 0, 0, 0}, {2, 1, 0, 1}, {1, 2, 0, 2}}, {{2, 1, 0, 0}}};
  const auto m = coart::phone_means(
      samples, [&](std::size_t u) -> const Eigen::MatrixXd& { return *frames[u]; }, 4, 2);
  CHECK(m.counts == std::vector<std::uint32_t>{0, 2, 2, 0});
  CHECK(m.means.row(1) == Eigen::RowVector2d(3, 4));      // (1,2) and (5,6)
  CHECK(m.means.row(2) == Eigen::RowVector2d(16.5, 22));  // (3,4) and (30,40)
  CHECK(m.means.row(0).isZero());
  CHECK(m.means.row(3).isZero());
}

namespace {
// 11 frames at 100 fps; samples at frames 0, 4 and 8 (phones 1, 2, 3) of independent keys; the
// frames between two samples blend them linearly, so every relation's weights are known.
coart::Utterance blended_utterance(Eigen::Matrix3d& keys) {
  keys << 1, 0, 0, 0, 1, 0, 0.5, 0.5, 1;
  coart::Utterance u;
  u.coeffs.resize(11, 3);
  for (int f = 0; f <= 10; ++f) {
    u.times.push_back(f / 100.0);
    const double a = f <= 4 ? f / 4.0 : f <= 8 ? (f - 4) / 4.0 : 1.0;
    const int from = f <= 4 ? 0 : 1;
    u.coeffs.row(f) = (1 - a) * keys.row(from) + a * keys.row(from + 1);
  }
  u.phones.phones = {phone(1, -0.02, 0.02), phone(2, 0.02, 0.06), phone(3, 0.06, 0.1)};
  return u;
}
}  // namespace

TEST_CASE("for_each_occurrence: the weights of the frames between samples, exact when they blend") {
  Eigen::Matrix3d keys;
  const coart::Utterance u = blended_utterance(keys);
  const auto s = coart::phone_samples(u.times, u.phones);
  REQUIRE(s.size() == 3);
  CHECK(s[1].frame == 4);
  CHECK(s[2].frame == 8);
  std::vector<coart::Relation<2>> scratch2;
  std::vector<coart::NgramKey<2>> keys2;
  std::vector<std::size_t> firsts;
  double worst = 0;
  std::size_t relations = 0;
  coart::for_each_occurrence<2>(
      u, s, scratch2,
      [&](const auto& key, std::size_t first, const std::vector<coart::Relation<2>>& rs) {
        keys2.push_back(key);
        firsts.push_back(first);
        for (const auto& r : rs) {  // frame = (1 - t) K_first + t K_next
          worst = std::max({worst, std::abs(r.w[0] - (1 - r.t)), std::abs(r.w[1] - r.t)});
          ++relations;
        }
      });
  CHECK(keys2 == std::vector<coart::NgramKey<2>>{{1, 2}, {2, 3}});
  CHECK(firsts == std::vector<std::size_t>{0, 1});
  CHECK(relations == 6);  // frames 1..3 and 5..7
  CHECK(worst < 1e-9);
  // one triphone over frames 1..7: frame 2 is half K1 + half K2, frame 6 half K2 + half K3
  std::vector<coart::Relation<3>> scratch3;
  int occurrences = 0;
  coart::for_each_occurrence<3>(
      u, s, scratch3,
      [&](const auto& key, std::size_t first, const std::vector<coart::Relation<3>>& rs) {
        ++occurrences;
        CHECK(key == coart::NgramKey<3>{1, 2, 3});
        CHECK(first == 0);
        REQUIRE(rs.size() == 7);
        CHECK(rs[1].t == doctest::Approx(0.25));
        CHECK(rs[1].w[0] == doctest::Approx(0.5));
        CHECK(rs[1].w[1] == doctest::Approx(0.5));
        CHECK(std::abs(rs[1].w[2]) < 1e-9);
        CHECK(std::abs(rs[5].w[0]) < 1e-9);
        CHECK(rs[5].w[2] == doctest::Approx(0.5));
      });
  CHECK(occurrences == 1);
  // fewer samples than the order: no occurrence
  std::vector<coart::Relation<4>> scratch4;
  coart::for_each_occurrence<4>(u, s, scratch4, [&](auto&&...) { ++occurrences; });
  CHECK(occurrences == 1);
}
