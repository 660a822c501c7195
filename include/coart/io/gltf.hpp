#pragma once
/// \file gltf.hpp
/// glTF 2.0 binary (.glb) face rigs and their animation.
///
/// A Rig is a triangle mesh with named morph targets (absolute shapes of the same topology) and,
/// optionally, a material per triangle (skin, eyes, teeth: io/rig_materials.hpp gives them their
/// looks). rig_to_glb() writes one mesh, one node, one scene: one primitive per material (its own
/// vertices, every primitive with the same morph targets; one primitive without a material when
/// the rig has none), POSITION and NORMAL of the neutral, one morph target per shape (POSITION and
/// NORMAL deltas: the normals of each shape's own surface, averaged once over each vertex's
/// neighbours, so a fold the shape opens is lit as it faces, not as it faced in the neutral; a
/// sparse accessor when the shape moves few enough vertices that sparse storage is smaller), the
/// target names in `mesh.extras.targetNames` (the convention Blender, three.js and Babylon read),
/// and optionally an animation of the morph weights (LINEAR keys at the frame times; its phones, if
/// given, in `animation.extras.phones`). animate_rig() adds an animation to an existing rig .glb,
/// every mesh with morph targets, keeping the rig's own animations; its targets are matched to the
/// curves by io/rig_targets.hpp.
///
/// Layout follows the glTF 2.0 specification: a 12-byte header, a JSON chunk padded with spaces
/// and a BIN chunk padded with zeros to 4 bytes; every accessor has its byteOffset aligned to its
/// component size, POSITION accessors and animation inputs carry min/max.
///
///     coart::Rig rig = coart::rig_from_blendshapes(set);   // io/obj_blendshapes.hpp
///     coart::crop_to_moving(rig, 0.01);                  // keep the parts the shapes move
///     coart::write_file_atomically("face.glb", coart::rig_to_glb(rig));

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/io/rig_targets.hpp>
#include <coart/io/write.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace coart {

/// A surface's look, as a glTF metallic-roughness material without textures.
struct RigMaterial {
  std::string name;
  std::array<float, 4> color{0.8f, 0.8f, 0.8f, 1.0f};  ///< base colour: linear RGB and alpha
  float roughness = 0.5f;
  bool blend = false;  ///< alpha-blended (a clear layer); else opaque
};

struct Rig {
  Eigen::Matrix<float, Eigen::Dynamic, 3> neutral;              ///< #V by 3
  Eigen::Matrix<int, Eigen::Dynamic, 3> triangles;              ///< #F by 3
  std::vector<std::string> names;                               ///< one per shape
  std::vector<Eigen::Matrix<float, Eigen::Dynamic, 3>> shapes;  ///< absolute positions, #V by 3
  std::vector<RigMaterial> materials;   ///< the surfaces; empty: one, with no material
  std::vector<int> triangle_materials;  ///< #F indices into materials (empty when it is)
};

