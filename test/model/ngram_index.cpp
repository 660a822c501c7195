// model/ngram_index.hpp: the one open-addressing index over n-gram keys, against std::map.
#include <coart/model/ngram_index.hpp>

#include <doctest/doctest.h>

#include <map>
#include <random>
#include <vector>

namespace {
template <int N>
using Key = std::array<coart::PhoneId, N>;

template <int N>
Key<N> random_key(std::mt19937& rng, int ids) {
  std::uniform_int_distribution<int> id(0, ids - 1);
  Key<N> k;
  for (auto& x : k) x = static_cast<coart::PhoneId>(id(rng));
  return k;
}
}  // namespace

TEST_CASE("NgramIndex: inserted keys are found with their positions, others are not") {
  std::mt19937 rng(7);
  coart::NgramIndex<3> index;
  std::map<Key<3>, std::uint32_t> ref;
  CHECK(index.find({1, 2, 3}) == coart::NgramIndex<3>::npos);  // empty: no slots at all
  CHECK(index.find_slot({1, 2, 3}) == nullptr);
  for (int i = 0; i < 3000; ++i) {
    const auto k = random_key<3>(rng, 40);
    bool inserted = false;
    const auto next = static_cast<std::uint32_t>(ref.size());
    const std::uint32_t at = index.find_or_insert(k, next, inserted);
    const auto [it, fresh] = ref.try_emplace(k, next);
    CHECK(inserted == fresh);
    CHECK(at == it->second);
  }
  bool all_found = true;
  for (const auto& [k, i] : ref) all_found = all_found && index.find(k) == i;
  CHECK(all_found);
  // load at most 1/2, a power of two
  CHECK(index.capacity() >= 2 * ref.size());
  CHECK((index.capacity() & (index.capacity() - 1)) == 0);
  // keys with an id above every inserted one are absent
  CHECK(index.find({40, 0, 0}) == coart::NgramIndex<3>::npos);
  CHECK(index.find({0, 0, 40}) == coart::NgramIndex<3>::npos);
}

TEST_CASE("NgramIndex: rebuild maps key i to i, with a value beside each key") {
  std::mt19937 rng(3);
  std::map<Key<2>, double> unique;
  while (unique.size() < 500) unique.emplace(random_key<2>(rng, 30), 0.0);
  std::vector<Key<2>> keys;
  for (const auto& [k, v] : unique) keys.push_back(k);
  coart::NgramIndex<2, double> index;
  index.rebuild(
      keys.size(), [&](std::size_t i) { return keys[i]; },
      [](std::size_t i) { return 0.5 * static_cast<double>(i); });
  CHECK(index.capacity() == 1024);  // the least power of two >= 2 * 500
  bool all = true;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto* s = index.find_slot(keys[i]);
    all = all && s != nullptr && s->index == i && s->key == keys[i] &&
          s->value == 0.5 * static_cast<double>(i) && index.find(keys[i]) == i;
  }
  CHECK(all);
  CHECK(index.find_slot({30, 30}) == nullptr);
  // a rebuild replaces the old contents
  index.rebuild(
      1,
      [](std::size_t) {
        return Key<2>{30, 30};
      },
      [](std::size_t) { return 2.0; });
  CHECK(index.find(keys[0]) == coart::NgramIndex<2, double>::npos);
  REQUIRE(index.find_slot({30, 30}) != nullptr);
  CHECK(index.find_slot({30, 30})->value == 2.0);
  CHECK(index.capacity() == 8);
  index.clear();
  CHECK(index.find({30, 30}) == coart::NgramIndex<2, double>::npos);
}

TEST_CASE("NgramIndex: keys longer than four ids, which the hash mixes rather than packs") {
  coart::NgramIndex<6> index;
  std::vector<Key<6>> keys;
  for (coart::PhoneId a = 0; a < 20; ++a)
    for (coart::PhoneId b = 0; b < 20; ++b)
      keys.push_back({a, b, a, b, 7, static_cast<coart::PhoneId>(a + b)});
  for (std::size_t i = 0; i < keys.size(); ++i)
    index.insert(keys[i], static_cast<std::uint32_t>(i), i + 1);
  bool all = true;
  for (std::size_t i = 0; i < keys.size(); ++i) all = all && index.find(keys[i]) == i;
  CHECK(all);
  CHECK(index.find({0, 0, 0, 0, 7, 1}) == coart::NgramIndex<6>::npos);
  // the empty value takes no room beside the key and the position
  CHECK(sizeof(coart::NgramIndex<6>::Slot) == sizeof(Key<6>) + sizeof(std::uint32_t));
}
