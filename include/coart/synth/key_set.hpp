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

struct KeySet {
  enum class Kind { means, solved };

  std::vector<std::string> channels;  ///< #C
  std::vector<std::string> phones;    ///< the phone set rows follow (the model's), silence first
  Eigen::MatrixXd keys;               ///< #phones by #C, absolute channel values
  Eigen::VectorXd origin;             ///< #C, the face a zero weight sum means
  std::vector<double> gain;           ///< #phones emphasis, 1 = as given
  std::string source;                 ///< where the keys came from, for messages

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

  /// The row of a phone name (case-insensitive), or nullopt.
  std::optional<PhoneId> phone(std::string_view name) const {
    for (std::size_t p = 0; p < phones.size(); ++p)
      if (detail::equals_ci(phones[p], name)) return static_cast<PhoneId>(p);
    return std::nullopt;
  }

  /// Emphasis for a phone (by name) or for every phone of a viseme class of `info` (the model
  /// the keys are for); false when `name` is neither.
  bool set_gain(std::string_view name, double g, const ModelInfo& info) {
    if (gain.size() != phones.size()) gain.assign(phones.size(), 1.0);
    if (auto p = phone(name)) {
      gain[*p] = g;
      return true;
    }
    for (std::size_t c = 0; c < info.classes.size(); ++c)
      if (detail::equals_ci(info.classes[c], name)) {
        for (std::size_t p = 0; p < info.class_of.size() && p < gain.size(); ++p)
          if (info.class_of[p] == c) gain[p] = g;
        return true;
      }
    return false;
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
