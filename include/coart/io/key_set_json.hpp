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
/// A key name is a phone of the model ("AA", "sil") or a viseme class ("PP", "aa"), matched
/// exactly, then ignoring case; `phone:TH` and `class:TH` say which when a name is both (see
/// resolve_key_name in synth/key_set.hpp). A phone takes its own key, else its class's, else the
/// neutral face. Channels a key
/// leaves out take the neutral value. The channels are the model's when it has key shapes (a name
/// outside them is an error), else every name the file uses, in order of appearance. Values and
/// gains are finite and at most max_key_value in magnitude. Errors name the file and the JSON
/// pointer (`/keys/AA/jawOpen`) or byte. An override's index must be within the phones it is
/// applied to (checked by synthesize).

#include <coart/model/model.hpp>
#include <coart/synth/key_set.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#undef COART_DETAIL_INSIDE

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace coart {

struct KeySetFile {
  KeySet keys;
  std::vector<KeyOverride> overrides;
  std::vector<std::string> unresolved;  ///< phones that fell back to the neutral face
};

/// The largest key value and gain magnitude a file may give: larger ones would overflow the
/// blending to infinity and be written as empty cells.
inline constexpr double max_key_value = 1e6;

template <class = void>
KeySetFile parse_key_set_json(std::string_view text, const ModelInfo& info,
                              const std::string& source) {
  const nlohmann::json doc = detail::parse_json(text, source);
  const detail::JsonAt j(doc, source);
  j.expect_object();
  KeySetFile out;
  KeySet& s = out.keys;
  s.source = source;
  s.phones = info.phones;
  const bool fixed_channels = info.key_shapes.has_value();
  if (fixed_channels) s.channels = info.key_shapes->channels;
  auto channel = [&](const std::string& name, const detail::JsonAt& at) -> Eigen::Index {
    for (std::size_t c = 0; c < s.channels.size(); ++c)
      if (s.channels[c] == name) return static_cast<Eigen::Index>(c);
    if (fixed_channels) at.fail("no channel '" + name + "' in the model");
    s.channels.push_back(name);
    return static_cast<Eigen::Index>(s.channels.size() - 1);
  };
  auto number = [&](const detail::JsonAt& at) {
    const double x = at.number();
    if (std::abs(x) > max_key_value)
      at.fail(detail::format_number(x) + " is out of range (at most " +
              detail::format_number(max_key_value) + " in magnitude)");
    return x;
  };
  // first pass: the channel names
  auto values_of = [&](const detail::JsonAt& obj) {
    std::vector<std::pair<Eigen::Index, double>> v;
    obj.for_each_member([&](const std::string& name, const detail::JsonAt& x) {
      v.emplace_back(channel(name, x), number(x));
    });
    return v;
  };
  std::vector<std::pair<Eigen::Index, double>> neutral;
  if (j.has("neutral")) neutral = values_of(j["neutral"]);
  struct Named {
    std::string name;
    std::vector<std::pair<Eigen::Index, double>> values;
    detail::JsonAt at;
  };
  std::vector<Named> named;
  j["keys"].for_each_member([&](const std::string& name, const detail::JsonAt& obj) {
    named.push_back({name, values_of(obj), obj});
  });
  const auto C = static_cast<Eigen::Index>(s.channels.size());
  if (C == 0) j["keys"].fail("no channel values anywhere");
  s.origin = Eigen::VectorXd::Zero(C);
  for (auto [c, x] : neutral) s.origin[c] = x;
  // resolve names: a phone of the model or a viseme class (synth/key_set.hpp)
  auto resolve = [&](const std::string& name, const detail::JsonAt& at) {
    try {
      return resolve_key_name(name, info);
    } catch (const OptionError& e) {
      at.fail(std::string(e.what()).substr(7));
    }
  };
  const auto P = static_cast<Eigen::Index>(info.phones.size());
  std::vector<int> phone_key(static_cast<std::size_t>(P), -1), class_key(info.classes.size(), -1);
  for (std::size_t k = 0; k < named.size(); ++k) {
    const KeyName n = resolve(named[k].name, named[k].at);
    (n.phone ? phone_key[*n.phone] : class_key[*n.viseme]) = static_cast<int>(k);
  }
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
  if (j.has("gain"))
    j["gain"].for_each_member([&](const std::string& name, const detail::JsonAt& x) {
      resolve(name, x);
      s.set_gain(name, number(x), info);
    });
  if (j.has("overrides")) {
    const auto overrides = j["overrides"];
    for (std::size_t i = 0; i < overrides.size(); ++i) {
      const auto o = overrides[i];
      KeyOverride ko;
      ko.index = o["index"].index();
      if (o.has("gain")) ko.gain = number(o["gain"]);
      if (o.has("values")) {
        ko.values = Eigen::VectorXd::Constant(C, std::nan(""));
        for (auto [c, x] : values_of(o["values"])) {
          if (c >= C) o["values"].fail("a channel no key uses");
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
