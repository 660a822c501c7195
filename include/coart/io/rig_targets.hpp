#pragma once
/// \file rig_targets.hpp
/// Which curve drives which morph target of a glTF rig.
///
/// A rig's morph targets are matched to named curves (the model's channels, and optionally the
/// Oculus viseme weights fitted to them, synth/visemes.hpp):
///  - by name, tolerant of case, separators and side suffixes: `mouthSmile_L`, `MouthSmileLeft`,
///    `mouth_smile_left` and `Head.mouthSmileLeft` all match the curve `mouthSmileLeft`
///    (target_key()); a target `XLeft`/`XRight` with no curve of its own takes curve `X`;
///    viseme targets as Ready Player Me and TalkingHead spell them (`viseme_PP`, `viseme_I`), and
///    as Oculus does (`PP`, `ih`, with or without `viseme_`), match the viseme curves; on a rig
///    with only some of the 15 visemes, a viseme without a target drives the target of its
///    nearest class instead (oculus_viseme_fallbacks, phone/viseme_map.hpp: FF -> PP, ou -> oh,
///    ...), so that every phone still moves the mouth; one with none of its fallbacks is left out
///    (the neutral face);
///  - or through a mapping file (parse_target_map()): a JSON object whose keys are target names
///    (`jawOpen`, in every mesh), `OBJECT/NAME` (one object's target: `Head/jawOpen`) or
///    `OBJECT/INDEX` (0-based, for a rig without `extras.targetNames`: `Head/2`), and whose values
///    are a curve name (`"jawOpen"`, a viseme `"PP"`), a weighted sum of curves
///    (`{"jawOpen": 1.0, "mouthClose": -0.5}`), or null (leave it still). OBJECT is what Blender
///    and three.js show: the name of a glTF node that shows the mesh (Blender's object name; in
///    three.js's spelling too, `Sphere001` for `Sphere.001`), else the mesh's name (Blender's mesh
///    data, `Sphere.001`), else its index in `meshes`; a node's name comes first.
/// Curves come in two groups: primary (the channels) and secondary (the visemes): secondary
/// curves drive targets by name only when no target of the rig matched a primary curve, so a rig
/// with both ARKit and viseme targets is not driven twice. The mapping file is always followed.
///
/// plan_targets() resolves every mesh with morph targets; TargetPlan::report() says what matched.
///
///     const auto plan = coart::plan_targets(glb.doc, "face.glb", curve_names, secondary_from);

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/io/target_key.hpp>
#include <coart/phone/viseme_map.hpp>

#include <nlohmann/json_fwd.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace coart {

/// A user's mapping of targets to curves (see the file comment).
struct TargetMap {
  struct Entry {
    std::string key;                                    ///< as written
    std::string pointer;                                ///< its JSON pointer, for messages
    std::optional<std::string> mesh;                    ///< OBJECT of `OBJECT/INDEX`, `OBJECT/NAME`
    std::optional<std::size_t> index;                   ///< INDEX of an `OBJECT/INDEX` key
    std::string target;                                 ///< NAME of an `OBJECT/NAME` key
    std::vector<std::pair<std::string, double>> terms;  ///< curve name, weight; empty = still
  };
  std::string source;
  std::vector<Entry> entries;
};

/// Parse a mapping file; errors name the file and the JSON pointer.
COART_FUNCTION TargetMap parse_target_map(std::string_view text, const std::string& source);

COART_FUNCTION TargetMap read_target_map(const std::string& path);

/// One morph target's drive: a weighted sum of curves (indices into the curve names).
struct TargetDrive {
  std::vector<std::pair<std::size_t, double>> terms;
  bool by_map = false;
};

/// The targets of one mesh and what drives each (empty optional: nothing; it stays at 0).
struct MeshTargets {
  std::size_t mesh = 0;
  std::string name;                  ///< the mesh's name, or "mesh N"
  std::vector<std::string> targets;  ///< target names ("" where the rig names none)
  std::vector<std::optional<TargetDrive>> drive;
  std::vector<int> nodes;               ///< the nodes that show this mesh
  std::vector<std::string> node_names;  ///< their names ("" where a node has none)
  std::string key;  ///< what a map calls it: its first named node, else the mesh's name or index

