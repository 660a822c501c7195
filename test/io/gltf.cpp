#include <coart/io/gltf.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

namespace {
coart::Rig triangle_rig() {
  coart::Rig r;
  r.neutral.resize(3, 3);
  r.neutral << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  r.triangles.resize(1, 3);
  r.triangles << 0, 1, 2;
  r.names = {"jawOpen"};
  r.shapes = {r.neutral};
  r.shapes[0](2, 1) = 0.5f;
  return r;
}
}  // namespace

TEST_CASE("glTF rigs: non-finite vertices and thresholds are refused, not written as null") {
  auto r = triangle_rig();
  CHECK(coart::rig_to_glb(r).substr(0, 4) == "glTF");
  CHECK_THROWS_AS(coart::rig_to_glb(r, nullptr, std::nanf("")), coart::OptionError);
  CHECK_THROWS_AS(coart::crop_to_moving(r, std::nanf("")), coart::OptionError);
  r.shapes[0](1, 0) = INFINITY;
  CHECK_THROWS_WITH_AS(coart::rig_to_glb(r), doctest::Contains("shape 'jawOpen'"),
                       coart::NumericError);
  r = triangle_rig();
  r.neutral(0, 0) = std::nanf("");
  CHECK_THROWS_AS(coart::rig_to_glb(r), coart::NumericError);
}

TEST_CASE("a .glb whose JSON names its buffer but has no BIN chunk is refused") {
  std::string glb = coart::rig_to_glb(triangle_rig());
  std::uint32_t json_len;
  std::memcpy(&json_len, glb.data() + 12, 4);
  glb.resize(20 + json_len);  // drop the BIN chunk
  const auto size = static_cast<std::uint32_t>(glb.size());
  std::memcpy(glb.data() + 8, &size, 4);
  CHECK_THROWS_WITH_AS(coart::parse_glb(glb, "rig.glb"),
                       doctest::Contains("names buffers but the file has no BIN chunk"),
                       coart::ParseError);
}

TEST_CASE("a rig whose JSON fields have other types: errors name the JSON pointer") {
  const std::string glb = coart::rig_to_glb(triangle_rig());
  auto spoiled = [&](const auto& spoil) {
    coart::Glb g = coart::parse_glb(glb, "rig.glb");
    coart::detail::GltfBuilder b;
    b.doc = g.doc;
    b.bin = g.bin;
    spoil(b.doc);
    return b.glb();
  };
  coart::WeightAnimation a;
  a.names = {"jawOpen"};
  a.times = {0, 1};
  a.weights = Eigen::MatrixXf::Zero(2, 1);
  CHECK(coart::add_weight_animation(spoiled([](auto&) {}), "rig.glb", a).substr(0, 4) == "glTF");
  CHECK_THROWS_WITH_AS(
      coart::add_weight_animation(
          spoiled([](auto& d) { d["meshes"][0]["extras"]["targetNames"][0] = 5; }), "rig.glb", a),
      "coart: rig.glb: /meshes/0/extras/targetNames/0: expected a string, found a number",
      coart::ParseError);
  CHECK_THROWS_WITH_AS(coart::add_weight_animation(
                           spoiled([](auto& d) { d["nodes"][0]["mesh"] = "face"; }), "rig.glb", a),
                       doctest::Contains("/nodes/0/mesh: expected a whole number"),
                       coart::ParseError);
  CHECK_THROWS_WITH_AS(
      coart::add_weight_animation(spoiled([](auto& d) { d["accessors"] = 3; }), "rig.glb", a),
      doctest::Contains("/accessors: expected an array"), coart::ParseError);
}

TEST_CASE("an animation's phones are kept in its extras, and only when given") {
  coart::WeightAnimation a;
  a.name = "coart";
  a.names = {"jawOpen"};
  a.times = {0, 1};
  a.weights = Eigen::MatrixXf::Zero(2, 1);
  const std::string rig = coart::rig_to_glb(triangle_rig());
  auto anim = [&] {
    return coart::parse_glb(coart::add_weight_animation(rig, "rig.glb", a), "a.glb")
        .doc["animations"][0];
  };
  CHECK_FALSE(anim().contains("extras"));
  a.phones = {{0, 0.4, "sil"}, {0.4, 1, "M"}};
  const auto j = anim();
  REQUIRE(j["extras"]["phones"].size() == 2);
  CHECK(j["extras"]["phones"][1][0].get<double>() == doctest::Approx(0.4));
  CHECK(j["extras"]["phones"][1][2] == "M");
}
