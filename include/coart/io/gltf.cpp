// The bodies of coart/io/gltf.hpp (core/precompiled.hpp).
#include <coart/io/gltf.hpp>

#include <Eigen/Geometry>  // cross() for the normals

namespace coart {

COART_FUNCTION_BODY
std::size_t keep_triangles(Rig& rig, const std::vector<Eigen::Index>& tris) {
  const auto nv = rig.neutral.rows();
  const bool materials = !rig.materials.empty();
  if (materials && rig.triangle_materials.size() != static_cast<std::size_t>(rig.triangles.rows()))
    throw DimensionError("rig: " + std::to_string(rig.triangle_materials.size()) +
                         " triangle materials for " + std::to_string(rig.triangles.rows()) +
                         " triangles");
  std::vector<int> index(static_cast<std::size_t>(nv), -1);  // only vertices a triangle uses
  std::vector<char> has(rig.materials.size(), 0);
  for (auto f : tris) {
    if (materials) has.at(static_cast<std::size_t>(rig.triangle_materials[f])) = 1;
    for (int k = 0; k < 3; ++k) index[static_cast<std::size_t>(rig.triangles(f, k))] = 0;
  }
  std::vector<Eigen::Index> used;
  for (Eigen::Index v = 0; v < nv; ++v)
    if (index[static_cast<std::size_t>(v)] == 0)
      index[static_cast<std::size_t>(v)] = static_cast<int>(used.size()), used.push_back(v);
  auto take = [&](const Eigen::Matrix<float, Eigen::Dynamic, 3>& m) {
    Eigen::Matrix<float, Eigen::Dynamic, 3> out(static_cast<Eigen::Index>(used.size()), 3);
    for (std::size_t i = 0; i < used.size(); ++i)
      out.row(static_cast<Eigen::Index>(i)) = m.row(used[i]);
    return out;
  };
  std::vector<int> material_index(rig.materials.size(), -1);
  std::vector<RigMaterial> kept;
  for (std::size_t m = 0; m < rig.materials.size(); ++m)
    if (has[m]) material_index[m] = static_cast<int>(kept.size()), kept.push_back(rig.materials[m]);
  Eigen::Matrix<int, Eigen::Dynamic, 3> t(static_cast<Eigen::Index>(tris.size()), 3);
  std::vector<int> tm;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      t(static_cast<Eigen::Index>(i), k) =
          index[static_cast<std::size_t>(rig.triangles(tris[i], k))];
    if (materials)
      tm.push_back(material_index[static_cast<std::size_t>(rig.triangle_materials[tris[i]])]);
  }
  for (auto& s : rig.shapes) s = take(s);
  rig.neutral = take(rig.neutral);
  rig.triangles = t;
  rig.materials = std::move(kept);
  rig.triangle_materials = std::move(tm);
  return used.size();
}

COART_FUNCTION_BODY
std::size_t crop_to_moving(Rig& rig, float threshold) {
  if (!std::isfinite(threshold) || threshold < 0)
    throw OptionError("crop threshold " + detail::format_number(threshold) +
                      ": expected a finite distance >= 0");
  const auto nv = rig.neutral.rows();
  const std::vector<Eigen::Index> part = detail::triangle_part_roots(rig);
  auto root = [&](Eigen::Index v) { return part[static_cast<std::size_t>(v)]; };
  std::vector<char> moves(static_cast<std::size_t>(nv), 0);  // by root
  for (const auto& s : rig.shapes)
    for (Eigen::Index v = 0; v < nv; ++v)
      if ((s.row(v) - rig.neutral.row(v)).cwiseAbs().maxCoeff() > threshold)
        moves[static_cast<std::size_t>(root(v))] = 1;
  // the box of the moving parts; a still part inside it is kept
  Eigen::RowVector3f lo = Eigen::RowVector3f::Constant(INFINITY), hi = -lo;
  for (Eigen::Index v = 0; v < nv; ++v)
    if (moves[static_cast<std::size_t>(root(v))])
      lo = lo.cwiseMin(rig.neutral.row(v)), hi = hi.cwiseMax(rig.neutral.row(v));
  std::vector<char> inside(static_cast<std::size_t>(nv), 1);  // by root
  for (Eigen::Index v = 0; v < nv; ++v)
    if ((rig.neutral.row(v).array() < lo.array()).any() ||
        (rig.neutral.row(v).array() > hi.array()).any())
      inside[static_cast<std::size_t>(root(v))] = 0;
  std::vector<Eigen::Index> tris;
  for (Eigen::Index f = 0; f < rig.triangles.rows(); ++f) {
    const auto r = static_cast<std::size_t>(root(rig.triangles(f, 0)));
    if (moves[r] || inside[r]) tris.push_back(f);
  }
  return keep_triangles(rig, tris);
}
namespace detail {

/// Area-weighted unit vertex normals of `positions` (#V by 3) over the rig's triangles; (0, 0, 1)
/// where undefined.
inline Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> vertex_normals(
    const Rig& rig, const Eigen::Matrix<float, Eigen::Dynamic, 3>& positions) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> n =
      Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(positions.rows(), 3);
  for (Eigen::Index f = 0; f < rig.triangles.rows(); ++f) {
    const Eigen::Vector3d a = positions.row(rig.triangles(f, 0)).cast<double>().transpose(),
                          b = positions.row(rig.triangles(f, 1)).cast<double>().transpose(),
                          c = positions.row(rig.triangles(f, 2)).cast<double>().transpose();
    const Eigen::RowVector3d fn = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) n.row(rig.triangles(f, k)) += fn;
  }
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> out(n.rows(), 3);
  for (Eigen::Index v = 0; v < n.rows(); ++v) {
    const double len = n.row(v).norm();
    out.row(v) = len > 1e-20 ? (n.row(v) / len).cast<float>() : Eigen::RowVector3f(0, 0, 1);
  }
  return out;
}

