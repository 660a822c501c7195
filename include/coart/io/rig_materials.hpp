#pragma once
/// \file rig_materials.hpp
/// The looks of a face rig's surfaces from their material names, for meshes that name their
/// materials but come without textures (an OBJ's `usemtl` groups, as ICT FaceKit ships them):
/// skin, the whites of the eyes, irises and pupils, teeth, gums and tongue, brows.
///
/// material_surface() reads the name (any case; the first rule that matches):
///
/// | the name contains | surface | base colour (sRGB) | roughness |
/// |---|---|---|---|
/// | occlusion, lacrimal, blend, tear, lash | eye cover: a layer a texture makes see-through (left
/// out) | | | | brow | brows | 40 30 25 | 0.6 | | pupil | pupil | 5 5 5 | 0.2 | | cornea | cornea:
/// clear, alpha 0.1 | 255 255 255 | 0.05 | | iris | eyeball: the inner eye, painted (below) | 240
/// 236 228 | 0.25 | | sclera, eyewhite, eye_white | eye white: the eye's outer shell | 240 236 228
/// | 0.25 | | eye | eyeball | 240 236 228 | 0.25 | | teeth, tooth | teeth | 235 228 210 | 0.35 | |
/// gum, tongue, mouth | gums and tongue | 190 90 95 | 0.4 | | anything else (face, head, body) |
/// skin | 217 168 143 | 0.55 |
///
/// paint_eyes() gives untextured eyes an iris: each connected part of an eyeball material is an
/// eye looking along +z (the face's front, as in glTF); of its triangles in front of its centre,
/// those within 0.12 of its radius (its bounding box's largest half-width across z) of the axis
/// through the centre become the pupil, those within 0.33 the iris (brown: sRGB 95 70 50); the
/// rest stays white. Where an eye-white shell (ICT's sclera) holds an eyeball, the same front
/// disc of the shell becomes the cornea, so that the iris shows through it.
///
///     Rig rig = coart::rig_from_blendshapes(set);  // io/obj_blendshapes.hpp: calls both
///     coart::drop_eye_covers(rig);
///     coart::paint_eyes(rig);

#include <coart/io/gltf.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

enum class Surface { skin, eye_cover, brows, pupil, cornea, iris, eyeball, eye_white, teeth, gums };

