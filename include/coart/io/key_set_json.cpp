// The bodies of coart/io/key_set_json.hpp (core/precompiled.hpp).
#include <coart/io/key_set_json.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#undef COART_DETAIL_INSIDE

#include <nlohmann/json.hpp>

namespace coart {

namespace detail {
/// Reading one key-set file: its channels (the model's, or those the file names), checked
/// numbers, and key names resolved against the model; errors name the file and JSON pointer.
class KeySetJsonReader {
 public:
  using Values = std::vector<std::pair<Eigen::Index, double>>;
  /// A key of the file: its name, channel values, and where it stands.
  struct Named {
    std::string name;
    Values values;
    JsonAt at;
  };

  KeySetJsonReader(KeySet& s, const ModelInfo& info)
      : s_(s), info_(info), fixed_channels_(info.key_shapes.has_value()) {
    if (fixed_channels_) s_.channels = info.key_shapes->channels;
  }

  /// The column of a channel name; a new one is added unless the model fixes the channels.
  Eigen::Index channel(const std::string& name, const JsonAt& at) {
    for (std::size_t c = 0; c < s_.channels.size(); ++c)
      if (s_.channels[c] == name) return static_cast<Eigen::Index>(c);
    if (fixed_channels_) at.fail("no channel '" + name + "' in the model");
    s_.channels.push_back(name);
    return static_cast<Eigen::Index>(s_.channels.size() - 1);
  }
  /// A finite value of at most max_key_value in magnitude.
  double number(const JsonAt& at) const {
    const double x = at.number();
    if (std::abs(x) > max_key_value)
      at.fail(format_number(x) + " is out of range (at most " + format_number(max_key_value) +
              " in magnitude)");
    return x;
  }
  /// A gain in [0, max_key_gain].
  double gain(const JsonAt& at) const {
    const double x = at.number();
    if (!(x >= 0 && x <= max_key_gain))
      at.fail("gain " + format_number(x) + " is out of range [0, " + format_number(max_key_gain) +
              "]");
    return x;
  }
  /// An object of channel: value members.
  Values values_of(const JsonAt& obj) {
    Values v;
    obj.for_each_member([&](const std::string& name, const JsonAt& x) {
      v.emplace_back(channel(name, x), number(x));
    });
    return v;
  }
  /// A key name as a phone or viseme class of the model (synth/key_set.hpp).
  KeyName resolve(const std::string& name, const JsonAt& at) const {
    try {
      return resolve_key_name(name, info_);
    } catch (const OptionError& e) {
      at.fail(std::string(e.what()).substr(7));
    }
  }

 private:
  KeySet& s_;
  const ModelInfo& info_;
  bool fixed_channels_;
};

}  // namespace detail

namespace detail {

/// Each phone's row: its own key, else its class's, else the origin (the phone is then listed in
/// `unresolved`).
COART_FUNCTION
void fill_phone_keys(KeySet& s, const ModelInfo& info,
                     const std::vector<KeySetJsonReader::Named>& named,
                     const KeySetJsonReader& reader, std::vector<std::string>& unresolved) {
  const auto P = static_cast<Eigen::Index>(info.phones.size());
  std::vector<int> phone_key(static_cast<std::size_t>(P), -1), class_key(info.classes.size(), -1);
  for (std::size_t k = 0; k < named.size(); ++k) {
    const KeyName n = reader.resolve(named[k].name, named[k].at);
    (n.phone ? phone_key[*n.phone] : class_key[*n.viseme]) = static_cast<int>(k);
  }
  s.phone_keys.resize(P, s.origin.size());
  for (Eigen::Index p = 0; p < P; ++p) {
    int k = phone_key[static_cast<std::size_t>(p)];
    if (k < 0 && static_cast<std::size_t>(p) < info.class_of.size() &&
        info.class_of[static_cast<std::size_t>(p)] < class_key.size())
      k = class_key[info.class_of[static_cast<std::size_t>(p)]];
    s.phone_keys.row(p) = s.origin.transpose();
    if (k < 0) {
      unresolved.push_back(info.phones[static_cast<std::size_t>(p)]);
      continue;
    }
    for (auto [c, x] : named[static_cast<std::size_t>(k)].values) s.phone_keys(p, c) = x;
  }
}

/// The "overrides" array: index, optional gain, optional channel values (NaN = keep).
COART_FUNCTION
std::vector<KeyOverride> read_key_overrides(const JsonAt& overrides, KeySetJsonReader& reader,
                                            Eigen::Index C) {
  std::vector<KeyOverride> out;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const auto o = overrides[i];
    KeyOverride ko;
    ko.index = o["index"].index();
    if (o.has("gain")) ko.gain = reader.gain(o["gain"]);
    if (o.has("values")) {
      ko.values = Eigen::VectorXd::Constant(C, std::nan(""));
      for (auto [c, x] : reader.values_of(o["values"])) {
        if (c >= C) o["values"].fail("a channel no key uses");
        ko.values[c] = x;
      }
    }
    out.push_back(std::move(ko));
  }
  return out;
}
}  // namespace detail

COART_FUNCTION_BODY
KeySetFile parse_key_set_json(std::string_view text, const ModelInfo& info,
                              const std::string& source) {
  const nlohmann::json doc = detail::parse_json(text, source);
  const detail::JsonAt j(doc, source);
  j.expect_object();
  KeySetFile out;
  KeySet& s = out.key_set;
  s.source = source;
  s.phones = info.phones;
  detail::KeySetJsonReader reader(s, info);
  // first pass: the channel names
  detail::KeySetJsonReader::Values neutral;
  if (j.has("neutral")) neutral = reader.values_of(j["neutral"]);
  std::vector<detail::KeySetJsonReader::Named> named;
  j["keys"].for_each_member([&](const std::string& name, const detail::JsonAt& obj) {
    named.push_back({name, reader.values_of(obj), obj});
  });
  const auto C = static_cast<Eigen::Index>(s.channels.size());
  if (C == 0) j["keys"].fail("no channel values anywhere");
  s.origin = Eigen::VectorXd::Zero(C);
  for (auto [c, x] : neutral) s.origin[c] = x;
  detail::fill_phone_keys(s, info, named, reader, out.unresolved);
  s.gain.assign(info.phones.size(), 1.0);
  if (j.has("gain"))
    j["gain"].for_each_member([&](const std::string& name, const detail::JsonAt& x) {
      reader.resolve(name, x);
      s.set_gain(name, reader.gain(x), info);
    });
  if (j.has("overrides")) out.overrides = detail::read_key_overrides(j["overrides"], reader, C);
  return out;
}

COART_FUNCTION_BODY
KeySetFile read_key_set_json(const std::string& path, const ModelInfo& info) {
  return parse_key_set_json(detail::read_file(path), info, path);
}
}  // namespace coart