/// Append the animation `a` of the plan's targets (frames by curves) as one glTF animation: one
/// sampler per mesh, one channel per node that shows it.
COART_FUNCTION
void add_animation(GltfBuilder& b, const WeightAnimation& a, const TargetPlan& plan) {
  const auto frames = static_cast<Eigen::Index>(a.times.size());
  if (frames < 1) throw OptionError("glTF animation: no frames");
  if (a.weights.rows() != frames || a.weights.cols() != static_cast<Eigen::Index>(a.names.size()))
    throw DimensionError("glTF animation: weights are not #frames by #names");
  for (std::size_t i = 1; i < a.times.size(); ++i)
    if (!(a.times[i] > a.times[i - 1]))
      throw OptionError("glTF animation: times must increase (frame " + std::to_string(i) + ")");
  const int in_view = b.view(a.times.data(), a.times.size() * 4);
  const int input = b.accessor({{"bufferView", in_view},
                                {"componentType", 5126},
                                {"count", frames},
                                {"type", "SCALAR"},
                                {"min", {a.times.front()}},
                                {"max", {a.times.back()}}});
  nlohmann::json samplers = nlohmann::json::array(), channels = nlohmann::json::array();
  for (const auto& mt : plan.meshes) {
    if (mt.nodes.empty()) continue;
    // for each frame, one weight per target (0 where nothing drives it)
    const std::size_t n = mt.targets.size();
    std::vector<float> out(static_cast<std::size_t>(frames) * n, 0.0f);
    for (std::size_t t = 0; t < n; ++t)
      if (mt.drive[t])
        for (const auto& [c, w] : mt.drive[t]->terms)
          for (Eigen::Index f = 0; f < frames; ++f)
            out[static_cast<std::size_t>(f) * n + t] +=
                static_cast<float>(w) * a.weights(f, static_cast<Eigen::Index>(c));
    const int out_view = b.view(out.data(), out.size() * 4);
    const int output = b.accessor({{"bufferView", out_view},
                                   {"componentType", 5126},
                                   {"count", out.size()},
                                   {"type", "SCALAR"}});
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    for (int node : mt.nodes)
      channels.push_back(
          {{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", "weights"}}}});
  }
  if (!b.doc.contains("animations")) b.doc["animations"] = nlohmann::json::array();
  auto& anims = b.doc["animations"];
  for (std::size_t i = anims.size(); i-- > 0;)  // one of the same name is replaced
    if (anims[i].is_object() && anims[i].contains("name") && anims[i]["name"] == a.name)
      anims.erase(i);
  nlohmann::json anim = {{"name", a.name}, {"samplers", samplers}, {"channels", channels}};
  if (!a.phones.empty()) {
    nlohmann::json phones = nlohmann::json::array();
    for (const auto& p : a.phones) phones.push_back({p.start, p.end, p.label});
    anim["extras"] = {{"phones", std::move(phones)}};
  }
  anims.push_back(std::move(anim));
}
}  // namespace detail

namespace detail {
using GlbRows = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// The checks of rig_to_glb(): a mesh, shapes of its size, triangles in range, finite numbers,
/// drop thresholds >= 0, one material in range per triangle, material numbers in [0, 1].
COART_FUNCTION
void check_glb_rig(const Rig& rig, float drop_below, float normal_drop_below) {
  const auto nv = rig.neutral.rows();
  const auto nf = rig.triangles.rows();
  if (nv == 0 || nf == 0) throw DimensionError("glTF rig: empty mesh");
  if (rig.names.size() != rig.shapes.size())
    throw DimensionError("glTF rig: names and shapes differ in number");
  if (rig.triangles.minCoeff() < 0 || rig.triangles.maxCoeff() >= nv)
    throw DimensionError("glTF rig: a triangle refers to a vertex out of range");
  if (!rig.neutral.allFinite())
    throw NumericError("glTF rig: a neutral vertex is not a finite number");
  for (std::size_t s = 0; s < rig.shapes.size(); ++s) {
    if (rig.shapes[s].rows() != nv)
      throw DimensionError("glTF rig: shape '" + rig.names[s] + "' has another vertex count");
    if (!rig.shapes[s].allFinite())
      throw NumericError("glTF rig: shape '" + rig.names[s] + "' has a vertex that is not finite");
  }
  if (!std::isfinite(drop_below) || drop_below < 0 || !std::isfinite(normal_drop_below) ||
      normal_drop_below < 0)
    throw OptionError("glTF rig: the drop threshold must be a finite number >= 0");
  const std::size_t nm = rig.materials.size();
  if (nm > 0 && rig.triangle_materials.size() != static_cast<std::size_t>(nf))
    throw DimensionError("glTF rig: " + std::to_string(rig.triangle_materials.size()) +
                         " triangle materials for " + std::to_string(nf) + " triangles");
  for (std::size_t f = 0; f < rig.triangle_materials.size() && nm > 0; ++f)
    if (rig.triangle_materials[f] < 0 || static_cast<std::size_t>(rig.triangle_materials[f]) >= nm)
      throw DimensionError("glTF rig: triangle " + std::to_string(f) + " has material " +
                           std::to_string(rig.triangle_materials[f]) + " of " + std::to_string(nm));
  for (const auto& m : rig.materials) {
    const bool colour = std::all_of(m.color.begin(), m.color.end(),
                                    [](float c) { return std::isfinite(c) && c >= 0 && c <= 1; });
    if (!colour || !std::isfinite(m.roughness) || m.roughness < 0 || m.roughness > 1)
      throw NumericError("glTF rig: material '" + m.name +
                         "': colour, alpha and roughness must be numbers in [0, 1]");
  }
}

/// Each shape's turn of the neutral's `normals`, averaged once over each vertex's neighbours
/// (rig_to_glb()).
COART_FUNCTION
std::vector<GlbRows> smoothed_normal_turns(const Rig& rig, const GlbRows& normals) {
  using RowMesh = GlbRows;
  const auto nv = rig.neutral.rows();
  const auto nf = rig.triangles.rows();
  std::vector<std::pair<int, int>> edges;
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = rig.triangles(f, k), c = rig.triangles(f, (k + 1) % 3);
      if (a != c) edges.emplace_back(a, c), edges.emplace_back(c, a);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::size_t> first(static_cast<std::size_t>(nv) + 1, 0);
  for (const auto& e : edges) ++first[static_cast<std::size_t>(e.first) + 1];
  for (std::size_t v = 0; v < static_cast<std::size_t>(nv); ++v) first[v + 1] += first[v];
  std::vector<RowMesh> turns;
  for (const auto& shape : rig.shapes) {
    const RowMesh turned = detail::vertex_normals(rig, shape) - normals;
    RowMesh smooth(nv, 3);
    for (Eigen::Index v = 0; v < nv; ++v) {
      Eigen::RowVector3f sum = turned.row(v);
      const auto from = first[static_cast<std::size_t>(v)],
                 to = first[static_cast<std::size_t>(v) + 1];
      for (auto e = from; e < to; ++e) sum += turned.row(edges[e].second);
      smooth.row(v) = sum / static_cast<float>(to - from + 1);
    }
    turns.push_back(std::move(smooth));
  }
  return turns;
}

/// One morph target attribute of a primitive of `n` vertices (POSITION or NORMAL offsets, n by
/// 3): offsets no larger than `drop` in every coordinate are stored as zero, and sparse when that
/// is smaller; `zero` is the accessor of a shape that moves none of the vertices (-1: none yet).
COART_FUNCTION
int morph_offsets(GltfBuilder& b, int& zero, Eigen::Index n, bool small, GlbRows delta, float drop,
                  bool bounds) {
  using RowMesh = GlbRows;
  std::vector<std::uint32_t> moved;
  for (Eigen::Index v = 0; v < n; ++v) {
    if (delta.row(v).cwiseAbs().maxCoeff() > drop)
      moved.push_back(static_cast<std::uint32_t>(v));
    else
      delta.row(v).setZero();
  }
  if (moved.empty()) {
    if (zero < 0)
      zero = b.accessor({{"componentType", 5126},
                         {"count", n},
                         {"type", "VEC3"},
                         {"min", {0, 0, 0}},
                         {"max", {0, 0, 0}}});
    return zero;
  }
  const std::size_t index_bytes = small ? 2 : 4;
  const bool sparse = moved.size() * (12 + index_bytes) < static_cast<std::size_t>(n) * 12;
  if (!sparse) {
    if (bounds) return b.vec3(delta, 34962);
    return b.accessor(
        {{"bufferView", b.view(delta.data(), static_cast<std::size_t>(delta.size()) * 4, 34962)},
         {"componentType", 5126},
         {"count", n},
         {"type", "VEC3"}});
  }
  RowMesh values(static_cast<Eigen::Index>(moved.size()), 3);
  for (std::size_t i = 0; i < moved.size(); ++i)
    values.row(static_cast<Eigen::Index>(i)) = delta.row(moved[i]);
  std::vector<std::uint16_t> m16(moved.begin(), moved.end());
  const int iv =
      small ? b.view(m16.data(), m16.size() * 2) : b.view(moved.data(), moved.size() * 4);
  const int vv = b.view(values.data(), static_cast<std::size_t>(values.size()) * 4);
  nlohmann::json acc = {{"componentType", 5126},
                        {"count", n},
                        {"type", "VEC3"},
                        {"sparse",
                         {{"count", moved.size()},
                          {"indices", {{"bufferView", iv}, {"componentType", small ? 5123 : 5125}}},
                          {"values", {{"bufferView", vv}}}}}};
  if (bounds) {  // the zeros of the unmoved vertices count toward min/max
    auto mn = detail::GltfBuilder::minmax(values, true),
         mx = detail::GltfBuilder::minmax(values, false);
    if (moved.size() < static_cast<std::size_t>(n))
      for (auto& x : mn) x = std::min(x, 0.0f);
    if (moved.size() < static_cast<std::size_t>(n))
      for (auto& x : mx) x = std::max(x, 0.0f);
    acc["min"] = mn;
    acc["max"] = mx;
  }
  return b.accessor(std::move(acc));
}

/// The triangles of one material in rig_to_glb(), and their vertices.
struct GlbPart {
  int material = -1;
  std::vector<Eigen::Index> tris, vertices;
};

/// The primitive of `part` (its vertices, normals, indices and morph targets) added to
/// `primitives`, and its material to `materials`.
COART_FUNCTION
void add_glb_primitive(GltfBuilder& b, const Rig& rig, const GlbRows& normals,
                       const std::vector<GlbRows>& turns, GlbPart& part, float drop_below,
                       float normal_drop_below, nlohmann::json& primitives,
                       nlohmann::json& materials) {
  using RowMesh = GlbRows;
  const auto nv = rig.neutral.rows();
  const std::size_t nm = rig.materials.size();
  std::vector<int> local(static_cast<std::size_t>(nv), -1);
  if (nm == 0) {  // every vertex, as the rig has them
    for (Eigen::Index v = 0; v < nv; ++v) local[static_cast<std::size_t>(v)] = 0;
  } else {
    for (auto f : part.tris)
      for (int k = 0; k < 3; ++k) local[static_cast<std::size_t>(rig.triangles(f, k))] = 0;
  }
  for (Eigen::Index v = 0; v < nv; ++v)
    if (local[static_cast<std::size_t>(v)] == 0)
      local[static_cast<std::size_t>(v)] = static_cast<int>(part.vertices.size()),
      part.vertices.push_back(v);
  const auto n = static_cast<Eigen::Index>(part.vertices.size());
  auto rows = [&](const auto& m) {
    RowMesh out(n, 3);
    for (Eigen::Index i = 0; i < n; ++i)
      out.row(i) = m.row(part.vertices[static_cast<std::size_t>(i)]);
    return out;
  };
  const int position = b.vec3(rows(rig.neutral), 34962);
  const RowMesh part_normals = rows(normals);
  const int normal =
      b.accessor({{"bufferView", b.view(part_normals.data(),
                                        static_cast<std::size_t>(part_normals.size()) * 4, 34962)},
                  {"componentType", 5126},
                  {"count", n},
                  {"type", "VEC3"}});
  const bool small = n <= 65535;
  std::vector<std::uint16_t> i16;
  std::vector<std::uint32_t> i32;
  for (auto f : part.tris)
    for (int k = 0; k < 3; ++k) {
      const int v = local[static_cast<std::size_t>(rig.triangles(f, k))];
      small ? i16.push_back(static_cast<std::uint16_t>(v))
            : i32.push_back(static_cast<std::uint32_t>(v));
    }
  const int index_view =
      small ? b.view(i16.data(), i16.size() * 2, 34963) : b.view(i32.data(), i32.size() * 4, 34963);
  const int indices = b.accessor({{"bufferView", index_view},
                                  {"componentType", small ? 5123 : 5125},
                                  {"count", part.tris.size() * 3},
                                  {"type", "SCALAR"}});
  int zero = -1;  // the offsets of a shape that moves none of the part's vertices: no data
  auto offsets = [&](RowMesh delta, float drop, bool bounds) {
    return morph_offsets(b, zero, n, small, std::move(delta), drop, bounds);
  };
  nlohmann::json targets = nlohmann::json::array();
  for (std::size_t s = 0; s < rig.shapes.size(); ++s) {
    const int position_offsets = offsets(rows(rig.shapes[s] - rig.neutral), drop_below, true);
    targets.push_back({{"POSITION", position_offsets},
                       {"NORMAL", offsets(rows(turns[s]), normal_drop_below, false)}});
  }
  nlohmann::json prim = {{"attributes", {{"POSITION", position}, {"NORMAL", normal}}},
                         {"indices", indices},
                         {"mode", 4}};
  if (part.material >= 0) {
    const auto& m = rig.materials[static_cast<std::size_t>(part.material)];
    nlohmann::json mat = {
        {"name", m.name},
        {"pbrMetallicRoughness",
         {{"baseColorFactor", m.color}, {"metallicFactor", 0}, {"roughnessFactor", m.roughness}}},
        {"doubleSided", true}};
    if (m.blend) mat["alphaMode"] = "BLEND";
    prim["material"] = materials.size();
    materials.push_back(std::move(mat));
  }
  if (!rig.shapes.empty()) prim["targets"] = std::move(targets);
  primitives.push_back(std::move(prim));
}
}  // namespace detail

COART_FUNCTION_BODY
std::string rig_to_glb(const Rig& rig, const WeightAnimation* animation, float drop_below,
                       float normal_drop_below) {
  using RowMesh = detail::GlbRows;
  detail::check_glb_rig(rig, drop_below, normal_drop_below);
  const auto nf = rig.triangles.rows();
  const std::size_t nm = rig.materials.size();
  detail::GltfBuilder b;
  b.doc = {{"asset", {{"version", "2.0"}, {"generator", "coart"}}},
           {"scene", 0},
           {"scenes", {{{"nodes", {0}}}}},
           {"nodes", {{{"mesh", 0}, {"name", "face"}}}},
           {"bufferViews", nlohmann::json::array()},
           {"accessors", nlohmann::json::array()}};
  // the normals of the whole mesh: of the neutral, and each shape's turn of them averaged once
  // over each vertex's neighbours, so that the tiny folded triangles of a mouth corner, which two
  // shapes fold two ways, shade as one crease
  const RowMesh normals = detail::vertex_normals(rig, rig.neutral);
  const std::vector<RowMesh> turns = detail::smoothed_normal_turns(rig, normals);
  // the primitives: one per material with triangles (one for all when the rig has none)
  std::vector<detail::GlbPart> parts(std::max<std::size_t>(nm, 1));
  for (std::size_t m = 0; m < nm; ++m) parts[m].material = static_cast<int>(m);
  for (Eigen::Index f = 0; f < nf; ++f)
    parts[nm ? static_cast<std::size_t>(rig.triangle_materials[static_cast<std::size_t>(f)]) : 0]
        .tris.push_back(f);
  nlohmann::json primitives = nlohmann::json::array(), materials = nlohmann::json::array();
  for (auto& part : parts)
    if (!part.tris.empty())
      detail::add_glb_primitive(b, rig, normals, turns, part, drop_below, normal_drop_below,
                                primitives, materials);
  nlohmann::json mesh = {{"name", "face"}, {"primitives", std::move(primitives)}};
  if (!rig.shapes.empty()) {
    mesh["weights"] = std::vector<float>(rig.shapes.size(), 0.0f);
    mesh["extras"] = {{"targetNames", rig.names}};
  }
  b.doc["meshes"] = nlohmann::json::array({mesh});  // not `= {mesh}`: clang reads that as a copy
  if (!materials.empty()) b.doc["materials"] = std::move(materials);
  if (animation) {
    if (rig.shapes.empty()) throw OptionError("glTF rig: an animation needs morph targets");
    detail::add_animation(b, *animation, plan_targets(b.doc, "glTF rig", animation->names));
  }
  return b.glb();
}

COART_FUNCTION_BODY
Glb parse_glb(std::string_view bytes, const std::string& source) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t x;
    std::memcpy(&x, bytes.data() + at, 4);
    return x;
  };
  if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF")
    throw ParseError(Location::at_byte(source, 0), "not a glTF binary (.glb) file");
  if (u32(4) != 2)
    throw ParseError(Location::at_byte(source, 4),
                     "glTF version " + std::to_string(u32(4)) + "; coart reads 2");
  if (u32(8) != bytes.size())
    throw ParseError(Location::at_byte(source, 8), "the header says " + std::to_string(u32(8)) +
                                                       " bytes, the file has " +
                                                       std::to_string(bytes.size()));
  const std::size_t json_len = u32(12);
  if (bytes.substr(16, 4) != "JSON" || 20 + json_len > bytes.size())
    throw ParseError(Location::at_byte(source, 12),
                     "the first chunk is not a JSON chunk that fits");
  Glb g;
  g.source = source;
  g.doc = detail::parse_json(bytes.substr(20, json_len), source, 20);
  if (!g.doc.is_object())
    throw ParseError(Location::at_byte(source, 20), "the JSON is not an object");
  const std::size_t at = 20 + json_len;
  bool embedded = false;  // a buffer without a uri is the BIN chunk
  if (g.doc.contains("buffers") && g.doc["buffers"].is_array())
    for (const auto& b : g.doc["buffers"]) embedded = embedded || !b.contains("uri");
  if (at + 8 > bytes.size() && embedded)
    throw ParseError(Location::at_byte(source, at),
                     "the JSON names buffers but the file has no BIN chunk");
  if (at + 8 <= bytes.size()) {
    const std::size_t bin_len = u32(at);
    if (bytes.substr(at + 4, 4) != std::string_view("BIN\0", 4) || at + 8 + bin_len > bytes.size())
      throw ParseError(Location::at_byte(source, at),
                       "the second chunk is not a BIN chunk that fits");
    g.bin = std::string(bytes.substr(at + 8, bin_len));
  }
  return g;
}
namespace detail {

/// The references of a glTF document `j` (check_gltf_references()).
struct GltfRefs {
  const JsonAt& j;
  /// The length of the array `key` (0: none).
  std::size_t count(const char* key) const { return j.has(key) ? j[key].size() : 0; }
  /// The index `v` into the array `key`, refused when out of range.
  std::size_t ref(const JsonAt& v, const char* key) const {
    const std::size_t i = v.index(), n = count(key);
    if (i >= n)
      v.fail(std::to_string(i) + " is out of range: the rig has " + std::to_string(n) + " " + key);
    return i;
  }
  /// The whole number `o[key]`, else `otherwise`.
  static std::size_t whole(const JsonAt& o, const char* key, std::size_t otherwise) {
    return o.has(key) ? o[key].index() : otherwise;
  }
};

/// The bytes of a glTF component type (0: none).
inline std::size_t gltf_component_bytes(std::size_t type) {
  return type == 5120 || type == 5121   ? 1
         : type == 5122 || type == 5123 ? 2
         : type == 5125 || type == 5126 ? 4
                                        : 0;
}

/// The components of a glTF accessor type (0: none).
inline std::size_t gltf_components(const std::string& type) {
  for (const auto& [name, n] : {std::pair<const char*, std::size_t>{"SCALAR", 1},
                                {"VEC2", 2},
                                {"VEC3", 3},
                                {"VEC4", 4},
                                {"MAT2", 4},
                                {"MAT3", 9},
                                {"MAT4", 16}})
    if (type == name) return n;
  return 0;
}

/// The buffers (the first, without a uri, is the BIN chunk of `g`) and the bufferViews inside
/// them: the length of each bufferView.
COART_FUNCTION
std::vector<std::size_t> check_gltf_views(const GltfRefs& refs, const Glb& g) {
  const JsonAt& j = refs.j;
  // buffers (the first, without a uri, is the BIN chunk) and bufferViews inside them
  std::vector<std::size_t> buffer_len;
  for (std::size_t b = 0; b < refs.count("buffers"); ++b) {
    const auto buf = j["buffers"][b];
    const std::size_t len = buf["byteLength"].index();
    if (len == 0) buf["byteLength"].fail("0: a buffer holds at least 1 byte");
    if (!buf.has("uri") && len > g.bin.size())
      buf["byteLength"].fail(std::to_string(len) + " bytes, the BIN chunk has " +
                             std::to_string(g.bin.size()));
    buffer_len.push_back(len);
  }
  std::vector<std::size_t> view_len;
  for (std::size_t v = 0; v < refs.count("bufferViews"); ++v) {
    const auto view = j["bufferViews"][v];
    const std::size_t b = refs.ref(view["buffer"], "buffers");
    const std::size_t offset = GltfRefs::whole(view, "byteOffset", 0),
                      len = view["byteLength"].index();
    if (len == 0) view["byteLength"].fail("0: a bufferView holds at least 1 byte");
    if (offset > buffer_len[b] || len > buffer_len[b] - offset)
      view.fail("bytes " + std::to_string(offset) + " + " + std::to_string(len) +
                " exceed buffer " + std::to_string(b) + "'s " + std::to_string(buffer_len[b]));
    if (view.has("byteStride")) {
      const std::size_t stride = view["byteStride"].index();
      if (stride < 4 || stride > 252 || stride % 4)
        view["byteStride"].fail(std::to_string(stride) + ": a stride is 4 to 252, a multiple of 4");
    }
    view_len.push_back(len);
  }
  return view_len;
}

/// The accessors inside their bufferViews (`view_len`): the count of each.
COART_FUNCTION
std::vector<std::size_t> check_gltf_accessors(const GltfRefs& refs,
                                              const std::vector<std::size_t>& view_len) {
  const JsonAt& j = refs.j;
  std::vector<std::size_t> accessor_count;
  for (std::size_t a = 0; a < refs.count("accessors"); ++a) {
    const auto acc = j["accessors"][a];
    const std::size_t bytes = gltf_component_bytes(acc["componentType"].index());
    if (bytes == 0)
      acc["componentType"].fail(std::to_string(acc["componentType"].index()) +
                                " is not a glTF component type");
    const std::size_t comps = gltf_components(acc["type"].string());
    if (comps == 0) acc["type"].fail("'" + acc["type"].string() + "' is not a glTF accessor type");
    const std::size_t n = acc["count"].index();
    if (n == 0) acc["count"].fail("0: an accessor has at least 1 element");
    if (acc.has("bufferView")) {
      const std::size_t v = refs.ref(acc["bufferView"], "bufferViews");
      const auto view = j["bufferViews"][v];
      const std::size_t elem = bytes * comps, offset = GltfRefs::whole(acc, "byteOffset", 0),
                        stride = GltfRefs::whole(view, "byteStride", elem);
      if (n > view_len[v] / std::max<std::size_t>(stride, 1) + 1 ||
          offset + stride * (n - 1) + elem > view_len[v])
        acc.fail(std::to_string(n) + " elements of " + std::to_string(elem) + " bytes from byte " +
                 std::to_string(offset) + " exceed bufferView " + std::to_string(v) + "'s " +
                 std::to_string(view_len[v]));
    }
    if (acc.has("sparse")) {
      refs.ref(acc["sparse"]["indices"]["bufferView"], "bufferViews");
      refs.ref(acc["sparse"]["values"]["bufferView"], "bufferViews");
    }
    accessor_count.push_back(n);
  }
  return accessor_count;
}

/// The meshes' attributes, targets and indices (into the BIN chunk of `g`), with the count of
/// each accessor.
COART_FUNCTION
void check_gltf_meshes(const GltfRefs& refs, const Glb& g,
                       const std::vector<std::size_t>& accessor_count) {
  const JsonAt& j = refs.j;
  // meshes: attributes, targets and indices
  for (std::size_t m = 0; m < refs.count("meshes"); ++m) {
    const auto mesh = j["meshes"][m];
    if (!mesh.has("primitives")) continue;
    for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
      const auto prim = mesh["primitives"][p];
      std::size_t vertices = 0;
      prim["attributes"].for_each_member([&](const std::string& name, const JsonAt& a) {
        const std::size_t i = refs.ref(a, "accessors");
        if (name == "POSITION") vertices = accessor_count[i];
      });
      if (prim.has("targets"))
        for (std::size_t t = 0; t < prim["targets"].size(); ++t)
          prim["targets"][t].for_each_member([&](const std::string&, const JsonAt& a) {
            const std::size_t i = refs.ref(a, "accessors");
            if (vertices > 0 && accessor_count[i] != vertices)
              a.fail("accessor " + std::to_string(i) + " has " + std::to_string(accessor_count[i]) +
                     " elements, POSITION has " + std::to_string(vertices));
          });
      if (!prim.has("indices")) continue;
      const std::size_t i = refs.ref(prim["indices"], "accessors");
      const auto acc = j["accessors"][i];
      const std::size_t type = acc["componentType"].index(), bytes = gltf_component_bytes(type);
      if (!acc.has("bufferView") || acc.has("sparse") || vertices == 0 || type == 5126) continue;
      const auto view = j["bufferViews"][acc["bufferView"].index()];
      const std::size_t b = view["buffer"].index();
      if (j["buffers"][b].has("uri")) continue;  // an external file: not at hand
      const std::size_t stride = GltfRefs::whole(view, "byteStride", bytes),
                        at = GltfRefs::whole(view, "byteOffset", 0) +
                             GltfRefs::whole(acc, "byteOffset", 0);
      for (std::size_t k = 0; k < accessor_count[i]; ++k) {
        std::uint32_t v = 0;
        std::memcpy(&v, g.bin.data() + at + k * stride, bytes);  // little-endian, as glTF
        if (v >= vertices)
          prim["indices"].fail("index " + std::to_string(k) + " of accessor " + std::to_string(i) +
                               " is " + std::to_string(v) + ", the POSITION has " +
                               std::to_string(vertices) + " vertices");
      }
    }
  }
}

