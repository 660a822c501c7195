#pragma once
/// \file key_set.hpp
/// KeySet: the key shapes a synthesis blends, one per phone of a model's phone set, over named
/// channels, with the animator's controls.
///
/// Sources: the model (its data-driven phone means, or the key shapes solved for its blending),
/// a JSON file (io/key_set_json.hpp: phone or viseme -> named channel values), or code. Blending
/// happens about `origin` (the PCA mean for model keys, the neutral face for a file): a weight sum
/// below 1 moves toward it. Controls:
///   - emphasis: `gain[p]` scales phone p's key about the origin (1 = as given, 1.3 = exaggerate);
///   - per-occurrence overrides: `Override{index, values, gain}` replaces (some channels of) the
///     key of one phone occurrence of the input, and/or scales it.
///
///     auto keys = coart::KeySet::from_model(model.info, coart::KeySet::Kind::solved);
///     keys.gain[keys.phone("AA")] = 1.2;
///     Eigen::VectorXd k = keys.sample_key(phone_id, occurrence, overrides);   // about the origin

#include <coart/core/blend_matrix.hpp>
#include <coart/core/error.hpp>
#include <coart/model/data_key_shapes.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace coart {

/// One occurrence's override: `index` into the input phone sequence; the given channels replace
/// the key's (NaN = keep), then `gain` scales it about the origin.
struct KeyOverride {
  std::size_t index = 0;
  Eigen::VectorXd values;  ///< #C or empty; NaN entries keep the key's value
  double gain = 1;
};

/// What a key name (in a key-shape file, or `--gain NAME=G`) means: a phone of the model or one
/// of its viseme classes. `phone:AA` and `class:aa` say which. A bare name is matched exactly
/// first, then ignoring case; a bare name that is both a phone and a class ("TH", "CH") is
/// refused as ambiguous, unless the class holds only that phone ("sil").
struct KeyName {
  std::optional<PhoneId> phone;
  std::optional<std::size_t> viseme;
  std::string describe(const ModelInfo& info) const {
    return phone ? "the phone " + info.phones[*phone] : "the viseme class " + info.classes[*viseme];
  }
};

inline KeyName resolve_key_name(std::string_view name, const ModelInfo& info) {
  auto find = [&](const std::vector<std::string>& names, std::string_view n,
                  bool exact) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (exact ? names[i] == n : detail::equals_ci(names[i], n)) return i;
    return std::nullopt;
  };
  auto lookup = [&](const std::vector<std::string>& names, std::string_view n) {
    auto i = find(names, n, true);
    return i ? i : find(names, n, false);
  };
  const std::string shown(name);
  if (detail::starts_with_ci(name, "phone:")) {
    if (auto p = lookup(info.phones, name.substr(6))) return {static_cast<PhoneId>(*p), {}};
    throw OptionError("'" + shown + "': the model has no such phone");
  }
  if (detail::starts_with_ci(name, "class:")) {
    if (auto c = lookup(info.classes, name.substr(6))) return {{}, *c};
    throw OptionError("'" + shown + "': the model has no such viseme class");
  }
  auto p = find(info.phones, name, true), c = find(info.classes, name, true);
  if (!p && !c) p = find(info.phones, name, false), c = find(info.classes, name, false);
  if (p && c) {
    std::size_t members = 0;
    for (auto k : info.class_of) members += k == *c;
    const bool same = members == 1 && *p < info.class_of.size() && info.class_of[*p] == *c;
    if (!same)
      throw OptionError("'" + shown + "' is both the phone " + info.phones[*p] +
                        " and the viseme class " + info.classes[*c] + ": write 'phone:" +
                        info.phones[*p] + "' or 'class:" + info.classes[*c] + "'");
  }
  if (p) return {static_cast<PhoneId>(*p), {}};
  if (c) return {{}, *c};
  throw OptionError("'" + shown + "' is neither a phone of the model nor a viseme class");
}

struct KeySet {
  enum class Kind { means, solved };