/// The surface a material name stands for (the table above).
inline Surface material_surface(std::string_view name) {
  std::string n(name);
  for (auto& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto has = [&](std::initializer_list<const char*> keys) {
    return std::any_of(keys.begin(), keys.end(),
                       [&](const char* k) { return n.find(k) != std::string::npos; });
  };
  if (has({"occlusion", "lacrimal", "blend", "tear", "lash"})) return Surface::eye_cover;
  if (has({"brow"})) return Surface::brows;
  if (has({"pupil"})) return Surface::pupil;
  if (has({"cornea"})) return Surface::cornea;
  if (has({"iris"})) return Surface::eyeball;
  if (has({"sclera", "eyewhite", "eye_white"})) return Surface::eye_white;
  if (has({"eye"})) return Surface::eyeball;
  if (has({"teeth", "tooth"})) return Surface::teeth;
  if (has({"gum", "tongue", "mouth"})) return Surface::gums;
  return Surface::skin;
}

namespace detail {
/// An sRGB byte as a linear colour component (glTF's baseColorFactor is linear).
inline float linear_from_srgb(int byte) {
  const double c = byte / 255.0;
  return static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}
inline RigMaterial look(std::string name, int r, int g, int b, float roughness, float alpha = 1) {
  RigMaterial m;
  m.name = std::move(name);
  m.color = {linear_from_srgb(r), linear_from_srgb(g), linear_from_srgb(b), alpha};
  m.roughness = roughness;
  m.blend = alpha < 1;
  return m;
}
}  // namespace detail

/// The look of a surface (the table above), named `name`.
inline RigMaterial surface_look(Surface s, std::string name) {
  switch (s) {
    case Surface::brows: return detail::look(std::move(name), 40, 30, 25, 0.6f);
    case Surface::pupil: return detail::look(std::move(name), 5, 5, 5, 0.2f);
    case Surface::cornea: return detail::look(std::move(name), 255, 255, 255, 0.05f, 0.1f);
    case Surface::iris: return detail::look(std::move(name), 95, 70, 50, 0.3f);
    case Surface::eyeball:
    case Surface::eye_white: return detail::look(std::move(name), 240, 236, 228, 0.25f);
    case Surface::teeth: return detail::look(std::move(name), 235, 228, 210, 0.35f);
    case Surface::gums: return detail::look(std::move(name), 190, 90, 95, 0.4f);
    case Surface::eye_cover:
    case Surface::skin: break;
  }
  return detail::look(std::move(name), 217, 168, 143, 0.55f);
}

/// The look a material of this name gets when nothing else gives it one.
inline RigMaterial default_material(const std::string& name) {
  return surface_look(material_surface(name), name);
}

/// Leave out the triangles of eye covers (material_surface() == Surface::eye_cover: ICT's eye
/// occlusion, lacrimal fluid and eye blend layers and its eyelash cards, which textures make
/// see-through; untextured they hide the eyes or draw dark bands over them), and the vertices
/// only they use. Returns the names of the materials left
/// out.
template <class = void>
std::vector<std::string> drop_eye_covers(Rig& rig) {
  std::vector<std::string> dropped;
  std::vector<char> cover(rig.materials.size(), 0);
  for (std::size_t m = 0; m < rig.materials.size(); ++m)
    if (material_surface(rig.materials[m].name) == Surface::eye_cover)
      cover[m] = 1, dropped.push_back(rig.materials[m].name);
  if (dropped.empty()) return dropped;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index f = 0; f < rig.triangles.rows(); ++f)
    if (!cover.at(static_cast<std::size_t>(rig.triangle_materials.at(static_cast<std::size_t>(f)))))
      keep.push_back(f);
  keep_triangles(rig, keep);
  return dropped;
}

