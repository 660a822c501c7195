#include <coart/io/rig_materials.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {
/// A UV sphere of radius r about c, #rings by #segments quads (poles fanned), material m.
void add_sphere(coart::Rig& rig, Eigen::RowVector3f c, float r, int m, int rings = 24,
                int segments = 32) {
  const auto first = rig.neutral.rows();
  std::vector<Eigen::RowVector3f> v;
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
      v.push_back(c + r * Eigen::RowVector3f(static_cast<float>(std::sin(th) * std::cos(ph)),
                                             static_cast<float>(std::sin(th) * std::sin(ph)),
                                             static_cast<float>(std::cos(th))));  // +z pole first
    }
  v.push_back(c + Eigen::RowVector3f(0, 0, r));
  v.push_back(c - Eigen::RowVector3f(0, 0, r));
  std::vector<Eigen::RowVector3i> t;
  auto at = [&](int i, int j) {
    return static_cast<int>(first) + (i - 1) * segments + (j % segments);
  };
  const int top = static_cast<int>(first) + static_cast<int>(v.size()) - 2, bottom = top + 1;
  for (int j = 0; j < segments; ++j) {
    t.emplace_back(top, at(1, j), at(1, j + 1));
    t.emplace_back(bottom, at(rings - 1, j + 1), at(rings - 1, j));
    for (int i = 1; i + 1 < rings; ++i) {
      t.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      t.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  rig.neutral.conservativeResize(first + static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t k = 0; k < v.size(); ++k)
    rig.neutral.row(first + static_cast<Eigen::Index>(k)) = v[k];
  const auto f0 = rig.triangles.rows();
  rig.triangles.conservativeResize(f0 + static_cast<Eigen::Index>(t.size()), 3);
  for (std::size_t k = 0; k < t.size(); ++k)
    rig.triangles.row(f0 + static_cast<Eigen::Index>(k)) = t[k];
  rig.triangle_materials.insert(rig.triangle_materials.end(), t.size(), m);
}

std::size_t triangles_named(const coart::Rig& r, const std::string& name) {
  std::size_t n = 0;
  for (int m : r.triangle_materials) n += r.materials[static_cast<std::size_t>(m)].name == name;
  return n;
}
}  // namespace

TEST_CASE("material names: ICT FaceKit's, Ready Player Me's and others by what they contain") {
  using coart::Surface;
  const std::vector<std::pair<const char*, Surface>> cases = {
      {"M_Face", Surface::skin},
      {"M_BackHead", Surface::skin},
      {"M_GumsTongue", Surface::gums},
      {"M_Teeth", Surface::teeth},
      {"M_ScleraLeft", Surface::eye_white},
      {"M_IrisRight", Surface::eyeball},
      {"M_LacrimalFluid", Surface::eye_cover},
      {"M_EyeBlend", Surface::eye_cover},
      {"M_EyeOcclusion", Surface::eye_cover},
      {"M_EyeLashes", Surface::eye_cover},
      {"Wolf3D_Teeth", Surface::teeth},
      {"EyeLeft", Surface::eyeball},
      {"Eyebrows", Surface::brows},
      {"iris_pupil", Surface::pupil},
      {"Cornea", Surface::cornea},
      {"Body", Surface::skin}};
  for (const auto& c : cases) {
    CAPTURE(c.first);  // not a structured binding: clang 14 cannot capture one
    CHECK(coart::material_surface(c.first) == c.second);
  }
  // the looks: linear colours (glTF's), named as asked
  const coart::RigMaterial skin = coart::default_material("M_Face");
  CHECK(skin.name == "M_Face");
  CHECK(skin.color[0] == doctest::Approx(0.693).epsilon(0.01));  // sRGB 217
  CHECK(skin.color[2] == doctest::Approx(0.275).epsilon(0.01));  // sRGB 143
  CHECK_FALSE(skin.blend);
  CHECK(coart::default_material("Cornea").blend);
  CHECK(coart::default_material("M_Teeth").color[2] > 0.6f);
  CHECK(coart::default_material("M_GumsTongue").color[0] >
        3 * coart::default_material("M_GumsTongue").color[1]);
}

