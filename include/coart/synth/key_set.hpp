#pragma once
/// \file key_set.hpp
/// KeySetOf<K>: the key shapes a synthesis blends, one per phone of a model's phone set, as key
/// shapes of any KeyShape type K, each about its origin, with the animator's controls. KeySet is
/// KeySetOf<Eigen::VectorXd>, the key set of channel vectors: its keys are the rows of a matrix
/// over named channels (key_set_of<K>() makes any other K from it by channel name,
/// mesh_key_set() makes meshes through a rig).
///
/// Sources: the model (its data-driven phone means, or the key shapes solved for its blending),
/// a JSON file (io/key_set_json.hpp: phone or viseme -> named channel values), or code. Blending
/// happens about `origin` (the PCA mean for model keys, the neutral face for a file): a weight sum
/// below 1 moves toward it. Controls:
///   - emphasis: `gain[p]` scales phone p's key about the origin (1 = as given, 1.3 = exaggerate);
///   - per-occurrence overrides: `KeyOverrideOf<K>{index, values, gain}` (KeyOverride for
///     channels) replaces (some coefficients of) the key of one phone occurrence of the input,
///     and/or scales it.
///
///     auto keys = coart::KeySet::from_model(model.info, coart::KeySet::Kind::solved);
///     keys.gain[*keys.phone("AA")] = 1.2;
///     Eigen::VectorXd k = keys.sample_key(phone_id, &override);   // about the origin
///     auto mouth = coart::key_set_of<ArkitMouth>(keys);            // a KeySetOf<ArkitMouth>

#include <coart/core/blend_matrix.hpp>
#include <coart/core/concepts.hpp>
#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/model/data_key_shapes.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <Eigen/Core>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace coart {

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

/// Do channels of these names hold blendshape weights, each in [0, 1] with 0 the neutral face?
/// Decided by the names: every one is an ARKit-style blendshape (jaw*, mouth*, cheek*, tongue*,
/// eye*, brow*, nose*, any case) and none is a coordinate, an index or a parameter (a `.` or a
/// digit: `jaw.x`, `mouth12`). So marker and landmark coordinates, PCA coefficients and FLAME
/// parameters (expr*, jaw.*) are not weights.
inline bool blendshape_weight_channels(const std::vector<std::string>& channels) {
  for (const auto& c : channels) {
    bool arkit = false;
    for (const char* prefix : {"jaw", "mouth", "cheek", "tongue", "eye", "brow", "nose"})
      arkit = arkit || detail::starts_with_ci(c, prefix);
    for (char ch : c)
      if (ch == '.' || std::isdigit(static_cast<unsigned char>(ch))) arkit = false;
    if (!arkit) return false;
  }
  return !channels.empty();
}

/// The rules every frame of blendshape weights keeps: each weight in [0, 1], and mouthClose at
/// most jawOpen (ARKit's mouthClose closes the lips against an open jaw: more than the jaw opens
/// pushes the lips through each other). `close` and `jaw` are the columns of mouthClose and
/// jawOpen (-1: none).
struct WeightRules {
  bool weights = false;
  Eigen::Index close = -1, jaw = -1;

  /// Apply the rules to one frame (a row or vector of the channels' values).
  template <class Frame>
  void apply(Frame&& f) const {
    if (!weights) return;
    f = f.cwiseMax(0.0).cwiseMin(1.0);
    if (close >= 0 && jaw >= 0) f[close] = std::min(f[close], f[jaw]);
  }
};

/// The rules for frames over `channels` when `weights` (else none); mouthClose and jawOpen are
/// found by name, ignoring case.
inline WeightRules weight_rules(const std::vector<std::string>& channels, bool weights) {
  WeightRules r;
  r.weights = weights;
  if (!weights) return r;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (detail::equals_ci(channels[c], "mouthClose")) r.close = static_cast<Eigen::Index>(c);
    if (detail::equals_ci(channels[c], "jawOpen")) r.jaw = static_cast<Eigen::Index>(c);
  }
  return r;
}

