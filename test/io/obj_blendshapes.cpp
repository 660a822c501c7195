#include <coart/io/obj_blendshapes.hpp>
#include <coart/io/write.hpp>

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

namespace {
std::string temp_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "coart_obj_test";
  std::filesystem::create_directories(dir);
  const auto p = (dir / name).string();
  std::filesystem::create_directories(std::filesystem::path(p).parent_path());
  coart::write_file_atomically(p, text);
  return p;
}
const char* quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
}  // namespace

TEST_CASE("OBJ blendshape sets: neutral plus named shapes, ARKit names") {
  const auto neutral = temp_file("neutral.obj", quad);
  const auto open = temp_file("jawOpen.obj", "v 0 -1 0\nv 1 -1 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const auto smile =
      temp_file("mouthSmile_L.obj", "v 0 0 0\nv 1.2 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const auto set = coart::read_obj_blendshapes(neutral, {open, smile});
  CHECK(set.neutral.positions.rows() == 4);
  CHECK(set.neutral.triangles.rows() == 2);  // the quad, fanned
  REQUIRE(set.shapes.size() == 2);
  CHECK(set.shapes[0].name == "jawOpen");
  CHECK(set.shapes[1].name == "mouthSmileLeft");
  CHECK(set.shapes[0].positions(0, 1) == -1.0f);
  CHECK(coart::arkit_shape_name("cheekPuff_R") == "cheekPuffRight");
  CHECK(coart::arkit_shape_name("jawOpen") == "jawOpen");
}

TEST_CASE("OBJ blendshape sets: two shapes of one name are refused") {
  const auto neutral = temp_file("n3.obj", quad);
  const auto a = temp_file("mouthSmile_L.obj", quad);
  std::filesystem::create_directories(std::filesystem::path(a).parent_path() / "other");
  const auto b = temp_file("other/mouthSmileLeft.obj", quad);
  CHECK_THROWS_WITH_AS(
      coart::read_obj_blendshapes(neutral, {a, b}),
      doctest::Contains("other/mouthSmileLeft.obj: the shape 'mouthSmileLeft' is also"),
      coart::ParseError);
  CHECK_THROWS_AS(coart::read_obj_blendshapes(neutral, {a, a}), coart::ParseError);
}

TEST_CASE("OBJ: a shape of another topology, and files that are not meshes") {
  const auto neutral = temp_file("n2.obj", quad);
  const auto tri = temp_file("tri.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
  CHECK_THROWS_WITH_AS(coart::read_obj_blendshapes(neutral, {tri}),
                       doctest::Contains("3 vertices and 1 triangles"), coart::DimensionError);
  const auto empty = temp_file("empty.obj", "# nothing\n");
  CHECK_THROWS_WITH_AS(coart::read_obj_mesh(empty), doctest::Contains("OBJ has no vertices"),
                       coart::ParseError);
  CHECK_THROWS_AS(coart::read_obj_mesh("/nonexistent/x.obj"), coart::IoError);
  const auto bad_face = temp_file("badface.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  CHECK_THROWS_AS(coart::read_obj_mesh(bad_face), coart::Error);
  // tinyobjloader reads these as 0 or infinity: refused, naming the line
  for (const auto& [text, expect] : std::vector<std::pair<std::string, std::string>>{
           {"v 0 0 0\nv abc 0 0\nv 0 1 0\nf 1 2 3\n", ":2: expected a coordinate, found 'abc'"},
           {"v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n", ":3: expected a coordinate, found 'nan'"},
           {"v 0 0 1e39\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            ":1: coordinate 1e+39 is beyond float range"},
           {"v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ":1: a vertex needs x y z"},
           // and a vertex number past int as another vertex (-1: the last)
           {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n",
            ":4: expected a vertex number, found '99999999999999999999'"},
           {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967298\n",
            ":4: expected a vertex number, found '4294967298'"},
           {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1 0 3\n", ":4: expected a vertex number, found '0'"},
           {"v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n",
            ":3: face vertex -3 is before the first vertex (2 so far)"}}) {
    const std::string& obj = text;  // CAPTURE cannot take a structured binding on clang 14
    CAPTURE(obj);
    CHECK_THROWS_WITH_AS(coart::read_obj_mesh(temp_file("badv.obj", text)),
                         doctest::Contains(expect.c_str()), coart::ParseError);
  }
}

TEST_CASE("OBJ materials: the usemtl groups, with the library's colours where it has them") {
  // two quads of two materials; the library defines one of them, and is missing in the second
  const std::string mesh =
      "mtllib faces.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf 1 2 3\nusemtl M_Teeth\n"
      "f 1 2 3 4\nusemtl Skin\nf 5 6 7 8\nusemtl M_Teeth\nf 1 3 4\n";
  const auto with = temp_file("with/faces.obj", mesh);
  temp_file("with/faces.mtl", "newmtl Skin\nKd 0.5 0.25 0.125\nd 0.5\nNs 250\n");
  const coart::ObjMesh m = coart::read_obj_mesh(with);
  REQUIRE(m.materials.size() == 2);
  CHECK(m.materials[0].name == "M_Teeth");  // in order of first use
  CHECK_FALSE(m.materials[0].defined);
  CHECK(m.materials[1].name == "Skin");
  CHECK(m.materials[1].defined);
  CHECK(m.materials[1].diffuse[1] == 0.25f);
  CHECK(m.triangle_materials == std::vector<int>{-1, 0, 0, 1, 1, 0});
  coart::BlendshapeSet set;
  set.neutral = m;
  const coart::Rig r = coart::rig_from_blendshapes(set);
  REQUIRE(r.materials.size() == 3);        // and the triangle before any usemtl: "default", skin
  CHECK(r.materials[1].color[3] == 0.5f);  // the library's alpha ...
  CHECK(r.materials[1].blend);
  CHECK(r.materials[1].roughness == doctest::Approx(0.5));                  // 1 - sqrt(250 / 1000)
  CHECK(r.materials[0].color == coart::default_material("M_Teeth").color);  // ... or the name's
  CHECK(r.materials[2].name == "default");
  CHECK(r.triangle_materials == std::vector<int>{2, 0, 0, 1, 1, 0});

  // the library missing: every name, no colours
  const coart::ObjMesh missing = coart::read_obj_mesh(temp_file("without/faces.obj", mesh));
  REQUIRE(missing.materials.size() == 2);
  CHECK_FALSE(missing.materials[1].defined);
  CHECK(missing.triangle_materials == m.triangle_materials);
  // no library named, or no usemtl: one material, as before
  CHECK(coart::read_obj_mesh(temp_file("plain.obj", mesh.substr(17))).materials.empty());
  CHECK(coart::read_obj_mesh(temp_file("quad.obj", quad)).triangle_materials.empty());
}
