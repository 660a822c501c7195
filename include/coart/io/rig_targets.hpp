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
///  - or through a mapping file (parse_target_map()): a JSON object whose keys are target names,
///    or `MESH/INDEX` (mesh name or index, 0-based target index) for a rig without
///    `extras.targetNames`, and whose values are a curve name (`"jawOpen"`, a viseme `"PP"`), a
///    weighted sum of curves (`{"jawOpen": 1.0, "mouthClose": -0.5}`), or null (leave it still).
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

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <nlohmann/json.hpp>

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
    std::optional<std::string> mesh;                    ///< MESH of a `MESH/INDEX` key
    std::optional<std::size_t> index;                   ///< INDEX of a `MESH/INDEX` key
    std::vector<std::pair<std::string, double>> terms;  ///< curve name, weight; empty = still
  };
  std::string source;
  std::vector<Entry> entries;
};

/// Parse a mapping file; errors name the file and the JSON pointer.
template <class = void>
TargetMap parse_target_map(std::string_view text, const std::string& source) {
  const nlohmann::json j = detail::parse_json(text, source);
  const detail::JsonAt root(j, source);
  root.expect_object();
  TargetMap m;
  m.source = source;
  root.for_each_member([&](const std::string& key, const detail::JsonAt& v) {
    TargetMap::Entry e;
    e.key = key;
    e.pointer = v.pointer();
    if (key.empty()) v.fail("a target name is empty");
    const auto slash = key.rfind('/');
    if (slash != std::string::npos && slash > 0 && slash + 1 < key.size() &&
        std::all_of(key.begin() + static_cast<std::ptrdiff_t>(slash) + 1, key.end(),
                    [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
      e.mesh = key.substr(0, slash);
      if (key.size() - slash - 1 > 9)
        v.fail("target index '" + key.substr(slash + 1) + "' is too large");
      e.index = std::stoul(key.substr(slash + 1));
    }
    if (v.json().is_string()) {
      const std::string name = v.string();
      if (name.empty()) v.fail("an empty curve name");
      e.terms.emplace_back(name, 1.0);
    } else if (v.json().is_object()) {
      v.for_each_member([&](const std::string& curve, const detail::JsonAt& w) {
        const double x = w.number();
        if (std::abs(x) > 1e6) w.fail("a weight of magnitude above 10^6");
        e.terms.emplace_back(curve, x);
      });
      if (e.terms.empty()) v.fail("an empty sum: name at least one curve, or write null");
    } else if (!v.json().is_null()) {
      v.fail("expected a curve name, an object {\"curve\": weight, ...} or null");
    }
    m.entries.push_back(std::move(e));
  });
  return m;
}

template <class = void>
TargetMap read_target_map(const std::string& path) {
  return parse_target_map(detail::read_file(path), path);
}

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
  std::vector<int> nodes;  ///< the nodes that show this mesh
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
          still.push_back(m.targets[t].empty() ? "#" + std::to_string(t) : m.targets[t]);
        else
          (d->by_map ? by_map : by_name) += 1;
      }
      r += "  " + m.name + ": " + std::to_string(m.targets.size()) + " targets, " +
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

namespace detail {
inline std::optional<std::size_t> find_curve(const std::vector<std::string>& curves,
                                             std::size_t from, std::size_t to,
                                             const std::string& key) {
  for (std::size_t c = from; c < to; ++c)
    if (target_key(curves[c]) == key) return c;
  return std::nullopt;
}

/// On each mesh driven by viseme curves (secondary, matched by name), the visemes with no target
/// of their own drive the target of their nearest class (oculus_viseme_fallbacks), noted.
inline void add_viseme_fallbacks(TargetPlan& plan) {
  for (auto& mt : plan.meshes) {
    std::array<int, 15> target_of;
    target_of.fill(-1);
    bool any = false;
    for (std::size_t t = 0; t < mt.targets.size(); ++t) {
      const auto& d = mt.drive[t];
      if (!d || d->by_map || d->terms.size() != 1 || d->terms[0].first < plan.secondary_from)
        continue;
      if (const auto v = oculus_viseme_index(plan.curves[d->terms[0].first])) {
        target_of[*v] = static_cast<int>(t);
        any = true;
      }
    }
    if (!any) continue;
    std::string moved;
    for (std::size_t c = plan.secondary_from; c < plan.curves.size(); ++c) {
      const auto v = oculus_viseme_index(plan.curves[c]);
      if (!v || *v == 0 || target_of[*v] >= 0) continue;
      const auto name = [](std::size_t k) { return std::string(oculus_viseme_names[k]); };
      std::string to = "none";
      std::istringstream fallbacks{std::string(oculus_viseme_fallbacks[*v])};
      for (std::string f; fallbacks >> f;) {
        const auto u = oculus_viseme_index(f);
        if (u && target_of[*u] >= 0) {
          mt.drive[static_cast<std::size_t>(target_of[*u])]->terms.emplace_back(c, 1.0);
          to = name(*u);
          break;
        }
      }
      moved += (moved.empty() ? "" : ", ") + name(*v) + " -> " + to;
    }
    if (!moved.empty())
      plan.notes.push_back(mt.name +
                           ": visemes without a target take their nearest one's: " + moved);
  }
}
}  // namespace detail

/// Resolve every mesh of a glTF document (`doc`, from `source`) against `curves`, of which those
/// from `secondary_from` on are secondary (see the file comment); `map` may be null. A map value
/// naming no curve, a `MESH/INDEX` past the mesh's targets, primitives of one mesh with different
/// target counts, or `extras.targetNames` of the wrong length are ParseErrors naming the place.
template <class = void>
TargetPlan plan_targets(const nlohmann::json& doc, const std::string& source,
                        const std::vector<std::string>& curves,
                        std::size_t secondary_from = std::numeric_limits<std::size_t>::max(),
                        const TargetMap* map = nullptr) {
  TargetPlan plan;
  plan.source = source;
  plan.curves = curves;
  plan.secondary_from = std::min(secondary_from, curves.size());
  const detail::JsonAt j(doc, source);
  // the map's curve names, resolved once: exactly, then by key, then as a viseme
  std::vector<TargetDrive> map_drive;
  std::vector<char> map_used;
  if (map)
    for (const auto& e : map->entries) {
      TargetDrive d;
      d.by_map = true;
      for (const auto& [name, w] : e.terms) {
        std::optional<std::size_t> c;
        for (std::size_t k = 0; k < curves.size() && !c; ++k)
          if (curves[k] == name) c = k;
        if (!c) c = detail::find_curve(curves, 0, curves.size(), target_key(name));
        if (!c) c = detail::find_curve(curves, 0, curves.size(), target_key("viseme_" + name));
        if (!c) {
          std::string known;
          for (std::size_t k = 0; k < curves.size() && k < 80; ++k)
            known += (k ? ", " : "") + curves[k];
          throw ParseError(
              Location{map->source},
              e.pointer + ": '" + name + "' is no curve of this animation (curves: " + known + ")");
        }
        d.terms.emplace_back(*c, w);
      }
      map_drive.push_back(std::move(d));
    }
  if (map) map_used.assign(map->entries.size(), 0);
  if (!j.has("meshes")) return plan;
  const auto meshes = j["meshes"];
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const auto mesh = meshes[m];
    if (!mesh.has("primitives")) continue;
    const auto prims = mesh["primitives"];
    std::size_t count = 0;
    for (std::size_t p = 0; p < prims.size(); ++p) {
      const std::size_t n = prims[p].has("targets") ? prims[p]["targets"].size() : 0;
      if (p > 0 && n != count)
        prims[p].fail(std::to_string(n) + " morph targets, primitive 0 has " +
                      std::to_string(count) + " (glTF needs the same number in every primitive)");
      count = n;
    }
    if (count == 0) continue;
    MeshTargets mt;
    mt.mesh = m;
    mt.name = mesh.has("name") && mesh["name"].json().is_string() ? mesh["name"].string()
                                                                  : "mesh " + std::to_string(m);
    mt.targets.assign(count, "");
    std::optional<detail::JsonAt> names;
    if (mesh.has("extras") && mesh["extras"].has("targetNames"))
      names = mesh["extras"]["targetNames"];
    else if (prims[0].has("extras") && prims[0]["extras"].has("targetNames"))
      names = prims[0]["extras"]["targetNames"];
    if (names) {
      if (names->size() != count)
        names->fail(std::to_string(names->size()) + " names for " + std::to_string(count) +
                    " morph targets");
      for (std::size_t t = 0; t < count; ++t) mt.targets[t] = (*names)[t].string();
    }
    mt.drive.assign(count, std::nullopt);
    if (map)  // MESH/INDEX first, then names: exactly, then by key
      for (std::size_t t = 0; t < count; ++t) {
        std::optional<std::size_t> hit;
        for (std::size_t e = 0; e < map->entries.size() && !hit; ++e) {
          const auto& en = map->entries[e];
          if (en.mesh && en.index == t && (*en.mesh == mt.name || *en.mesh == std::to_string(m)))
            hit = e;
        }
        for (std::size_t e = 0; e < map->entries.size() && !hit && !mt.targets[t].empty(); ++e)
          if (!map->entries[e].index && map->entries[e].key == mt.targets[t]) hit = e;
        for (std::size_t e = 0; e < map->entries.size() && !hit && !mt.targets[t].empty(); ++e)
          if (!map->entries[e].index &&
              target_key(map->entries[e].key) == target_key(mt.targets[t]))
            hit = e;
        if (hit) {
          mt.drive[t] = map_drive[*hit];
          map_used[*hit] = 1;
        }
      }
    plan.meshes.push_back(std::move(mt));
  }
  if (map)
    for (std::size_t e = 0; e < map->entries.size(); ++e) {
      const auto& en = map->entries[e];
      if (en.mesh) {
        bool mesh_found = false;
        for (const auto& mt : plan.meshes)
          if (*en.mesh == mt.name || *en.mesh == std::to_string(mt.mesh)) {
            mesh_found = true;
            if (*en.index >= mt.targets.size())
              throw ParseError(Location{map->source}, en.pointer + ": mesh '" + mt.name + "' has " +
                                                          std::to_string(mt.targets.size()) +
                                                          " morph targets (0-based)");
          }
        if (!mesh_found)
          throw ParseError(Location{map->source},
                           en.pointer +
                               ": the rig has no mesh with morph targets named or "
                               "numbered '" +
                               *en.mesh + "'");
      }
      if (!map_used[e])
        plan.notes.push_back(map->source + ": '" + en.key + "' names no target of the rig");
    }
  // by name: primary curves, then (only where no primary matched anywhere) secondary ones
  auto by_name = [&](std::size_t from, std::size_t to) {
    std::size_t n = 0;
    for (auto& mt : plan.meshes)
      for (std::size_t t = 0; t < mt.targets.size(); ++t) {
        if (mt.drive[t] || mt.targets[t].empty()) continue;
        const std::string key = target_key(mt.targets[t]);
        auto c = detail::find_curve(curves, from, to, key);
        if (!c && from == plan.secondary_from)  // Oculus' spelling of a viseme: `PP`, `ih`
          if (const auto v = oculus_viseme_index(mt.targets[t]))
            c = detail::find_curve(curves, from, to, target_key(oculus_viseme_targets[*v]));
        for (const char* side : {"left", "right"})  // XLeft with no curve of its own takes X
          if (!c && key.size() > std::strlen(side) && key.ends_with(side))
            c = detail::find_curve(curves, from, to, key.substr(0, key.size() - std::strlen(side)));
        if (c) {
          mt.drive[t] = TargetDrive{{{*c, 1.0}}, false};
          ++n;
        }
      }
    return n;
  };
  const std::size_t primary = by_name(0, plan.secondary_from);
  if (primary == 0) {
    by_name(plan.secondary_from, curves.size());
    detail::add_viseme_fallbacks(plan);
  } else if (plan.secondary_from < curves.size()) {
    std::size_t skipped = 0;
    for (const auto& mt : plan.meshes)
      for (std::size_t t = 0; t < mt.targets.size(); ++t)
        if (!mt.drive[t] && !mt.targets[t].empty() &&
            detail::find_curve(curves, plan.secondary_from, curves.size(),
                               target_key(mt.targets[t])))
          ++skipped;
    if (skipped)
      plan.notes.push_back(std::to_string(skipped) +
                           " viseme targets left still: the rig's channel targets are animated "
                           "(--visemes oculus drives the visemes instead)");
  }
  // the nodes that show each mesh
  if (j.has("nodes"))
    for (std::size_t n = 0; n < j["nodes"].size(); ++n)
      if (j["nodes"][n].has("mesh")) {
        const std::size_t m = j["nodes"][n]["mesh"].index();
        for (auto& mt : plan.meshes)
          if (mt.mesh == m) mt.nodes.push_back(static_cast<int>(n));
      }
  return plan;
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (core/precompiled.hpp).
COART_PRECOMPILED_IO template TargetMap parse_target_map<>(std::string_view, const std::string&);
COART_PRECOMPILED_IO template TargetMap read_target_map<>(const std::string&);
COART_PRECOMPILED_IO template TargetPlan plan_targets<>(const nlohmann::json&, const std::string&,
                                                        const std::vector<std::string>&,
                                                        std::size_t, const TargetMap*);
#endif
}  // namespace coart