/// The clamp every frame of a key set keeps, made once (KeySetOf::frame_clamp()) and applied per
/// frame: the range per coefficient (within [0, 1] for blendshape weights, the WeightRules), then
/// mouthClose at most jawOpen. Empty bounds: no range; -1: no such rule.
template <class Scalar>
struct FrameClamp {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> lo, hi;
  Eigen::Index close = -1, jaw = -1;

  /// Clamp one frame: an Eigen column vector (or view) of the key set's coefficients.
  template <class Frame>
  void apply(Frame&& f) const {
    if (lo.size() == f.size() && hi.size() == f.size()) f = f.cwiseMax(lo).cwiseMin(hi);
    if (close >= 0 && jaw >= 0 && close < f.size() && jaw < f.size())
      f[close] = std::min(f[close], f[jaw]);
  }
};

/// Which key shapes a key set takes from a model: the phone means, or the key shapes solved for
/// the model's blending (KeySet::from_model()).
enum class KeyKind { means, solved };

/// How key sets, overrides and animations hold key shapes of type K. In general a sequence is a
/// std::vector<K> and "a key or none" a std::optional<K>. A channel vector (a dynamic Eigen
/// vector, whose channel names the key set or the animation keeps in its `channels`) is stored
/// densely: a sequence as the rows of one matrix (#keys by #channels), and "none" as the empty
/// vector. Generic code reaches both through these functions.
template <class K>
struct KeyStorage {
  static constexpr bool rows = false;  ///< true: a sequence is the rows of a matrix
  using Sequence = std::vector<K>;
  using Optional = std::optional<K>;

  static std::size_t size(const Sequence& s) { return s.size(); }
  /// Key i's coefficients, a read-only or mutable Eigen column-vector view.
  static auto coeffs(const Sequence& s, std::size_t i) { return KeyShapeTraits<K>::coeffs(s[i]); }
  static auto coeffs(Sequence& s, std::size_t i) { return KeyShapeTraits<K>::coeffs(s[i]); }
  /// out = key i (its size too).
  static void get(const Sequence& s, std::size_t i, K& out) { out = s[i]; }
  /// n keys, each a copy of `like` (then filled through coeffs()).
  static void resize(Sequence& s, std::size_t n, const K& like) { s.assign(n, like); }
  /// The number of coefficients of each key: the first key's, or `like`'s when there is none.
  static Eigen::Index width(const Sequence& s, const K& like) {
    return coefficient_count(s.empty() ? like : s.front());
  }

  static bool has(const Optional& o) { return o.has_value(); }
  static auto coeffs(const Optional& o) { return KeyShapeTraits<K>::coeffs(*o); }
  static auto coeffs(Optional& o) { return KeyShapeTraits<K>::coeffs(*o); }
  static void set(Optional& o, const K& k) { o = k; }
};

template <class S>
struct KeyStorage<Eigen::Matrix<S, Eigen::Dynamic, 1>> {
  using K = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  static constexpr bool rows = true;
  using Sequence = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;  ///< one key per row
  using Optional = K;                                                 ///< empty: none

  static std::size_t size(const Sequence& s) { return static_cast<std::size_t>(s.rows()); }
  static auto coeffs(const Sequence& s, std::size_t i) {
    return s.row(static_cast<Eigen::Index>(i)).transpose();
  }
  static auto coeffs(Sequence& s, std::size_t i) {
    return s.row(static_cast<Eigen::Index>(i)).transpose();
  }
  static void get(const Sequence& s, std::size_t i, K& out) { out = coeffs(s, i); }
  static void resize(Sequence& s, std::size_t n, const K& like) {
    s.resize(static_cast<Eigen::Index>(n), like.size());
  }
  static Eigen::Index width(const Sequence& s, const K&) { return s.cols(); }

  static bool has(const Optional& o) { return o.size() != 0; }
  static const K& coeffs(const Optional& o) { return o; }
  static K& coeffs(Optional& o) { return o; }
  static void set(Optional& o, const K& k) { o = k; }
};