  std::vector<std::string> channels;  ///< #C
  std::vector<std::string> phones;    ///< the phone set rows follow (the model's), silence first
  Eigen::MatrixXd keys;               ///< #phones by #C, absolute channel values
  Eigen::VectorXd origin;             ///< #C, the face a zero weight sum means
  std::vector<double> gain;           ///< #phones emphasis, 1 = as given
  std::string source;                 ///< where the keys came from, for messages
  /// The range every frame is clamped to, per channel (#C each, or empty = none): the model's
  /// training range, so that articulated motion does not leave what the capture ever showed.
  Eigen::VectorXd lo, hi;

  /// The model's key shapes: phone means, or the solved ones (Kind::solved; falls back to the
  /// means when the model has none, see has_solved()).
  /// With `blend` (a ModelInfo::blends name, e.g. "dominance"), Kind::solved takes the key
  /// shapes solved for that blending when the model has them.
  template <class = void>
  static KeySet from_model(const ModelInfo& info, Kind kind = Kind::solved,
                           const std::string& blend = "") {
    if (!info.key_shapes)
      throw OptionError("the model has no key shapes: give a key-shape file (--keys FILE)");
    const auto& ks = *info.key_shapes;
    KeySet s;
    s.channels = ks.channels;
    s.phones = info.phones;
    const auto* b = blend.empty() ? nullptr : info.blend(blend);
    const bool for_blend = kind == Kind::solved && b && b->keys.size() > 0;
    const bool solved = kind == Kind::solved && (for_blend || has_solved(info));
    s.keys = for_blend ? b->keys : solved ? ks.solved : data_key_shapes(info);
    s.origin = ks.pca_mean;
    s.lo = ks.lo;
    s.hi = ks.hi;
    s.gain.assign(info.phones.size(), 1.0);
    s.source = for_blend ? "the model's key shapes solved for " + blend
               : solved  ? "the model's solved key shapes"
                         : "the model's phone means";
    return s;
  }
  static bool has_solved(const ModelInfo& info) {
    return info.key_shapes &&
           info.key_shapes->solved.rows() == static_cast<Eigen::Index>(info.phones.size());
  }

  /// Articulation: scale every key's motion about the origin, per channel (#C gains; 1 = as
  /// given). Rendering is linear about the origin, so the frames scale the same way: a jaw gain
  /// of 1.3 opens the open vowels and closes the closures 30% further from the origin pose.
  void articulate(const Eigen::VectorXd& channel_gain) {
    if (channel_gain.size() != static_cast<Eigen::Index>(channels.size()))
      throw DimensionError(source + ": " + std::to_string(channel_gain.size()) +
                           " articulation gains for " + std::to_string(channels.size()) +
                           " channels");
    if (!channel_gain.allFinite() || (channel_gain.array() < 0).any())
      throw OptionError(source + ": articulation gains must be finite and >= 0");
    keys = scale_about(keys, origin, channel_gain);
  }

  /// Clamp frames (absolute values, one per row) to [lo, hi] when the key set has a range.
  template <class Rows>
  void clamp(Rows&& frames) const {
    if (lo.size() == frames.cols()) clamp_rows(frames, lo, hi);
  }

  /// The silence key (phone 0) becomes `pose` (absolute values, #C), e.g. all zeros for the
  /// rig's neutral, and the clamp range grows to keep it.
  void set_rest(const Eigen::VectorXd& pose) {
    if (pose.size() != keys.cols())
      throw DimensionError(source + ": a rest pose of " + std::to_string(pose.size()) +
                           " values for " + std::to_string(keys.cols()) + " channels");
    if (keys.rows() == 0) throw DimensionError(source + ": no silence key to set");
    keys.row(0) = pose.transpose();
    if (lo.size() == pose.size() && hi.size() == pose.size()) {
      lo = lo.cwiseMin(pose);
      hi = hi.cwiseMax(pose);
    }
  }

  /// The row of a phone name (case-insensitive), or nullopt.
  std::optional<PhoneId> phone(std::string_view name) const {
    for (std::size_t p = 0; p < phones.size(); ++p)
      if (detail::equals_ci(phones[p], name)) return static_cast<PhoneId>(p);
    return std::nullopt;
  }