/// The nodes, scenes and animations.
COART_FUNCTION
void check_gltf_nodes(const GltfRefs& refs) {
  const JsonAt& j = refs.j;
  // nodes, scenes, animations
  for (std::size_t n = 0; n < refs.count("nodes"); ++n) {
    const auto node = j["nodes"][n];
    if (node.has("mesh")) refs.ref(node["mesh"], "meshes");
    if (node.has("children"))
      for (std::size_t c = 0; c < node["children"].size(); ++c)
        refs.ref(node["children"][c], "nodes");
  }
  for (std::size_t s = 0; s < refs.count("scenes"); ++s)
    if (j["scenes"][s].has("nodes"))
      for (std::size_t k = 0; k < j["scenes"][s]["nodes"].size(); ++k)
        refs.ref(j["scenes"][s]["nodes"][k], "nodes");
  if (j.has("scene")) refs.ref(j["scene"], "scenes");
  for (std::size_t a = 0; a < refs.count("animations"); ++a) {
    const auto anim = j["animations"][a];
    const std::size_t samplers = anim["samplers"].size();
    for (std::size_t k = 0; k < samplers; ++k) {
      refs.ref(anim["samplers"][k]["input"], "accessors");
      refs.ref(anim["samplers"][k]["output"], "accessors");
    }
    for (std::size_t c = 0; c < anim["channels"].size(); ++c) {
      const auto ch = anim["channels"][c];
      if (ch["sampler"].index() >= samplers)
        ch["sampler"].fail(std::to_string(ch["sampler"].index()) +
                           " is out of range: the animation has " + std::to_string(samplers) +
                           " samplers");
      if (ch["target"].has("node")) refs.ref(ch["target"]["node"], "nodes");
    }
  }
}