/// K names its channels: its type gives their names (Hana structs, KeyShapeTraits with
/// channel_names()), or it is a channel vector, whose names its key set and animation keep in
/// their `channels`. Such frames can be written as curves.
template <class K>
concept NamedChannels = KeyShape<K> &&
    (requires { KeyShapeTraits<K>::channel_names(); } || KeyStorage<K>::rows);

/// One occurrence's override for key shapes of type K: `index` into the input phone sequence;
/// the coefficients of `values` replace the key's (NaN = keep), then `gain` scales it about the
/// origin. KeyOverride is the one of channel vectors: `values` is #C or empty (keep the key).
template <class K>
struct KeyOverrideOf {
  std::size_t index = 0;
  /// none: keep the key; else coefficients of K, NaN = keep
  typename KeyStorage<K>::Optional values{};
  double gain = 1;
};
using KeyOverride = KeyOverrideOf<Eigen::VectorXd>;

/// The key shapes a synthesis blends, of any KeyShape type K: one per phone of a model's phone
/// set, the origin they are blended about, and the animator's controls. The renderer blends
/// `gain * (key - origin)` and adds the origin back, so a weight sum below 1 moves toward the
/// origin whatever K is.
///
/// KeySet is the key set of channel vectors (KeySetOf<Eigen::VectorXd>): the keys are the rows
/// of `phone_keys` (#phones by #C) over the named `channels`. It comes from the model
/// (from_model()), a JSON file (io/key_set_json.hpp) or code; key shapes of other types are made
/// from it (whose controls act first: articulate, set_rest, set_gain):
///   - key_set_of<K>(keys): K's coefficients take the channels of the same name (Hana-adapted
///     structs, any K with channel_names), or all channels in order (Eigen vectors, std::array);
///   - mesh_key_set(keys, neutral, names, shapes): meshes through a blendshape rig.
///
///     auto mouth = coart::key_set_of<ArkitMouth>(coart::KeySet::from_model(model.info));
///     coart::AnimationOf<ArkitMouth> a = coart::synthesize(model, phones, mouth, {.fps = 60});
template <class K>
struct KeySetOf {
  static_assert(KeyShape<K>,
                "coart: KeySetOf<K>: K IS_NOT_A_KEY_SHAPE: make K default-constructible and "
                "copyable, and specialize coart::KeyShapeTraits<K> (Scalar, coeffs, zero_like) "
                "or adapt K with BOOST_HANA_DEFINE_STRUCT using one floating-point member type");
  using Kind = KeyKind;
  using Storage = KeyStorage<K>;

  /// The names of K's coefficients (#C) when known: the channels of a channel vector, the
  /// members of a named K; empty for key shapes that do not name them (meshes).
  std::vector<std::string> channels;
  std::vector<std::string> phones;  ///< the phone set keys follow (the model's), silence first
  /// #phones key shapes, absolute: for channel vectors the rows of a #phones by #C matrix, else a
  /// std::vector<K> (KeyStorage).
  typename Storage::Sequence phone_keys;
  K origin{};                ///< the shape a zero weight sum means
  std::vector<double> gain;  ///< #phones emphasis, 1 = as given
  std::string source;        ///< where the keys came from, for messages
  /// The range every frame is clamped to, per coefficient (none: no clamp): the model's training
  /// range, so that articulated motion does not leave what the capture ever showed. Empty
  /// vectors for channel vectors, std::nullopt otherwise: no range. key_set_of() brings the
  /// channel range along, mesh_key_set() leaves it empty (a channel range has no per-vertex
  /// counterpart), and a caller may set one in K's own terms.
  typename Storage::Optional lo{}, hi{};
  /// Are the coefficients blendshape weights? Then every frame also keeps the WeightRules ([0, 1],
  /// mouthClose <= jawOpen), after every gain. Unset: by the channels' names
  /// (blendshape_weight_channels()).
  std::optional<bool> weights;

  /// The number of phone keys.
  std::size_t size() const { return Storage::size(phone_keys); }

