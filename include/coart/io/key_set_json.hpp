#pragma once
/// \file key_set_json.hpp
/// Key-shape sets from JSON, for the phones of a model:
///
///     {
///       "neutral":  {"jawOpen": 0, "mouthClose": 0},       // optional: the origin (default 0)
///       "keys":     {"AA": {"jawOpen": 0.55}, "PP": {"mouthClose": 0.4, "mouthPressLeft": 0.3},
///                    "sil": {}},
///       "gain":     {"AA": 1.2},                           // optional emphasis per key
///       "overrides": [{"index": 12, "values": {"jawOpen": 0.8}, "gain": 1.5}]   // optional
///     }
///
/// A key name is a phone of the model (case-insensitive, e.g. "AA", "sil") or a viseme class
/// ("PP", "aa"); a phone takes its own key, else its class's, else the neutral face. Channels a key
/// leaves out take the neutral value. The channels are the model's when it has key shapes (a name
/// outside them is an error), else every name the file uses, in order of appearance. Errors name
/// the file and the JSON path (`keys.AA.jawOpen`) or byte.

#include <coart/model/model.hpp>
#include <coart/synth/key_set.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace coart {

struct KeySetFile {
  KeySet keys;
  std::vector<KeyOverride> overrides;
  std::vector<std::string> unresolved;  ///< phones that fell back to the neutral face
};

template <class = void>
KeySetFile parse_key_set_json(std::string_view text, const ModelInfo& info,
                              const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ParseError(Location::at_byte(source, e.byte > 0 ? e.byte - 1 : 0),
                     std::string("not valid JSON: ") + e.what());
  }
  auto fail = [&](const std::string& path, const std::string& what) -> void {
    throw ParseError(Location{source}, path + ": " + what);
  };
  if (!j.is_object()) fail("top level", "expected an object with \"keys\"");
  if (!j.contains("keys") || !j["keys"].is_object()) fail("keys", "expected an object");
  KeySetFile out;
  KeySet& s = out.keys;
  s.source = source;
  s.phones = info.phones;
  const bool fixed_channels = info.key_shapes.has_value();
  if (fixed_channels) s.channels = info.key_shapes->channels;
  auto channel = [&](const std::string& name, const std::string& path) -> Eigen::Index {
    for (std::size_t c = 0; c < s.channels.size(); ++c)
      if (s.channels[c] == name) return static_cast<Eigen::Index>(c);
    if (fixed_channels) fail(path, "no channel '" + name + "' in the model");
    s.channels.push_back(name);
    return static_cast<Eigen::Index>(s.channels.size() - 1);
  };
  auto number = [&](const nlohmann::json& v, const std::string& path) {
    if (!v.is_number()) fail(path, "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(path, "not a finite number");
    return x;
  };
  // first pass: the channel names
  auto values_of = [&](const nlohmann::json& obj, const std::string& path) {
    if (!obj.is_object()) fail(path, "expected an object of channel values");
    std::vector<std::pair<Eigen::Index, double>> v;
    for (const auto& [name, x] : obj.items())
      v.emplace_back(channel(name, path + "." + name), number(x, path + "." + name));
    return v;
  };
  std::vector<std::pair<Eigen::Index, double>> neutral;
  if (j.contains("neutral")) neutral = values_of(j["neutral"], "neutral");
  struct Named {
    std::string name;
    std::vector<std::pair<Eigen::Index, double>> values;
  };
  std::vector<Named> named;
  for (const auto& [name, obj] : j["keys"].items())
    named.push_back({name, values_of(obj, "keys." + name)});
  const auto C = static_cast<Eigen::Index>(s.channels.size());
  if (C == 0) fail("keys", "no channel values anywhere");
  s.origin = Eigen::VectorXd::Zero(C);
  for (auto [c, x] : neutral) s.origin[c] = x;
  // resolve names: a phone of the model, else a viseme class
  const auto P = static_cast<Eigen::Index>(info.phones.size());
  std::vector<int> phone_key(static_cast<std::size_t>(P), -1), class_key(info.classes.size(), -1);
  auto resolve = [&](const std::string& name, const std::string& path, auto&& on_phone,
                     auto&& on_class) {
    if (auto p = s.phone(name)) return on_phone(*p);
    for (std::size_t c = 0; c < info.classes.size(); ++c)
      if (detail::equals_ci(info.classes[c], name)) return on_class(c);
    fail(path, "'" + name + "' is neither a phone of the model nor a viseme class");
  };
  for (std::size_t k = 0; k < named.size(); ++k)
    resolve(
        named[k].name, "keys." + named[k].name,
        [&](PhoneId p) { phone_key[p] = static_cast<int>(k); },
        [&](std::size_t c) { class_key[c] = static_cast<int>(k); });
  s.keys.resize(P, C);
  for (Eigen::Index p = 0; p < P; ++p) {
    int k = phone_key[static_cast<std::size_t>(p)];
    if (k < 0 && static_cast<std::size_t>(p) < info.class_of.size() &&
        info.class_of[static_cast<std::size_t>(p)] < class_key.size())
      k = class_key[info.class_of[static_cast<std::size_t>(p)]];
    s.keys.row(p) = s.origin.transpose();
    if (k < 0) {
      out.unresolved.push_back(info.phones[static_cast<std::size_t>(p)]);
      continue;
    }
    for (auto [c, x] : named[static_cast<std::size_t>(k)].values) s.keys(p, c) = x;
  }
  s.gain.assign(static_cast<std::size_t>(P), 1.0);
  if (j.contains("gain")) {
    if (!j["gain"].is_object()) fail("gain", "expected an object of key name -> gain");
    for (const auto& [name, x] : j["gain"].items()) {
      if (!s.set_gain(name, number(x, "gain." + name), info))
        fail("gain." + name, "'" + name + "' is neither a phone of the model nor a viseme class");
    }
  }
  if (j.contains("overrides")) {
    if (!j["overrides"].is_array()) fail("overrides", "expected an array");
    for (std::size_t i = 0; i < j["overrides"].size(); ++i) {
      const auto& o = j["overrides"][i];
      const std::string path = "overrides[" + std::to_string(i) + "]";
      if (!o.is_object() || !o.contains("index") || !o["index"].is_number_unsigned())
        fail(path, "expected {\"index\": phone index >= 0, \"values\": {...}, \"gain\": g}");
      KeyOverride ko;
      ko.index = o["index"].get<std::size_t>();
      if (o.contains("gain")) ko.gain = number(o["gain"], path + ".gain");
      if (o.contains("values")) {
        ko.values = Eigen::VectorXd::Constant(C, std::nan(""));
        for (auto [c, x] : values_of(o["values"], path + ".values")) {
          if (c >= C) fail(path + ".values", "a channel no key uses");
          ko.values[c] = x;
        }
      }
      out.overrides.push_back(std::move(ko));
    }
  }
  return out;
}

template <class = void>
KeySetFile read_key_set_json(const std::string& path, const ModelInfo& info) {
  return parse_key_set_json(detail::read_file(path), info, path);
}

}  // namespace coart