TEST_CASE("drop_eye_covers leaves out the covers' triangles, vertices and materials") {
  coart::Rig r;
  r.materials = {coart::default_material("M_Face"), coart::default_material("M_EyeOcclusion"),
                 coart::default_material("M_Teeth")};
  r.neutral.resize(9, 3);
  for (int v = 0; v < 9; ++v)
    r.neutral.row(v) << static_cast<float>(v), 0, static_cast<float>(v % 3);
  r.triangles.resize(3, 3);
  r.triangles << 0, 1, 2, 3, 4, 5, 6, 7, 8;
  r.triangle_materials = {0, 1, 2};
  r.names = {"jawOpen"};
  r.shapes = {r.neutral};
  r.shapes[0](7, 1) = 1;
  CHECK(coart::drop_eye_covers(r) == std::vector<std::string>{"M_EyeOcclusion"});
  REQUIRE(r.materials.size() == 2);
  CHECK(r.materials[1].name == "M_Teeth");
  CHECK(r.triangle_materials == std::vector<int>{0, 1});
  CHECK(r.neutral.rows() == 6);
  CHECK(r.triangles(1, 1) == 4);  // vertex 7, after the three dropped
  CHECK(r.shapes[0](4, 1) == 1);
  CHECK(coart::drop_eye_covers(r).empty());
  r.triangle_materials.pop_back();
  CHECK_THROWS_AS(coart::paint_eyes(r), coart::DimensionError);
}

TEST_CASE("paint_eyes: a pupil and an iris in front of each eyeball, a cornea in its shell") {
  coart::Rig r;
  r.materials = {coart::default_material("M_IrisLeft"), coart::default_material("M_ScleraLeft"),
                 coart::default_material("M_ScleraRight")};
  r.neutral.resize(0, 3);
  r.triangles.resize(0, 3);
  add_sphere(r, {3, 3, 8}, 1.45f, 0);   // the inner eyeball
  add_sphere(r, {3, 3, 8}, 1.55f, 1);   // its shell
  add_sphere(r, {-3, 3, 8}, 1.55f, 2);  // a shell with no eyeball: left alone
  const auto all = r.triangle_materials.size() / 3;
  CHECK(coart::paint_eyes(r) == 1);
  REQUIRE(r.materials.size() == 6);
  const std::size_t pupil = triangles_named(r, "M_IrisLeft_pupil"),
                    iris = triangles_named(r, "M_IrisLeft_iris"),
                    cornea = triangles_named(r, "M_ScleraLeft_cornea");
  CHECK(pupil == 32);  // the fan about the front pole (its ring 0.13 of the radius off the axis)
  CHECK(iris > 2 * pupil);
  CHECK(pupil + iris + triangles_named(r, "M_IrisLeft") == all);
  CHECK(cornea == pupil + iris);  // the same disc of the same mesh
  CHECK(triangles_named(r, "M_ScleraRight") == all);
  CHECK(coart::material_surface(r.materials[3].name) != coart::Surface::skin);
  // every painted triangle lies in front, within a third of the radius of the axis
  for (std::size_t f = 0; f < r.triangle_materials.size(); ++f)
    if (r.materials[static_cast<std::size_t>(r.triangle_materials[f])].name == "M_IrisLeft_iris") {
      const Eigen::RowVector3f c = (r.neutral.row(r.triangles(static_cast<Eigen::Index>(f), 0)) +
                                    r.neutral.row(r.triangles(static_cast<Eigen::Index>(f), 1)) +
                                    r.neutral.row(r.triangles(static_cast<Eigen::Index>(f), 2))) /
                                   3.0f;
      CHECK(c.z() > 8);
      CHECK(std::hypot(c.x() - 3, c.y() - 3) < 0.33f * 1.45f);
    }
  coart::Rig none;  // no materials: nothing to paint
  CHECK(coart::paint_eyes(none) == 0);
}
