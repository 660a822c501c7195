// The bodies of coart/io/rig_targets.hpp (core/precompiled.hpp).
#include <coart/io/rig_targets.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <nlohmann/json.hpp>

namespace coart {

namespace detail {
/// A glTF node's name as three.js's GLTFLoader names its object (PropertyBinding's
/// sanitizeNodeName): white space to `_`, without `[ ] . : /`. `Sphere.001` -> `Sphere001`.
inline std::string three_js_name(std::string_view name) {
  std::string s;
  for (char c : name)
    if (std::isspace(static_cast<unsigned char>(c)))
      s += '_';
    else if (!std::strchr("[].:/", c))
      s += c;
  return s;
}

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
      plan.notes.push_back(mt.label() +
                           ": visemes without a target take their nearest one's: " + moved);
  }
}
}  // namespace detail

COART_FUNCTION_BODY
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
    } else if (slash != std::string::npos && slash > 0 && slash + 1 < key.size()) {
      e.mesh = key.substr(0, slash);  // OBJECT/NAME, or a target named so: the rig decides
      e.target = key.substr(slash + 1);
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

COART_FUNCTION_BODY
TargetMap read_target_map(const std::string& path) {
  return parse_target_map(detail::read_file(path), path);
}

namespace detail {
/// How each entry of `map` drives targets: its curve names resolved to curves, exactly, then by
/// key, then as a viseme (ParseError naming the map for a name that is no curve).
COART_FUNCTION
std::vector<TargetDrive> target_map_drives(const TargetMap& m,
                                           const std::vector<std::string>& curves) {
  const TargetMap* map = &m;
  std::vector<TargetDrive> map_drive;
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
  return map_drive;
}

/// The meshes of a rig's glTF JSON `j` with morph targets: their nodes, names and target names
/// (no target driven yet).
COART_FUNCTION
std::vector<MeshTargets> rig_mesh_targets(const JsonAt& j) {
  std::vector<MeshTargets> out;
  const auto meshes = j["meshes"];
  // the nodes that show each mesh, and their names
  std::vector<std::vector<std::pair<int, std::string>>> nodes_of(meshes.size());
  if (j.has("nodes"))
    for (std::size_t n = 0; n < j["nodes"].size(); ++n)
      if (const auto node = j["nodes"][n]; node.has("mesh")) {
        const std::size_t m = node["mesh"].index();
        if (m < nodes_of.size())
          nodes_of[m].emplace_back(static_cast<int>(n),
                                   node.has("name") ? node["name"].string() : std::string());
      }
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
    for (const auto& [n, node_name] : nodes_of[m]) {
      mt.nodes.push_back(n);
      mt.node_names.push_back(node_name);
      if (mt.key.empty()) mt.key = node_name;
    }
    if (mt.key.empty())
      mt.key = mesh.has("name") && mesh["name"].json().is_string() ? mt.name : std::to_string(m);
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
    out.push_back(std::move(mt));
  }
  return out;
}

/// The meshes of `plan` each entry of `m` names by its OBJECT (ParseError naming the map for an
/// OBJECT/INDEX key that names none, or an index beyond its targets).
COART_FUNCTION
std::vector<std::vector<std::size_t>> target_map_scope(const TargetPlan& plan, const TargetMap& m) {
  const TargetMap* map = &m;
  // each OBJECT of the map: the meshes it names (a node's name, exactly, then in three.js's
  // spelling; then a mesh's name; then a mesh's index); none: an OBJECT/NAME key is a name
  std::vector<std::vector<std::size_t>> scope(map->entries.size());
  for (std::size_t e = 0; e < map->entries.size(); ++e) {
    const auto& en = map->entries[e];
    if (!en.mesh) continue;
    for (int tier = 0; tier < 4 && scope[e].empty(); ++tier)
      for (std::size_t k = 0; k < plan.meshes.size(); ++k) {
        const auto& mt = plan.meshes[k];
        bool hit = false;
        for (const auto& n : mt.node_names)
          hit = hit || (!n.empty() && ((tier == 0 && *en.mesh == n) ||
                                       (tier == 1 && *en.mesh == detail::three_js_name(n))));
        hit = hit || (tier == 2 && *en.mesh == mt.name) ||
              (tier == 3 && *en.mesh == std::to_string(mt.mesh));
        if (hit) scope[e].push_back(k);
      }
    if (en.index && scope[e].empty()) {
      std::string known;
      for (std::size_t k = 0; k < plan.meshes.size(); ++k)
        known += (k ? ", " : "") + plan.meshes[k].label();
      throw ParseError(Location{map->source},
                       en.pointer +
                           ": the rig has no object (node or mesh) with morph targets "
                           "named or numbered '" +
                           *en.mesh + "' (it has: " + known + ")");
    }
    if (en.index)
      for (std::size_t k : scope[e])
        if (*en.index >= plan.meshes[k].targets.size())
          throw ParseError(Location{map->source},
                           en.pointer + ": '" + plan.meshes[k].label() + "' has " +
                               std::to_string(plan.meshes[k].targets.size()) +
                               " morph targets (0-based)");
  }
  return scope;
}

/// The targets `map` drives (`map_drive`: its entries' drives), each by the first entry that
/// names it: OBJECT/INDEX, then OBJECT/NAME, then names alone; a note for an entry that names
/// none.
COART_FUNCTION
void apply_target_map(TargetPlan& plan, const TargetMap& m,
                      const std::vector<TargetDrive>& map_drive) {
  const TargetMap* map = &m;
  std::vector<char> map_used(map->entries.size(), 0);
  const std::vector<std::vector<std::size_t>> scope = target_map_scope(plan, m);
  auto in_scope = [&](std::size_t e, std::size_t k) {
    return std::find(scope[e].begin(), scope[e].end(), k) != scope[e].end();
  };
  const std::size_t n_entries = map->entries.size();
  // OBJECT/INDEX first, then OBJECT/NAME, then names alone; names exactly, then by key
  for (std::size_t k = 0; k < plan.meshes.size(); ++k) {
    auto& mt = plan.meshes[k];
    for (std::size_t t = 0; t < mt.targets.size(); ++t) {
      const std::string& name = mt.targets[t];
      std::optional<std::size_t> hit;
      auto first = [&](auto&& matches) {
        for (std::size_t e = 0; e < n_entries && !hit; ++e)
          if (matches(map->entries[e], e)) hit = e;
      };
      first([&](const TargetMap::Entry& en, std::size_t e) {
        return en.index && *en.index == t && in_scope(e, k);
      });
      if (!name.empty()) {
        first([&](const TargetMap::Entry& en, std::size_t e) {
          return !en.index && in_scope(e, k) && en.target == name;
        });
        first([&](const TargetMap::Entry& en, std::size_t e) {
          return !en.index && in_scope(e, k) && target_key(en.target) == target_key(name);
        });
        first([&](const TargetMap::Entry& en, std::size_t e) {
          return !en.index && scope[e].empty() && en.key == name;
        });
        first([&](const TargetMap::Entry& en, std::size_t e) {
          return !en.index && scope[e].empty() && target_key(en.key) == target_key(name);
        });
      }
      if (hit) {
        mt.drive[t] = map_drive[*hit];
        map_used[*hit] = 1;
      }
    }
  }
  for (std::size_t e = 0; e < n_entries; ++e)
    if (!map_used[e])
      plan.notes.push_back(map->source + ": '" + map->entries[e].key +
                           "' names no target of the rig");
}

/// The targets still undriven whose names are those of curves from..to (by key; Oculus' spelling
/// of a viseme; XLeft and XRight taking X): the number driven.
COART_FUNCTION
std::size_t drive_targets_by_name(TargetPlan& plan, std::size_t from, std::size_t to) {
  const std::vector<std::string>& curves = plan.curves;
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
}
}  // namespace detail

COART_FUNCTION_BODY
TargetPlan plan_targets(const nlohmann::json& doc, const std::string& source,
                        const std::vector<std::string>& curves, std::size_t secondary_from,
                        const TargetMap* map) {
  TargetPlan plan;
  plan.source = source;
  plan.curves = curves;
  plan.secondary_from = std::min(secondary_from, curves.size());
  const detail::JsonAt j(doc, source);
  const std::vector<TargetDrive> map_drive =
      map ? detail::target_map_drives(*map, curves) : std::vector<TargetDrive>{};
  if (!j.has("meshes")) return plan;
  plan.meshes = detail::rig_mesh_targets(j);
  if (map) detail::apply_target_map(plan, *map, map_drive);
  // by name: primary curves, then (only where no primary matched anywhere) secondary ones
  auto by_name = [&](std::size_t from, std::size_t to) {
    return detail::drive_targets_by_name(plan, from, to);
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
  return plan;
}
}  // namespace coart