namespace detail {
/// One connected part of one material's triangles, with its bounding box.
struct PaintedEye {
  Eigen::Index root;
  std::size_t material;
  Eigen::RowVector3f lo = Eigen::RowVector3f::Constant(INFINITY), hi = -lo;
  Eigen::RowVector3f centre() const { return (lo + hi) / 2; }
  float radius() const { return std::max(hi.x() - lo.x(), hi.y() - lo.y()) / 2; }
};

/// The parts of the eyeball materials (eyes) and of the eye-white materials (shells).
template <class = void>
void find_eyes(const Rig& rig, const std::vector<Eigen::Index>& roots,
               std::vector<PaintedEye>& eyes, std::vector<PaintedEye>& shells) {
  auto eye_of = [&](std::vector<PaintedEye>& list, Eigen::Index r, std::size_t m) -> PaintedEye& {
    for (auto& e : list)
      if (e.root == r && e.material == m) return e;
    list.push_back({r, m});
    return list.back();
  };
  for (Eigen::Index f = 0; f < rig.triangles.rows(); ++f) {
    const auto m = static_cast<std::size_t>(rig.triangle_materials[static_cast<std::size_t>(f)]);
    const Surface s = material_surface(rig.materials.at(m).name);
    if (s != Surface::eyeball && s != Surface::eye_white) continue;
    PaintedEye& e = eye_of(s == Surface::eyeball ? eyes : shells,
                           roots[static_cast<std::size_t>(rig.triangles(f, 0))], m);
    for (int k = 0; k < 3; ++k)
      e.lo = e.lo.cwiseMin(rig.neutral.row(rig.triangles(f, k))),
      e.hi = e.hi.cwiseMax(rig.neutral.row(rig.triangles(f, k)));
  }
}

/// The front triangles of the eyes get a pupil or an iris material, those of the shells that
/// hold an eye a cornea, by their distance from the part's centre.
template <class = void>
void paint_eye_triangles(Rig& rig, const std::vector<Eigen::Index>& roots,
                         const std::vector<PaintedEye>& eyes,
                         const std::vector<const PaintedEye*>& held, float pupil, float iris) {
  // the new materials, one of each kind per painted material
  std::vector<int> as_pupil(rig.materials.size(), -1), as_iris(rig.materials.size(), -1),
      as_cornea(rig.materials.size(), -1);
  auto add = [&](std::vector<int>& slot, std::size_t m, Surface s, const char* suffix) {
    if (slot[m] < 0) {
      slot[m] = static_cast<int>(rig.materials.size());
      rig.materials.push_back(surface_look(s, rig.materials[m].name + suffix));
    }
    return slot[m];
  };
  for (Eigen::Index f = 0; f < rig.triangles.rows(); ++f) {
    const auto m = static_cast<std::size_t>(rig.triangle_materials[static_cast<std::size_t>(f)]);
    if (m >= as_pupil.size()) continue;  // a material added here
    const auto r = roots[static_cast<std::size_t>(rig.triangles(f, 0))];
    const PaintedEye* eye = nullptr;
    bool shell = false;
    for (const auto& e : eyes)
      if (e.root == r && e.material == m) eye = &e;
    for (const PaintedEye* s : held)
      if (s->root == r && s->material == m) eye = s, shell = true;
    if (!eye) continue;
    Eigen::RowVector3f c = Eigen::RowVector3f::Zero();
    for (int k = 0; k < 3; ++k) c += rig.neutral.row(rig.triangles(f, k)) / 3.0f;
    const Eigen::RowVector3f o = eye->centre();
    if (c.z() <= o.z()) continue;
    const float d = std::hypot(c.x() - o.x(), c.y() - o.y()) / std::max(eye->radius(), 1e-20f);
    if (shell) {
      if (d < iris)
        rig.triangle_materials[static_cast<std::size_t>(f)] =
            add(as_cornea, m, Surface::cornea, "_cornea");
    } else if (d < pupil) {
      rig.triangle_materials[static_cast<std::size_t>(f)] =
          add(as_pupil, m, Surface::pupil, "_pupil");
    } else if (d < iris) {
      rig.triangle_materials[static_cast<std::size_t>(f)] = add(as_iris, m, Surface::iris, "_iris");
    }
  }
}
}  // namespace detail

/// Give the eyeballs of an untextured rig a pupil and an iris, and their shells a cornea (the
/// rules above). Returns the number of eyes painted.
template <class = void>
std::size_t paint_eyes(Rig& rig, float pupil = 0.12f, float iris = 0.33f) {
  const auto nf = rig.triangles.rows();
  if (rig.materials.empty()) return 0;
  if (rig.triangle_materials.size() != static_cast<std::size_t>(nf))
    throw DimensionError("rig: " + std::to_string(rig.triangle_materials.size()) +
                         " triangle materials for " + std::to_string(nf) + " triangles");
  const std::vector<Eigen::Index> roots = detail::triangle_part_roots(rig);
  std::vector<detail::PaintedEye> eyes, shells;
  detail::find_eyes(rig, roots, eyes, shells);
  // a shell holds an eyeball whose centre lies within it
  std::vector<const detail::PaintedEye*> held;
  for (const auto& s : shells)
    if (std::any_of(eyes.begin(), eyes.end(), [&](const detail::PaintedEye& e) {
          return (e.centre().array() > s.lo.array()).all() &&
                 (e.centre().array() < s.hi.array()).all();
        }))
      held.push_back(&s);
  detail::paint_eye_triangles(rig, roots, eyes, held, pupil, iris);
  return eyes.size();
}

}  // namespace coart
