#include <coart/core/concepts.hpp>

#include <doctest/doctest.h>
#include <boost/hana/define_struct.hpp>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace {
struct Mouth {
  BOOST_HANA_DEFINE_STRUCT(Mouth, (float, jawOpen), (float, mouthClose), (float, mouthFunnel));
};
struct Mixed {  // members of different types: not a key shape
  BOOST_HANA_DEFINE_STRUCT(Mixed, (float, a), (double, b));
};
struct Ints {
  BOOST_HANA_DEFINE_STRUCT(Ints, (int, a), (int, b));
};
struct Plain {  // not adapted
  float a, b;
};
}  // namespace

// Which types qualify, and which do not.
static_assert(coart::KeyShape<Eigen::VectorXf>);
static_assert(coart::KeyShape<Eigen::VectorXd>);
static_assert(coart::KeyShape<Eigen::Matrix<float, 9, 1>>);               // PCA coefficients
static_assert(coart::KeyShape<Eigen::Matrix<float, Eigen::Dynamic, 3>>);  // #V by 3 vertices
static_assert(coart::KeyShape<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>);
static_assert(coart::KeyShape<std::array<float, 51>>);
static_assert(coart::KeyShape<Mouth>);             // FACS / ARKit struct
static_assert(!coart::KeyShape<Eigen::VectorXi>);  // integers do not blend
static_assert(!coart::KeyShape<std::array<int, 4>>);
static_assert(!coart::KeyShape<Mixed>);  // one member type required
static_assert(!coart::KeyShape<Ints>);
static_assert(!coart::KeyShape<Plain>);               // adapt it first
static_assert(!coart::KeyShape<std::vector<float>>);  // no traits: specialize KeyShapeTraits
static_assert(!coart::KeyShape<float>);
// The diagnostic a user sees for a non-key shape is checked by the compile-fail test
// test/core/concepts_not_a_key_shape.cpp: "coart: NOT_A_KEY_SHAPE: specialize ...".

TEST_CASE("blend of Eigen vectors, fused for 1..4 shapes and looped beyond") {
  std::vector<Eigen::VectorXd> shapes;
  for (int m = 0; m < 6; ++m) shapes.push_back(Eigen::VectorXd::Constant(5, m + 1.0));
  for (std::size_t n = 0; n <= shapes.size(); ++n) {
    std::vector<double> w(n, 0.5);
    std::vector<const Eigen::VectorXd*> ptrs;
    for (std::size_t m = 0; m < n; ++m) ptrs.push_back(&shapes[m]);
    Eigen::VectorXd out = Eigen::VectorXd::Constant(5, 99);
    coart::blend(w, ptrs, out);
    double expected = 0;
    for (std::size_t m = 0; m < n; ++m) expected += 0.5 * (static_cast<double>(m) + 1.0);
    CHECK(out.isConstant(expected));
  }
}

TEST_CASE("blend of #V by 3 meshes and of std::array") {
  Eigen::Matrix<float, Eigen::Dynamic, 3> a =
      Eigen::Matrix<float, Eigen::Dynamic, 3>::Random(100, 3);
  Eigen::Matrix<float, Eigen::Dynamic, 3> b =
      Eigen::Matrix<float, Eigen::Dynamic, 3>::Random(100, 3);
  auto out = coart::KeyShapeTraits<decltype(a)>::zero_like(a);
  CHECK(out.rows() == 100);
  coart::blend(std::array{0.25, 0.75}, std::array{std::cref(a), std::cref(b)}, out);
  CHECK(out.isApprox(0.25f * a + 0.75f * b));

  std::array<float, 4> x{1, 2, 3, 4}, y{4, 3, 2, 1}, o{};
  coart::blend(std::vector<float>{1, 1}, std::vector<std::array<float, 4>>{x, y}, o);
  CHECK(o == std::array<float, 4>{5, 5, 5, 5});
}

TEST_CASE("a Hana-adapted struct blends and names its channels") {
  Mouth open{0.8f, 0.0f, 0.1f}, closed{0.0f, 0.6f, 0.3f}, out{};
  coart::blend(std::array{0.5f, 0.5f}, std::array{&open, &closed}, out);
  CHECK(out.jawOpen == doctest::Approx(0.4f));
  CHECK(out.mouthClose == doctest::Approx(0.3f));
  CHECK(out.mouthFunnel == doctest::Approx(0.2f));
  const auto names = coart::channel_names<Mouth>();
  REQUIRE(names.size() == 3);
  CHECK(names[0] == "jawOpen");
  CHECK(names[2] == "mouthFunnel");
  CHECK(coart::channel_names<Eigen::VectorXf>().empty());
  CHECK(coart::coefficient_count(out) == 3);
}

TEST_CASE("blend rejects mismatched counts and sizes") {
  Eigen::VectorXd a = Eigen::VectorXd::Ones(3), b = Eigen::VectorXd::Ones(4), out(3);
  CHECK_THROWS_AS(coart::blend(std::vector<double>{1}, std::vector{&a, &a}, out),
                  coart::DimensionError);
  CHECK_THROWS_AS(coart::blend(std::vector<double>{1, 1}, std::vector{&a, &b}, out),
                  coart::DimensionError);
}

TEST_CASE("blend may write into one of its inputs") {
  Eigen::VectorXd a = Eigen::VectorXd::Constant(4, 2), b = Eigen::VectorXd::Constant(4, 4);
  coart::blend(std::array{0.5, 0.5}, std::array{&a, &b}, a);
  CHECK(a.isConstant(3));
}