  /// The mesh as Blender and three.js users see it: the names of the nodes (objects) that show
  /// it, then the mesh's own name when it differs (`Head (mesh Sphere.001)`); the mesh's name
  /// alone when no node is named.
  std::string label() const {
    std::string s;
    std::vector<std::string> seen;
    bool same = false;
    for (const auto& n : node_names)
      if (!n.empty() && std::find(seen.begin(), seen.end(), n) == seen.end()) {
        seen.push_back(n);
        s += (s.empty() ? "" : ", ") + n;
        same = same || n == name;
      }
    if (s.empty()) return name;
    return same ? s : s + " (mesh " + name + ")";
  }
};

/// What matched: every mesh with morph targets, and the curves no target uses.
struct TargetPlan {
  std::string source;
  std::vector<std::string> curves;
  std::size_t secondary_from = 0;
  std::vector<MeshTargets> meshes;
  std::vector<std::string> notes;  ///< map entries that named no target, skipped visemes

  std::size_t target_count() const {
    std::size_t n = 0;
    for (const auto& m : meshes) n += m.targets.size();
    return n;
  }
  std::size_t matched() const {
    std::size_t n = 0;
    for (const auto& m : meshes)
      for (const auto& d : m.drive) n += d.has_value() && !d->terms.empty();
    return n;
  }
  /// Does a secondary curve (a viseme fitted to the channels) drive a target?
  bool through_secondary() const {
    for (const auto& m : meshes)
      for (const auto& d : m.drive)
        if (d)
          for (const auto& [c, w] : d->terms)
            if (c >= secondary_from) return true;
    return false;
  }
  /// Primary curves (channels) that drive no target, directly or through the secondary curves
  /// fitted to them (then none).
  std::vector<std::string> unused_curves() const {
    std::vector<char> used(curves.size(), through_secondary() ? 1 : 0);
    for (const auto& m : meshes)
      for (const auto& d : m.drive)
        if (d)
          for (const auto& [c, w] : d->terms) used[c] = 1;
    std::vector<std::string> out;
    for (std::size_t c = 0; c < std::min(secondary_from, curves.size()); ++c)
      if (!used[c]) out.push_back(curves[c]);
    return out;
  }
  /// A few lines for the user: per mesh, what is animated and what is not.
  std::string report() const {
    auto list = [](const std::vector<std::string>& names) {
      std::string s;
      for (std::size_t i = 0; i < names.size() && i < 12; ++i)
        s += (i ? ", " : "") + (names[i].empty() ? std::string("(unnamed)") : names[i]);
      if (names.size() > 12) s += ", ... (" + std::to_string(names.size()) + " in all)";
      return s;
    };
    std::string r = source + ": " + std::to_string(matched()) + " of " +
                    std::to_string(target_count()) + " morph targets animated in " +
                    std::to_string(meshes.size()) + (meshes.size() == 1 ? " mesh" : " meshes") +
                    "\n";
    for (const auto& m : meshes) {
      std::size_t by_name = 0, by_map = 0;
      std::vector<std::string> still;
      for (std::size_t t = 0; t < m.targets.size(); ++t) {
        const auto& d = m.drive[t];
        if (!d || d->terms.empty())
          still.push_back(m.targets[t].empty() ? m.key + "/" + std::to_string(t) : m.targets[t]);
        else
          (d->by_map ? by_map : by_name) += 1;
      }
      r += "  " + m.label() + ": " + std::to_string(m.targets.size()) + " targets, " +
           std::to_string(by_name) + " by name, " + std::to_string(by_map) + " by the map";
      if (!still.empty()) r += "; not animated: " + list(still);
      r += "\n";
    }
    const auto unused = unused_curves();
    if (!unused.empty()) r += "  channels with no target: " + list(unused) + "\n";
    if (through_secondary()) r += "  the channels drive the rig through the viseme weights\n";
    for (const auto& n : notes) r += "  " + n + "\n";
    return r;
  }
};

/// Resolve every mesh of a glTF document (`doc`, from `source`) against `curves`, of which those
/// from `secondary_from` on are secondary (see the file comment); `map` may be null. A map value
/// naming no curve, an `OBJECT/INDEX` naming no object or past its targets, primitives of one mesh
/// with different target counts, or `extras.targetNames` of the wrong length are ParseErrors naming
/// the place.
COART_FUNCTION TargetPlan plan_targets(
    const nlohmann::json& doc, const std::string& source, const std::vector<std::string>& curves,
    std::size_t secondary_from = std::numeric_limits<std::size_t>::max(),
    const TargetMap* map = nullptr);

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/rig_targets.cpp>
#endif