  /// The rules every frame of this key set keeps beside its range.
  WeightRules frame_rules() const {
    return weight_rules(channels, weights.value_or(blendshape_weight_channels(channels)));
  }

  /// The clamp every frame keeps (its range, the frame_rules()), made once for many frames.
  auto frame_clamp() const {
    using Scalar = typename KeyShapeTraits<K>::Scalar;
    FrameClamp<Scalar> c;
    const auto n = coefficient_count(origin);
    const bool range = Storage::has(lo) && Storage::has(hi) && Storage::coeffs(lo).size() == n &&
                       Storage::coeffs(hi).size() == n;
    const WeightRules rules = frame_rules();
    if (range) {
      c.lo = Storage::coeffs(lo);
      c.hi = Storage::coeffs(hi);
    }
    if (rules.weights) {  // blendshape weights: the range within [0, 1]
      if (range) {
        c.lo = c.lo.cwiseMax(Scalar(0)).cwiseMin(Scalar(1));
        c.hi = c.hi.cwiseMax(Scalar(0)).cwiseMin(Scalar(1));
      } else {
        c.lo.setZero(n);
        c.hi.setOnes(n);
      }
      c.close = rules.close;
      c.jaw = rules.jaw;
    }
    return c;
  }

  /// The model's key shapes: phone means, or the solved ones (Kind::solved; falls back to the
  /// means when the model has none, see has_solved()).
  /// With `blend` (a blend_method_name, e.g. "dominance"), Kind::solved takes the key
  /// shapes solved for that blending when the model has them.
  COART_FUNCTION
  static KeySetOf from_model(
      const ModelInfo& info, Kind kind = Kind::solved,
      const std::string& blend = "") requires std::same_as<K, Eigen::VectorXd>;
  static bool has_solved(const ModelInfo& info) {
    return info.key_shapes &&
           info.key_shapes->solved.rows() == static_cast<Eigen::Index>(info.phones.size());
  }

  /// Articulation: scale every key's motion about the origin, per coefficient (#C gains; 1 = as
  /// given). Rendering is linear about the origin, so the frames scale the same way: a jaw gain
  /// of 1.3 opens the open vowels and closes the closures 30% further from the origin pose.
  void articulate(const Eigen::VectorXd& channel_gain) {
    using Scalar = typename KeyShapeTraits<K>::Scalar;
    const auto n =
        channels.empty() ? static_cast<std::size_t>(coefficient_count(origin)) : channels.size();
    if (channel_gain.size() != static_cast<Eigen::Index>(n))
      throw DimensionError(source + ": " + std::to_string(channel_gain.size()) +
                           " articulation gains for " + std::to_string(n) + " channels");
    if (!channel_gain.allFinite() || (channel_gain.array() < 0).any())
      throw OptionError(source + ": articulation gains must be finite and >= 0");
    const auto o = KeyShapeTraits<K>::coeffs(origin);
    if (o.size() != channel_gain.size() || Storage::width(phone_keys, origin) != o.size())
      throw DimensionError("scale: the origin, the gains and the rows differ in width");
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> g = channel_gain.template cast<Scalar>();
    for (std::size_t p = 0; p < size(); ++p) {
      auto k = Storage::coeffs(phone_keys, p);
      k = (k - o).cwiseProduct(g) + o;
    }
  }

  /// Clamp a frame (absolute values) to the range when the key set has one, and to the
  /// frame_rules() of blendshape weights. For many frames, frame_clamp() once and apply() each.
  void clamp(K& frame) const { frame_clamp().apply(KeyShapeTraits<K>::coeffs(frame)); }

  /// Channel vectors: clamp frames given as the rows of a matrix (#frames by #C).
  template <class Rows>
  requires(Storage::rows &&
           !std::same_as<std::remove_cvref_t<Rows>, K>) void clamp(Rows&& frames) const {
    const auto c = frame_clamp();
    for (Eigen::Index r = 0; r < frames.rows(); ++r) c.apply(frames.row(r).transpose());
  }