COART_FUNCTION_BODY
void check_gltf_references(const Glb& g) {
  const JsonAt j(g.doc, g.source);
  const GltfRefs refs{j};
  const std::vector<std::size_t> view_len = check_gltf_views(refs, g);
  const std::vector<std::size_t> accessor_count = check_gltf_accessors(refs, view_len);
  check_gltf_meshes(refs, g, accessor_count);
  check_gltf_nodes(refs);
}
}  // namespace detail

COART_FUNCTION_BODY
AnimatedRig animate_rig(std::string_view rig_glb, const std::string& source,
                        const WeightAnimation& a, const TargetMap* map) {
  Glb g = parse_glb(rig_glb, source);
  detail::check_gltf_references(g);
  AnimatedRig r;
  r.plan = plan_targets(g.doc, source, a.names, a.secondary_from, map);
  if (r.plan.meshes.empty())
    throw ParseError(Location{source}, "the rig has no mesh with morph targets");
  bool shown = false;
  for (const auto& mt : r.plan.meshes) shown = shown || !mt.nodes.empty();
  if (!shown) throw ParseError(Location{source}, "no node carries a mesh with morph targets");
  if (r.plan.matched() == 0) {
    std::vector<std::string> names;
    for (const auto& mt : r.plan.meshes)
      for (std::size_t t = 0; t < mt.targets.size(); ++t)
        names.push_back(mt.targets[t].empty() ? mt.key + "/" + std::to_string(t) : mt.targets[t]);
    std::string list;
    for (std::size_t i = 0; i < names.size() && i < 20; ++i) list += (i ? ", " : "") + names[i];
    if (names.size() > 20) list += ", ...";
    const bool unnamed = std::all_of(names.begin(), names.end(), [](const std::string& n) {
      return n.find('/') != std::string::npos;
    });
    throw ParseError(
        Location{source},
        "no morph target matches a curve of the animation (targets: " + list + ")" +
            (unnamed ? "; the rig names no targets (mesh.extras.targetNames): give a map "
                       "(--target-map) with OBJECT/INDEX keys, as listed"
                     : "; give a map (--target-map) from target names to curves"));
  }
  detail::GltfBuilder b;
  b.doc = std::move(g.doc);
  b.bin = std::move(g.bin);
  if (!b.doc.contains("bufferViews")) b.doc["bufferViews"] = nlohmann::json::array();
  if (!b.doc.contains("accessors")) b.doc["accessors"] = nlohmann::json::array();
  detail::add_animation(b, a, r.plan);
  r.glb = b.glb();
  return r;
}

COART_FUNCTION_BODY
std::string add_weight_animation(std::string_view rig_glb, const std::string& source,
                                 const WeightAnimation& a) {
  return animate_rig(rig_glb, source, a).glb;
}
}  // namespace coart