namespace detail {
/// The connected parts of a rig's triangles: for each vertex, the root of its part (union-find
/// over the triangles' vertices).
template <class = void>
std::vector<Eigen::Index> triangle_part_roots(const Rig& rig) {
  std::vector<Eigen::Index> part(static_cast<std::size_t>(rig.neutral.rows()));
  for (std::size_t v = 0; v < part.size(); ++v) part[v] = static_cast<Eigen::Index>(v);
  auto root = [&](Eigen::Index v) {
    while (part[static_cast<std::size_t>(v)] != v)
      v = part[static_cast<std::size_t>(v)] =
          part[static_cast<std::size_t>(part[static_cast<std::size_t>(v)])];
    return v;
  };
  for (Eigen::Index f = 0; f < rig.triangles.rows(); ++f)
    for (int k = 1; k < 3; ++k) {
      const auto a = root(rig.triangles(f, 0)), b = root(rig.triangles(f, k));
      if (a != b) part[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  for (std::size_t v = 0; v < part.size(); ++v) part[v] = root(static_cast<Eigen::Index>(v));
  return part;
}
}  // namespace detail

/// Weight curves for a rig's morph targets: #frames times, #frames by #names values.
struct WeightAnimation {
  std::string name = "speech";
  std::vector<float> times;
  std::vector<std::string> names;  ///< curve names; matched to target names
  Eigen::MatrixXf weights;         ///< #frames by #names
  /// Curves from this index on are secondary (viseme weights beside the channels): they drive
  /// targets by name only when no target matched a primary curve (io/rig_targets.hpp).
  std::size_t secondary_from = static_cast<std::size_t>(-1);
  /// Timed labels kept with the animation, e.g. the phones it was synthesized from: written as
  /// `animation.extras.phones`, `[[start, end, label], ...]` in seconds (players show them).
  struct Label {
    double start = 0, end = 0;
    std::string label;
  };
  std::vector<Label> phones;
};

/// Keep the triangles `tris` (indices into rig.triangles, ascending) and nothing else: the
/// vertices no kept triangle uses and the materials no kept triangle has are dropped, the rest
/// keep their order. Returns the number of vertices kept.
COART_FUNCTION std::size_t keep_triangles(Rig& rig, const std::vector<Eigen::Index>& tris);

/// Keep the parts of the mesh the shapes move. A part is a connected piece of the mesh (vertices
/// joined by triangles: a face, a tooth, a tongue). Every part in which some shape moves a vertex
/// by more than `threshold` (any coordinate) is kept whole, never cut; so is every part no shape
/// moves that lies inside the bounding box of those (teeth, eyes); the other parts (a body, a
/// hat) and vertices no triangle uses are dropped. Returns the number of vertices kept.
COART_FUNCTION std::size_t crop_to_moving(Rig& rig, float threshold);

namespace detail {

/// A glTF document under construction: JSON plus one binary buffer (a template only so that
/// its bodies compile where it is used: GltfBuilder).
template <class = void>
struct BasicGltfBuilder {
  nlohmann::json doc;
  std::string bin;

  /// Append bytes as a bufferView (4-byte aligned); its index.
  int view(const void* data, std::size_t bytes, int target = 0) {
    while (bin.size() % 4) bin.push_back('\0');
    nlohmann::json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    bin.append(static_cast<const char*>(data), bytes);
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size() - 1);
  }
  int accessor(nlohmann::json a) {
    doc["accessors"].push_back(std::move(a));
    return static_cast<int>(doc["accessors"].size() - 1);
  }
  /// A float VEC3 accessor over rows of m, with min/max.
  int vec3(const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& m, int target) {
    const int v = view(m.data(), static_cast<std::size_t>(m.size()) * 4, target);
    return accessor({{"bufferView", v},
                     {"componentType", 5126},
                     {"count", m.rows()},
                     {"type", "VEC3"},
                     {"min", minmax(m, true)},
                     {"max", minmax(m, false)}});
  }
  static std::vector<float> minmax(
      const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& m, bool min) {
    if (m.rows() == 0) return {0, 0, 0};
    std::vector<float> r(3);
    for (int k = 0; k < 3; ++k)
      r[static_cast<std::size_t>(k)] = min ? m.col(k).minCoeff() : m.col(k).maxCoeff();
    return r;
  }

  std::string glb() {
    while (bin.size() % 4) bin.push_back('\0');
    doc["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
    std::string json = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    while (json.size() % 4) json.push_back(' ');
    std::string out;
    auto u32 = [&](std::uint32_t x) { out.append(reinterpret_cast<const char*>(&x), 4); };
    out.append("glTF", 4);
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    u32(static_cast<std::uint32_t>(json.size()));
    out.append("JSON", 4);
    out += json;
    u32(static_cast<std::uint32_t>(bin.size()));
    out.append("BIN\0", 4);
    out += bin;
    return out;
  }
};
using GltfBuilder = BasicGltfBuilder<>;

}  // namespace detail

/// The rig (and optionally an animation of it) as .glb bytes: one primitive per material that
/// has triangles, in the order of rig.materials, each with the vertices its triangles use (a
/// vertex of two materials is written in each) and the same morph targets (all zero, stored once
/// with no data, where a shape moves none of its vertices); the normals are those of the whole
/// mesh, so a seam between two materials is lit as one surface. Every material is double-sided.
/// Vertex offsets no larger than `drop_below` in every coordinate are stored as zero (so sparse
/// targets stay sparse); so are normal offsets (of unit vectors) no larger than
/// `normal_drop_below` (0.02: about a degree).
COART_FUNCTION std::string rig_to_glb(const Rig& rig, const WeightAnimation* animation = nullptr,
                                      float drop_below = 0, float normal_drop_below = 0.02f);

/// A parsed .glb: its JSON and binary chunk.
struct Glb {
  nlohmann::json doc;
  std::string bin;
  std::string source;  ///< for messages
  /// The morph target names of mesh 0 (mesh.extras.targetNames), in target order. A field of
  /// another type is a ParseError naming its JSON pointer.
  std::vector<std::string> target_names() const {
    const detail::JsonAt j(doc, source);
    if (!j.has("meshes") || j["meshes"].size() == 0 || !j["meshes"][0].has("extras") ||
        !j["meshes"][0]["extras"].has("targetNames"))
      return {};
    const auto names = j["meshes"][0]["extras"]["targetNames"];
    std::vector<std::string> out;
    for (std::size_t i = 0; i < names.size(); ++i) out.push_back(names[i].string());
    return out;
  }
};

COART_FUNCTION Glb parse_glb(std::string_view bytes, const std::string& source);

namespace detail {
/// What the Khronos glTF validator checks of the references a rig's JSON makes, refused as the
/// validator would report it, naming the JSON pointer: every index into buffers, bufferViews,
/// accessors, meshes, nodes, scenes and an animation's samplers in range; every bufferView inside
/// its buffer, and the buffer of the BIN chunk no longer than the chunk; every accessor of a known
/// componentType and type with a count >= 1 inside its bufferView; every morph target as long as
/// its POSITION; every vertex index of a primitive (in the BIN chunk) below its POSITION count.
/// An animated copy of a rig that passes is as valid as the rig.
COART_FUNCTION void check_gltf_references(const Glb& g);
}  // namespace detail

/// A rig animated: the .glb bytes and what drove which target.
struct AnimatedRig {
  std::string glb;
  TargetPlan plan;
};

/// A rig .glb with the animation `a` of its morph weights added under `a.name` (replacing an
/// animation of that name; the rig's other animations are kept). Every mesh with morph targets
/// is animated, its targets matched to the curves `a.names` as plan_targets() does (curves from
/// `a.secondary_from` on are secondary: viseme curves), or through `map`. A rig none of whose
/// targets any curve drives is a ParseError naming the rig and its targets: never an animation
/// of zeros.
COART_FUNCTION AnimatedRig animate_rig(std::string_view rig_glb, const std::string& source,
                                       const WeightAnimation& a, const TargetMap* map = nullptr);

/// animate_rig() without a map, its bytes only.
COART_FUNCTION std::string add_weight_animation(std::string_view rig_glb, const std::string& source,
                                                const WeightAnimation& a);

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/gltf.cpp>
#endif