  /// The silence key (phone 0) becomes `pose` (absolute values, #C), e.g. all zeros for the
  /// rig's neutral, and the clamp range grows to keep it.
  void set_rest(const K& pose) {
    const auto n = coefficient_count(pose), width = Storage::width(phone_keys, origin);
    if (n != width)
      throw DimensionError(source + ": a rest pose of " + std::to_string(n) + " values for " +
                           std::to_string(width) + " channels");
    if (size() == 0) throw DimensionError(source + ": no silence key to set");
    const auto v = KeyShapeTraits<K>::coeffs(pose);
    Storage::coeffs(phone_keys, 0) = v;
    if (Storage::has(lo) && Storage::has(hi) && Storage::coeffs(lo).size() == n &&
        Storage::coeffs(hi).size() == n) {
      Storage::coeffs(lo) = Storage::coeffs(lo).cwiseMin(v);
      Storage::coeffs(hi) = Storage::coeffs(hi).cwiseMax(v);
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

  /// Phone p's key at one occurrence, about the origin, into `out`: the key (or the override's
  /// values), times the phone's gain and the override's gain.
  void sample_key(PhoneId p, const KeyOverrideOf<K>* o, K& out) const {
    using T = KeyShapeTraits<K>;
    using Scalar = typename T::Scalar;
    if (p >= size()) throw DimensionError(source + ": phone id beyond the key set");
    Storage::get(phone_keys, p, out);
    auto k = T::coeffs(out);
    double g = gain.empty() ? 1.0 : gain[p];
    if (o) {
      if (Storage::has(o->values)) {
        const auto v = Storage::coeffs(o->values);
        if (v.size() != k.size())
          throw DimensionError("key override for phone " + std::to_string(o->index) + ": " +
                               std::to_string(v.size()) + " values for " +
                               std::to_string(k.size()) + " channels");
        for (Eigen::Index c = 0; c < k.size(); ++c)
          if (!std::isnan(v[c])) k[c] = v[c];
      }
      g *= o->gain;
    }
    k = static_cast<Scalar>(g) * (k - T::coeffs(origin));
  }
  /// The same, returned.
  K sample_key(PhoneId p, const KeyOverrideOf<K>* o = nullptr) const {
    K out = origin;
    sample_key(p, o, out);
    return out;
  }
};

/// The key set of channel vectors: #C named channels, the keys the rows of `phone_keys`.
using KeySet = KeySetOf<Eigen::VectorXd>;

namespace detail {
template <class K>
concept EigenDynamicVector = requires {
  typename K::PlainObject;
}
&&std::same_as<K, typename K::PlainObject>&& K::ColsAtCompileTime == 1 &&
    K::RowsAtCompileTime == Eigen::Dynamic;

/// Fills a KeySetOf<K> from a channel-space KeySet; K's coefficients take channels `from[i]`
/// (-1: none, zero everywhere). Whether they are blendshape weights is the channel set's.
template <class K>
KeySetOf<K> map_key_set(const KeySet& keys, const K& like, const std::vector<int>& from) {
  using T = KeyShapeTraits<K>;
  using S = KeyStorage<K>;
  using Scalar = typename T::Scalar;
  KeySetOf<K> s;
  s.phones = keys.phones;
  s.gain = keys.gain;
  s.source = keys.source;
  auto fill = [&](auto&& row, auto&& c) {
    for (Eigen::Index i = 0; i < c.size(); ++i)
      if (from[static_cast<std::size_t>(i)] >= 0)
        c[i] = static_cast<Scalar>(row(from[static_cast<std::size_t>(i)]));
  };
  auto make = [&](auto&& row) {
    K k = T::zero_like(like);
    fill(row, T::coeffs(k));
    return k;
  };
  if (keys.origin.size() != static_cast<Eigen::Index>(keys.channels.size()) ||
      keys.phone_keys.cols() != keys.origin.size())
    throw DimensionError(keys.source + ": " + std::to_string(keys.phone_keys.cols()) +
                         " key columns and an origin of " + std::to_string(keys.origin.size()) +
                         " for " + std::to_string(keys.channels.size()) + " channels");
  S::resize(s.phone_keys, keys.size(), T::zero_like(like));
  for (std::size_t p = 0; p < keys.size(); ++p) {
    auto c = S::coeffs(s.phone_keys, p);
    c.setZero();
    fill([&](int ch) { return keys.phone_keys(static_cast<Eigen::Index>(p), ch); }, c);
  }
  s.origin = make([&](int c) { return keys.origin[c]; });
  if (keys.lo.size() == keys.origin.size() && keys.hi.size() == keys.origin.size()) {
    S::set(s.lo, make([&](int c) { return keys.lo[c]; }));
    S::set(s.hi, make([&](int c) { return keys.hi[c]; }));
  }
  s.weights = keys.frame_rules().weights;
  return s;
}
}  // namespace detail

namespace detail {
/// Which channel each coefficient of K takes (key_set_of()): `from[i]` (-1: none), K's zero
/// shape of the right size, and whether K names its coefficients.
template <class K>
struct ChannelMap {
  std::vector<int> from;
  K like;
  bool named = false;
};

template <class K>
ChannelMap<K> channel_map(const KeySet& keys, std::vector<std::string>* missing) {
  const auto n = keys.channels.size();
  const auto names = channel_names<K>();
  auto in_order = [n] {
    std::vector<int> from;
    for (std::size_t c = 0; c < n; ++c) from.push_back(static_cast<int>(c));
    return from;
  };
  if constexpr (EigenDynamicVector<K>) {
    return {in_order(), K(K::Zero(static_cast<Eigen::Index>(n))), false};
  } else {
    const K like = KeyShapeTraits<K>::zero_like(K{});
    const auto size = static_cast<std::size_t>(coefficient_count(like));
    if (names.empty()) {
      if (size != n)
        throw DimensionError(keys.source + ": " + std::to_string(n) + " channels for a key " +
                             "shape type of " + std::to_string(size) + " coefficients");
      return {in_order(), like, false};
    }
    std::vector<int> from;
    std::vector<std::string> absent;
    for (std::size_t i = 0; i < size; ++i) {
      int c = -1;
      for (std::size_t j = 0; j < n && i < names.size(); ++j)
        if (keys.channels[j] == names[i]) c = static_cast<int>(j);
      if (c < 0) absent.emplace_back(i < names.size() ? names[i] : std::string_view("?"));
      from.push_back(c);
    }
    if (!absent.empty() && !missing) {
      std::string list, have;
      for (const auto& a : absent) list += (list.empty() ? "'" : ", '") + a + "'";
      for (const auto& c : keys.channels) have += (have.empty() ? "" : " ") + c;
      throw OptionError(keys.source + " has no channel for the key shape member" +
                        (absent.size() > 1 ? "s " : " ") + list + " (its channels: " + have +
                        "); pass a `missing` list to leave them at 0");
    }
    if (missing) missing->insert(missing->end(), absent.begin(), absent.end());
    return {std::move(from), like, true};
  }
}
}  // namespace detail

/// The key set as key shapes of type K, read from the channels by name:
///   - K with channel names (Hana-adapted structs, or KeyShapeTraits<K>::channel_names()): each
///     coefficient takes the channel of its name (`jawOpen` <- channel "jawOpen"). A member with
///     no such channel throws OptionError naming it, unless `missing` is given: then it stays 0
///     and its name is appended to *missing;
///   - Eigen vectors of dynamic size: all channels, in order (the channel names are kept);
///     KeySet itself (K = Eigen::VectorXd) is returned as it is;
///   - other fixed-size K (std::array, Eigen fixed vectors): all channels in order; the sizes
///     must agree (DimensionError).
/// Channels K does not name are left out; the range (KeySet::lo, hi) and whether the channels
/// are blendshape weights come along.
template <class K>
KeySetOf<K> key_set_of(const KeySet& keys, std::vector<std::string>* missing = nullptr) {
  static_assert(KeyShape<K>,
                "coart: key_set_of<K>: K IS_NOT_A_KEY_SHAPE: make K default-constructible and "
                "copyable, and specialize coart::KeyShapeTraits<K> (Scalar, coeffs, zero_like, "
                "channel_names) or adapt K with BOOST_HANA_DEFINE_STRUCT using one floating-point "
                "member type");
  if constexpr (std::same_as<K, Eigen::VectorXd>) {
    return keys;
  } else {
    const detail::ChannelMap<K> map = detail::channel_map<K>(keys, missing);
    KeySetOf<K> s = detail::map_key_set(keys, map.like, map.from);
    if (map.named) {
      const auto names = channel_names<K>();
      s.channels.assign(names.begin(), names.end());
    } else {
      s.channels = keys.channels;
    }
    return s;
  }
}

/// Channel-space overrides (KeyOverride, over `keys.channels`) as overrides of the key set
/// key_set_of<K>(keys): each coefficient of K takes its channel's value (NaN = keep, and a
/// coefficient without a channel keeps the key); index and gain are kept. Values of another
/// size than the channels throw DimensionError (for dynamic Eigen vectors, when sampled).
///
///     auto mouth = coart::key_set_of<ArkitMouth>(file.key_set);
///     auto ov = coart::key_overrides_of<ArkitMouth>(file.key_set, file.overrides);
///     auto a = coart::synthesize(model, phones, mouth, {}, ov);
template <class K>
std::vector<KeyOverrideOf<K>> key_overrides_of(const KeySet& keys,
                                               std::span<const KeyOverride> overrides) {
  static_assert(KeyShape<K>,
                "coart: key_overrides_of<K>: K IS_NOT_A_KEY_SHAPE: make K default-constructible "
                "and copyable, and specialize coart::KeyShapeTraits<K> (Scalar, coeffs, "
                "zero_like, channel_names)");
  using T = KeyShapeTraits<K>;
  using Scalar = typename T::Scalar;
  std::vector<KeyOverrideOf<K>> out;
  if (overrides.empty()) return out;
  if constexpr (detail::EigenDynamicVector<K>) {
    for (const auto& o : overrides)
      out.push_back({o.index, o.values.template cast<Scalar>(), o.gain});
  } else {
    std::vector<std::string> absent;  // coefficients without a channel keep the key
    const detail::ChannelMap<K> map = detail::channel_map<K>(keys, &absent);
    for (const auto& o : overrides) {
      KeyOverrideOf<K> k{o.index, std::nullopt, o.gain};
      if (o.values.size()) {
        if (o.values.size() != static_cast<Eigen::Index>(keys.channels.size()))
          throw DimensionError("key override for phone " + std::to_string(o.index) + ": " +
                               std::to_string(o.values.size()) + " values for " +
                               std::to_string(keys.channels.size()) + " channels");
        K v = map.like;
        auto c = T::coeffs(v);
        for (Eigen::Index i = 0; i < c.size(); ++i) {
          const int ch = map.from[static_cast<std::size_t>(i)];
          c[i] = ch >= 0 ? static_cast<Scalar>(o.values[ch])
                         : std::numeric_limits<Scalar>::quiet_NaN();
        }
        k.values = std::move(v);
      }
      out.push_back(std::move(k));
    }
  }
  return out;
}

namespace detail {
/// Phone p's mesh minus the neutral: sum_c (key(p, c) - origin(c)) (shape_c - neutral).
template <class Mesh>
std::vector<Mesh> mesh_deltas(const KeySet& keys, const Mesh& neutral,
                              const std::vector<std::string>& names,
                              const std::vector<Mesh>& shapes, std::vector<std::string>* missing) {
  static_assert(KeyShape<Mesh>,
                "coart: mesh_key_set: Mesh IS_NOT_A_KEY_SHAPE: make Mesh default-constructible "
                "and copyable, and specialize coart::KeyShapeTraits<Mesh> (Scalar, coeffs, "
                "zero_like)");
  using T = KeyShapeTraits<Mesh>;
  using Scalar = typename T::Scalar;
  if (names.size() != shapes.size())
    throw DimensionError("mesh_key_set: " + std::to_string(names.size()) + " names for " +
                         std::to_string(shapes.size()) + " shapes");
  if (keys.origin.size() != keys.phone_keys.cols())
    throw DimensionError(keys.source + ": an origin of " + std::to_string(keys.origin.size()) +
                         " values for " + std::to_string(keys.phone_keys.cols()) + " key columns");
  const auto size = T::coeffs(neutral).size();
  std::vector<Mesh> deltas(keys.channels.size(), T::zero_like(neutral));
  std::vector<bool> has(keys.channels.size(), false);
  for (std::size_t c = 0; c < keys.channels.size(); ++c)
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == keys.channels[c]) {
        if (T::coeffs(shapes[i]).size() != size)
          throw DimensionError("mesh_key_set: shape '" + names[i] + "' has " +
                               std::to_string(T::coeffs(shapes[i]).size()) +
                               " coordinates, the neutral " + std::to_string(size));
        T::coeffs(deltas[c]) = T::coeffs(shapes[i]) - T::coeffs(neutral);
        has[c] = true;
      }
  if (missing)
    for (std::size_t c = 0; c < has.size(); ++c)
      if (!has[c]) missing->push_back(keys.channels[c]);
  std::vector<Mesh> out;
  for (Eigen::Index p = 0; p < keys.phone_keys.rows(); ++p) {
    Mesh m = T::zero_like(neutral);
    auto v = T::coeffs(m);
    for (std::size_t c = 0; c < has.size(); ++c)
      if (has[c])
        v += static_cast<Scalar>(keys.phone_keys(p, static_cast<Eigen::Index>(c)) -
                                 keys.origin[static_cast<Eigen::Index>(c)]) *
             T::coeffs(deltas[c]);
    out.push_back(std::move(m));
  }
  return out;
}
}  // namespace detail

/// Key shapes as meshes, through a blendshape rig: phone p's mesh is
/// neutral + sum_c (key(p, c) - origin(c)) (shape_c - neutral), and the set's origin is the
/// neutral, for the channels the rig has (`names[i]` names `shapes[i]`; channels without a shape
/// are left out and returned in *missing). Mesh: any KeyShape, e.g. a #V by 3 Eigen matrix or a
/// struct of vertex positions with KeyShapeTraits; every shape has the neutral's size
/// (DimensionError). Rendering the set gives the same meshes as applying the rendered channel
/// curves to the rig, since both are linear, except where the channel range (KeySet::lo, hi)
/// clamps a channel frame: that range has no mesh counterpart, so mesh frames are not clamped.
template <class Mesh>
KeySetOf<Mesh> mesh_key_set(const KeySet& keys, const Mesh& neutral,
                            const std::vector<std::string>& names, const std::vector<Mesh>& shapes,
                            std::vector<std::string>* missing = nullptr) {
  using T = KeyShapeTraits<Mesh>;
  KeySetOf<Mesh> s;
  s.phones = keys.phones;
  s.gain = keys.gain;
  s.source = keys.source + " on a rig";
  s.origin = neutral;
  s.weights = false;  // vertices, not weights
  std::vector<Mesh> deltas = detail::mesh_deltas(keys, neutral, names, shapes, missing);
  KeyStorage<Mesh>::resize(s.phone_keys, deltas.size(), neutral);
  for (std::size_t p = 0; p < deltas.size(); ++p)
    KeyStorage<Mesh>::coeffs(s.phone_keys, p) = T::coeffs(deltas[p]) + T::coeffs(neutral);
  return s;
}

/// The same meshes minus the neutral, one per phone (#phones), for code that blends them itself;
/// mesh_key_set() gives the key set that synthesize() and StreamOf take.
template <class Mesh>
std::vector<Mesh> mesh_key_shapes(const KeySet& keys, const Mesh& neutral,
                                  const std::vector<std::string>& names,
                                  const std::vector<Mesh>& shapes,
                                  std::vector<std::string>* missing = nullptr) {
  return detail::mesh_deltas(keys, neutral, names, shapes, missing);
}

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/synth/key_set.cpp>
#endif