  /// Emphasis for a phone or for every phone of a viseme class of `info` (the model the keys are
  /// for), named as resolve_key_name() reads names. Throws OptionError when the name is neither
  /// or is ambiguous.
  void set_gain(std::string_view name, double g, const ModelInfo& info) {
    if (gain.size() != phones.size()) gain.assign(phones.size(), 1.0);
    const KeyName k = resolve_key_name(name, info);
    if (k.phone) {
      gain[*k.phone] = g;
      return;
    }
    for (std::size_t p = 0; p < info.class_of.size() && p < gain.size(); ++p)
      if (info.class_of[p] == *k.viseme) gain[p] = g;
  }

  /// Phone p's key at one occurrence, about the origin: the key (or the override's values), times
  /// the phone's gain and the override's gain.
  Eigen::VectorXd sample_key(PhoneId p, const KeyOverride* o = nullptr) const {
    if (p >= keys.rows()) throw DimensionError(source + ": phone id beyond the key set");
    Eigen::VectorXd k = keys.row(p).transpose();
    double g = gain.empty() ? 1.0 : gain[p];
    if (o) {
      if (o->values.size() == k.size()) {
        for (Eigen::Index c = 0; c < k.size(); ++c)
          if (!std::isnan(o->values[c])) k[c] = o->values[c];
      } else if (o->values.size() != 0) {
        throw DimensionError("key override for phone " + std::to_string(o->index) + ": " +
                             std::to_string(o->values.size()) + " values for " +
                             std::to_string(k.size()) + " channels");
      }
      g *= o->gain;
    }
    return g * (k - origin);
  }
};

/// Key shapes as meshes, through a blendshape rig: phone p's mesh is
/// neutral + sum_c (key(p, c) - origin(c)) (shape_c - neutral), about the neutral mesh, for the
/// channels the rig has (`names[i]` names `shapes[i]`; channels without a shape are left out and
/// returned in *missing). Rendering these with Renderer gives the same meshes as rendering the
/// channel curves and applying them to the rig, since both are linear. Mesh: #V by 3 Eigen matrix.
template <class Mesh>
std::vector<Mesh> mesh_key_shapes(const KeySet& keys, const Mesh& neutral,
                                  const std::vector<std::string>& names,
                                  const std::vector<Mesh>& shapes,
                                  std::vector<std::string>* missing = nullptr) {
  if (names.size() != shapes.size())
    throw DimensionError("mesh_key_shapes: " + std::to_string(names.size()) + " names for " +
                         std::to_string(shapes.size()) + " shapes");
  std::vector<Mesh> deltas(keys.channels.size());
  std::vector<bool> has(keys.channels.size(), false);
  for (std::size_t c = 0; c < keys.channels.size(); ++c)
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == keys.channels[c]) {
        if (shapes[i].rows() != neutral.rows())
          throw DimensionError("mesh_key_shapes: shape '" + names[i] + "' has " +
                               std::to_string(shapes[i].rows()) + " vertices, the neutral " +
                               std::to_string(neutral.rows()));
        deltas[c] = shapes[i] - neutral;
        has[c] = true;
      }
  if (missing)
    for (std::size_t c = 0; c < has.size(); ++c)
      if (!has[c]) missing->push_back(keys.channels[c]);
  std::vector<Mesh> out;
  for (Eigen::Index p = 0; p < keys.keys.rows(); ++p) {
    Mesh m = Mesh::Zero(neutral.rows(), 3);
    for (std::size_t c = 0; c < has.size(); ++c)
      if (has[c])
        m += static_cast<typename Mesh::Scalar>(keys.keys(p, static_cast<Eigen::Index>(c)) -
                                                keys.origin[static_cast<Eigen::Index>(c)]) *
             deltas[c];
    out.push_back(std::move(m));  // about the neutral: add it back after blending
  }
  return out;
}

}  // namespace coart
