// synth/sample_keys.hpp: samples about the origin, blended frames and weights, against a
// straightforward reference, for every storage of the keys (a matrix of channel vectors, a
// std::vector of other key shapes).
#include <coart/synth/sample_keys.hpp>

#include "key_sets.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace {
/// SampleKeys<K>::frame against a straightforward reference, coefficient by coefficient: sample
/// keys gain * (key - origin) (an override's values and gain at sample 2, phone 3, which samples
/// 0 and 4 use without one), then sum_m w_m * sample_m from m = 0 and the origin last (blend's
/// order), clamped when the key set has a range; every count from 0 (silence) to 6, at the
/// weights' full capacity. The largest difference over every frame, relative to the frame's
/// size: 0 unless the compiler contracts into fused multiply-adds.
template <class K>
double largest_frame_error(K like, bool clamp) {
  using T = coart::KeyShapeTraits<K>;
  using S = typename T::Scalar;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2, 2);
  auto random_key = [&] {
    K k = like;
    for (auto& x : T::coeffs(k)) x = static_cast<S>(u(rng));
    return k;
  };
  using St = coart::KeyStorage<K>;  // a std::vector<K>, or for channel vectors a matrix
  coart::KeySetOf<K> set;
  St::resize(set.phone_keys, 6, like);
  for (std::size_t p = 0; p < 6; ++p) St::coeffs(set.phone_keys, p) = T::coeffs(random_key());
  set.origin = random_key();
  set.gain = {1.0, 0.5, 1.25, 2.0, 1.0, 0.75};
  set.source = "random keys";
  if (clamp) {
    St::set(set.lo, T::zero_like(like)), St::set(set.hi, T::zero_like(like));
    St::coeffs(set.lo).setConstant(S(-1.5));
    St::coeffs(set.hi).setConstant(S(1));
  }
  coart::KeyOverrideOf<K> o{2, random_key(), 0.5};
  St::coeffs(o.values)[1] = std::numeric_limits<S>::quiet_NaN();  // keeps the key's coefficient
  const std::vector<coart::PhoneId> phones{3, 1, 3, 5, 3, 2, 4, 0};
  coart::SampleKeys<K> keys(set);
  for (std::size_t i = 0; i < phones.size(); ++i) keys.add(phones[i], i == 2 ? &o : nullptr);
  REQUIRE(keys.size() == phones.size());
  const auto z = T::coeffs(set.origin);
  const auto n = z.size();
  auto sample = [&](std::size_t i, Eigen::Index c) {  // gain (key - origin) at coefficient c
    double g = set.gain[phones[i]];
    S key = St::coeffs(set.phone_keys, phones[i])[c];
    if (i == 2) {
      if (!std::isnan(St::coeffs(o.values)[c])) key = St::coeffs(o.values)[c];
      g *= o.gain;
    }
    return static_cast<S>(g) * (key - z[c]);
  };
  double worst = 0;
  for (int count = 0; count <= 6; ++count) {
    coart::BlendWeights<6> b;
    b.count = count;
    for (int m = 0; m < count; ++m) {
      const auto i = static_cast<std::size_t>(m);
      b.sample[i] = (3 * m + count) % 8;  // samples out of order, some twice
      b.weight[i] = u(rng);
    }
    K out = T::zero_like(like);
    keys.frame(b, out);
    for (Eigen::Index c = 0; c < n; ++c) {
      S want = count == 0 ? sample(7, c) : S(0);  // silence: phone 0
      for (int m = 0; m < count; ++m) {
        const auto i = static_cast<std::size_t>(m);
        const S term =
            static_cast<S>(b.weight[i]) * sample(static_cast<std::size_t>(b.sample[i]), c);
        want = m == 0 ? term : want + term;
      }
      want += z[c];
      if (clamp) want = std::min(std::max(want, S(-1.5)), S(1));
      worst = std::max(worst, std::abs(static_cast<double>(T::coeffs(out)[c] - want)));
    }
  }
  // a frame of another size than the keys' is refused, not written past
  if constexpr (requires { K::RowsAtCompileTime; }) {
    if constexpr (K::RowsAtCompileTime == Eigen::Dynamic) {
      K wrong(like.rows() + 1, like.cols());
      coart::BlendWeights<6> b;
      b.count = 1;
      CHECK_THROWS_AS(keys.frame(b, wrong), coart::DimensionError);
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("SampleKeys: frames are origin + sum w gain (key - origin); weights merge per phone") {
  auto k = coart_test::three_channels();
  k.gain[2] = 2;
  const auto set = coart::key_set_of<Eigen::VectorXd>(k);
  coart::SampleKeys<Eigen::VectorXd> s(set);
  s.add(1);
  s.add(2);
  const coart::KeyOverride o{0, {}, 0.5};
  s.add(1, &o);
  CHECK(s.size() == 3);
  CHECK(s.phone(2) == 1);
  CHECK_THROWS_AS(s.add(9), coart::DimensionError);
  coart::BlendWeights<3> b;
  b.count = 3;
  b.sample = {0, 1, 2};
  b.weight = {0.25, 0.5, 0.25};
  Eigen::VectorXd out(3);
  s.frame(b, out);
  const Eigen::Vector3d origin = k.origin, k1(1, 10, -1), k2(2, 20, -2);
  const Eigen::Vector3d want =
      origin + 0.25 * (k1 - origin) + 0.5 * 2 * (k2 - origin) + 0.25 * 0.5 * (k1 - origin);
  CHECK((out - want).norm() < 1e-12);
  std::vector<coart::KeyWeight> w;
  s.weights(b, w);
  REQUIRE(w.size() == 2);  // phone 1 twice: one weight
  CHECK(w[0].phone == 1);
  CHECK(w[0].weight == doctest::Approx(0.25 + 0.25 * 0.5));
  CHECK(w[1].weight == doctest::Approx(1.0));
  // no weights: the silence key
  b.count = 0;
  s.frame(b, out);
  CHECK(out.isApprox(Eigen::Vector3d(0, 0, 0)));
  s.silence(out);
  CHECK(out.isApprox(Eigen::Vector3d(0, 0, 0)));
  coart::KeySetOf<Eigen::VectorXd> empty;
  CHECK_THROWS_AS(coart::SampleKeys<Eigen::VectorXd>{empty}, coart::DimensionError);
}

TEST_CASE("SampleKeys: a frame is one pass equal to the reference sum, for meshes and small keys") {
  using Mesh = Eigen::Matrix<float, Eigen::Dynamic, 3>;
#ifdef __FMA__
  const double exact = 1e-5;  // fused multiply-adds round differently from the reference
#else
  const double exact = 0;  // the same operations in the same order: bit for bit
#endif
  for (bool clamp : {false, true}) {
    CAPTURE(clamp);
    CHECK(largest_frame_error(Mesh(Mesh::Zero(1000, 3)), clamp) <= exact);
    CHECK(largest_frame_error(Eigen::Matrix<double, 9, 1>(Eigen::Matrix<double, 9, 1>::Zero()),
                              clamp) <= exact);
    CHECK(largest_frame_error(coart_test::FiveFloats{}, clamp) <= exact);
    CHECK(largest_frame_error(Eigen::VectorXd(Eigen::VectorXd::Zero(28)), clamp) <= exact);
  }
}

TEST_CASE("SampleKeys: the keys' storage does not change a frame (channel matrix, struct vector)") {
  // the same keys as the rows of a KeySet and as a std::vector of 3-arrays: bit for bit
  auto k = coart_test::three_channels();
  k.gain[3] = 1.5;
  k.lo = Eigen::Vector3d(0, 0, -3.5);
  k.hi = Eigen::Vector3d(3.5, 35, 0);
  using Three = std::array<double, 3>;
  const auto a = coart::key_set_of<Three>(k);
  const std::vector<coart::KeyOverride> ov{{1, Eigen::Vector3d(NAN, 2, NAN), 2}};
  const auto ao = coart::key_overrides_of<Three>(k, ov);
  coart::SampleKeys<Eigen::VectorXd> channels(k);
  coart::SampleKeys<Three> arrays(a);
  const std::vector<coart::PhoneId> phones{1, 4, 3, 2, 4};
  for (std::size_t i = 0; i < phones.size(); ++i) {
    channels.add(phones[i], i == 1 ? &ov[0] : nullptr);
    arrays.add(phones[i], i == 1 ? &ao[0] : nullptr);
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  int clamped = 0;
  for (int trial = 0; trial < 50; ++trial) {
    coart::BlendWeights<3> b;
    b.count = 1 + trial % 3;
    for (int m = 0; m < b.count; ++m) {
      b.sample[static_cast<std::size_t>(m)] = (trial + m) % 5;
      b.weight[static_cast<std::size_t>(m)] = u(rng);
    }
    Eigen::VectorXd c(3);
    Three s{};
    channels.frame(b, c);
    arrays.frame(b, s);
    for (Eigen::Index i = 0; i < 3; ++i) {
#ifdef __FMA__
      CHECK(c[i] == doctest::Approx(s[static_cast<std::size_t>(i)]));
#else
      CHECK(c[i] == s[static_cast<std::size_t>(i)]);  // the same operations: bit for bit
#endif
      clamped += c[i] == k.lo[i] || c[i] == k.hi[i];
    }
  }
  CHECK(clamped > 0);  // the range acted on some frames
}
