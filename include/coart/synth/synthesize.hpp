#pragma once
/// \file synthesize.hpp
/// Timed phones + a model + a key-shape set -> an animation: channel frames at a frame rate and
/// the sparse blend weights behind each frame. The whole pipeline of the paper's synthesis
/// (sec. 6) in one call; synth/stream.hpp does the same one phone at a time.
///
/// Samples are the phone midpoints (plus `lag`); the planner covers them with the cheapest
/// n-gram segments (synth/planner.hpp); each frame blends its segment's keys (synth/render.hpp)
/// about the key set's origin. Before the first and after the last sample the silence key (the
/// key set's phone 0) is held.
///
///     auto keys = coart::KeySet::from_model(model.info);
///     coart::Animation a = coart::synthesize(model, phones, keys, {.fps = 60});
///     coart::write_motion("out.csv", a.track());
///
/// One function for every key-shape type K: the key set is a KeySetOf<K> (synth/key_set.hpp) and
/// the result an AnimationOf<K>; KeySet and Animation are those of channel vectors. The first
/// argument is the model, or a Planner of your own (a cost policy, a segment type).
///
///     auto mouth = coart::key_set_of<ArkitMouth>(keys);      // members <- channels by name
///     coart::AnimationOf<ArkitMouth> m = coart::synthesize(model, phones, mouth, {.fps = 60});
///     float jaw = m.frames[0].jawOpen;

#include <coart/core/motion_track.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/model/midpoint_samples.hpp>
#include <coart/phone/alignment.hpp>
#include <coart/synth/key_set.hpp>
#include <coart/synth/render.hpp>
#include <coart/synth/sample_keys.hpp>

#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace coart {

/// The most frames synthesize() makes unless SynthOptions::max_frames says otherwise: 4.6 hours
/// at 60 fps. A longer input is refused before anything is allocated.
inline constexpr std::size_t default_max_frames = 1'000'000;

struct SynthOptions {
  double fps = 60;
  std::size_t max_frames = default_max_frames;  ///< refuse a longer animation (OptionError)
  /// Seconds added to every sample time. The model's own lag (ModelInfo::lag) is how far its
  /// training motion trailed its alignment; 0 keeps the mouth on the phone midpoints.
  double lag = 0;
  PlanOptions plan{};
  double start = 0;                                       ///< first frame time (s)
  double end = std::numeric_limits<double>::quiet_NaN();  ///< last frame time; NaN = last phone end
  /// Blend by dominance (model/dominance.hpp, e.g. the model's learned "dominance" blend) instead
  /// of the planned n-gram curves. Offline only (Stream plans n-grams).
  std::optional<Dominance> dominance{};
};

namespace detail {
/// Where an animation keeps its frames: one K each ...
template <class K, bool Rows = KeyStorage<K>::rows>
struct AnimationFrames {
  std::vector<K> frames;  ///< #frames
};
/// ... or, for channel vectors, the rows of one matrix.
template <class K>
struct AnimationFrames<K, true> {
  typename KeyStorage<K>::Sequence values;  ///< #frames by #C
};
}  // namespace detail

/// An animation of key shapes of type K (synthesize()): its frames (`frames`, one K each; for
/// channel vectors `values`, #frames by #C, the Animation), their times, and the sparse blend
/// weights behind each frame.
template <class K>
struct AnimationOf : detail::AnimationFrames<K> {
  double fps = 60;
  /// The names of K's coefficients when known (the key set's `channels`), else empty.
  std::vector<std::string> channels;
  std::vector<double> times;  ///< #frames
  /// Frame f's weights are weights[weight_begin[f] .. weight_begin[f + 1]) (CSR); a frame with
  /// none holds the silence key. Overridden values are not expressible as weights.
  std::vector<std::uint32_t> weight_begin;
  std::vector<KeyWeight> weights;
  std::array<double, 4> coverage{};  ///< exact, class, pooled, linear fractions of segments
  std::size_t samples = 0;

  /// Channel vectors: as a MotionTrack, for io/write.hpp (CSV, JSON). For any K,
  /// learn/track_of.hpp's track_of(animation).
  MotionTrack track(std::string source = "coart synth") const requires KeyStorage<K>::rows {
    MotionTrack t;
    t.times = times;
    t.values = this->values.template cast<double>();
    t.channels = channels;
    t.rate = fps;
    t.source = std::move(source);
    t.format = "coart animation";
    return t;
  }
};

/// The animation of channel vectors: `values` is #frames by #C over `channels`.
using Animation = AnimationOf<Eigen::VectorXd>;

/// The animation of a K that names its channels as the Animation of those channels (a copy; K's
/// coefficients in double), for code and writers that take channel curves.
template <NamedChannels K>
Animation channel_animation(const AnimationOf<K>& a) {
  if constexpr (std::same_as<K, Eigen::VectorXd>) {
    return a;
  } else {
    Animation c;
    c.fps = a.fps;
    c.times = a.times;
    c.weight_begin = a.weight_begin;
    c.weights = a.weights;
    c.coverage = a.coverage;
    c.samples = a.samples;
    c.channels = a.channels;
    if constexpr (KeyStorage<K>::rows) {
      c.values = a.values.template cast<double>();
    } else {
      if (c.channels.empty()) {
        const auto names = channel_names<K>();
        c.channels.assign(names.begin(), names.end());
      }
      const auto n = static_cast<Eigen::Index>(c.channels.size());
      c.values.resize(static_cast<Eigen::Index>(a.frames.size()), n);
      for (std::size_t f = 0; f < a.frames.size(); ++f) {
        const auto v = KeyShapeTraits<K>::coeffs(a.frames[f]);
        if (v.size() != n)
          throw DimensionError("animation: frame " + std::to_string(f) + " has " +
                               std::to_string(v.size()) + " coefficients for " + std::to_string(n) +
                               " channels");
        c.values.row(static_cast<Eigen::Index>(f)) = v.template cast<double>().transpose();
      }
    }
    return c;
  }
}

namespace detail {

/// The samples of a synthesis (times, durations) and their keys about the origin, filled phone
/// by phone; shared by synthesize() and Stream so that both render the same frames.
template <class K>
class SynthSamples {
 public:
  template <class M>
  SynthSamples(const M& model, const KeySetOf<K>& set, const SynthOptions& o,
               std::span<const KeyOverrideOf<K>> overrides)
      : keys(checked(model, set, o)), o_(o), overrides_(overrides) {}

  /// Add the phone at input position `index` as the next sample.
  void add(const TimedPhone& p, std::size_t index) {
    if (!std::isfinite(p.start) || !std::isfinite(p.end) || p.end < p.start)
      throw OptionError("phone " + std::to_string(index) + " ('" + p.label + "'): bad times");
    const double t = midpoint_sample_time(p, o_.lag);
    if (!times.empty() && t < times.back())
      throw OptionError("phone " + std::to_string(index) + " ('" + p.label +
                        "') starts before the one before it: phones must come in time order");
    if (p.id >= keys.key_set().size())
      throw DimensionError("phone " + std::to_string(index) + " ('" + p.label +
                           "') is outside the model's phone set");
    const KeyOverrideOf<K>* ov = nullptr;
    for (const auto& o : overrides_)
      if (o.index == index) ov = &o;
    keys.add(p.id, ov);
    times.push_back(t);
    phones.push_back(p.id);
    durations.push_back(p.end - p.start);
  }

  std::vector<double> times;
  std::vector<PhoneId> phones;
  std::vector<double> durations;
  SampleKeys<K> keys;

 private:
  template <class M>
  static const KeySetOf<K>& checked(const M& model, const KeySetOf<K>& set, const SynthOptions& o) {
    if (set.size() != model.info.phones.size())
      throw DimensionError(set.source + ": " + std::to_string(set.size()) +
                           " key shapes for the model's " +
                           std::to_string(model.info.phones.size()) + " phones");
    if (!(o.fps > 0) || !std::isfinite(o.fps)) throw OptionError("synthesis: fps must be > 0");
    return set;
  }
  SynthOptions o_;
  std::span<const KeyOverrideOf<K>> overrides_;
};

/// Frames from start to end at fps; OptionError past `max` (checked in double, before the cast).
inline std::size_t frame_count(double start, double end, double fps,
                               std::size_t max = std::numeric_limits<std::uint32_t>::max()) {
  if (!(end >= start)) return 0;
  const double n = std::floor((end - start) * fps + 1e-9) + 1;
  if (!(n <= static_cast<double>(max)))
    throw OptionError("the animation would have " + format_number(n) + " frames (" +
                      format_number(end - start) + " s at " + format_number(fps) +
                      " fps), more than the limit of " + std::to_string(max));
  return static_cast<std::size_t>(n);
}

/// Where synthesis writes its frames: in place, one K each ...
template <class K, bool Rows = KeyStorage<K>::rows>
struct FrameWriter {
  AnimationOf<K>& a;
  void reserve(std::size_t n, const K& like) { a.frames.assign(n, like); }
  K& at(std::size_t f) { return a.frames[f]; }
  void done(std::size_t) {}
};
/// ... or, for channel vectors, into one frame copied to its row of `values`.
template <class K>
struct FrameWriter<K, true> {
  AnimationOf<K>& a;
  K frame{};
  void reserve(std::size_t n, const K& like) {
    a.values.resize(static_cast<Eigen::Index>(n), like.size());
    frame = like;
  }
  K& at(std::size_t) { return frame; }
  void done(std::size_t f) { a.values.row(static_cast<Eigen::Index>(f)) = frame.transpose(); }
};

/// synthesize() by dominance blending: inside the samples' span each frame blends every sample
/// within the dominance window; outside it the silence key is held.
template <class M, class K, class A, class Into>
void synthesize_dominance(const M& model, const SynthSamples<K>& s, const PhoneSequence& phones,
                          const SynthOptions& o, A& a, Into into) {
  const Dominance& d = *o.dominance;
  d.validate(std::max<std::size_t>(model.info.classes.size(), 1), "synthesis: dominance");
  const DominanceSamples ds =
      dominance_samples(s.times, s.durations, s.phones, model.info.phones, model.info.class_of);
  a.fps = o.fps;
  a.samples = s.times.size();
  const double end = std::isnan(o.end) ? phones.end() : o.end;
  const std::size_t n = frame_count(o.start, end, o.fps, o.max_frames);
  into.reserve(n, s.keys.key_set().origin);
  for (std::size_t f = 0; f < n; ++f) a.times.push_back(o.start + static_cast<double>(f) / o.fps);
  const BlendMatrix w = d.blend(ds, a.times);
  for (std::size_t f = 0; f < n; ++f) {
    a.weight_begin.push_back(static_cast<std::uint32_t>(a.weights.size()));
    K& out = into.at(f);
    if (a.times[f] < s.times.front() || a.times[f] > s.times.back()) {
      s.keys.silence(out);
    } else {
      const std::size_t b = w.row_start[f], e = w.row_start[f + 1];
      const std::span<const std::uint32_t> sample(w.sample.data() + b, e - b);
      const std::span<const double> weight(w.weight.data() + b, e - b);
      s.keys.frame(sample, weight, out);
      s.keys.weights(sample, weight, a.weights);
    }
    into.done(f);
  }
  a.weight_begin.push_back(static_cast<std::uint32_t>(a.weights.size()));
}

/// synthesize() by a plan of `planner`.
template <class M, class Policy, class S, class K, class A, class Into>
void synthesize_planned(Planner<M, Policy, S>& planner, const SynthSamples<K>& s,
                        const PhoneSequence& phones, const SynthOptions& o, A& a, Into into) {
  using P = typename Planner<M, Policy, S>::PlanType;
  const auto plan = planner.plan(s.times, s.phones);
  a.fps = o.fps;
  a.samples = s.times.size();
  if constexpr (requires { plan.coverage(); }) a.coverage = plan.coverage();
  const double end = std::isnan(o.end) ? phones.end() : o.end;
  const std::size_t n = detail::frame_count(o.start, end, o.fps, o.max_frames);
  into.reserve(n, s.keys.key_set().origin);
  Renderer<P> renderer;
  for (std::size_t f = 0; f < n; ++f) {
    const double t = o.start + static_cast<double>(f) / o.fps;
    a.times.push_back(t);
    const auto b = renderer.weights(plan, t);  // once per frame, for the values and the weights
    s.keys.frame(b, into.at(f));
    into.done(f);
    a.weight_begin.push_back(static_cast<std::uint32_t>(a.weights.size()));
    s.keys.weights(b, a.weights);
  }
  a.weight_begin.push_back(static_cast<std::uint32_t>(a.weights.size()));
}

/// The input checks of synthesize(), before anything else.
template <class Override>
void check_synthesis_input(const PhoneSequence& phones, const std::string& source,
                           std::span<const Override> overrides) {
  if (phones.empty()) throw OptionError(phones.source + ": no phones to synthesize");
  for (const auto& ov : overrides)
    if (ov.index >= phones.phones.size())
      throw OptionError(source + ": a key override for phone index " + std::to_string(ov.index) +
                        ", but " + phones.source + " has " + std::to_string(phones.phones.size()) +
                        " phones");
}

/// synthesize() with `planner` (made from o.plan when null): the one body behind it.
template <class M, class Policy, class S, class K>
AnimationOf<K> synthesize_with(const M& model, Planner<M, Policy, S>* planner,
                               const PhoneSequence& phones, const KeySetOf<K>& keys,
                               const SynthOptions& o, std::span<const KeyOverrideOf<K>> overrides) {
  check_synthesis_input(phones, keys.source, overrides);
  AnimationOf<K> a;
  a.channels = keys.channels;
  FrameWriter<K> into{a};
  SynthSamples<K> s(model, keys, o, overrides);
  for (std::size_t i = 0; i < phones.phones.size(); ++i) s.add(phones.phones[i], i);
  if (o.dominance)
    synthesize_dominance(model, s, phones, o, a, into);
  else if (planner)
    synthesize_planned(*planner, s, phones, o, a, into);
  else {
    Planner<M> own(model, o.plan);
    synthesize_planned(own, s, phones, o, a, into);
  }
  return a;
}

/// synthesize() with the model's own planner (made from o.plan): what the library compiles for
/// its model types (the planner's type is not named here, so that declaring those instances
/// costs a translation unit nothing).
template <class M, class K>
AnimationOf<K> synthesize_model(const M& model, const PhoneSequence& phones,
                                const KeySetOf<K>& keys, const SynthOptions& o,
                                std::span<const KeyOverrideOf<K>> overrides) {
  return synthesize_with(model, static_cast<Planner<M>*>(nullptr), phones, keys, o, overrides);
}

template <class T>
inline constexpr bool is_planner = false;
template <class M, class Policy, class S>
inline constexpr bool is_planner<Planner<M, Policy, S>> = true;
/// What synthesize() plans with: a model (anything with `info`) or a Planner.
template <class B>
concept ModelOrPlanner = is_planner<std::remove_cvref_t<B>> ||
    requires(const std::remove_cvref_t<B>& m) {
  m.info;
};
}  // namespace detail

/// The offline synthesis of a whole phone sequence into key shapes of the key set's type K:
/// channel vectors for a KeySet (an Animation over its channels), a Hana struct of ARKit
/// weights, a mesh, ... (key_set_of<K>(), mesh_key_set()), all blended about the key set's
/// origin the same way. `by` is the model, or a Planner of your own (a cost policy, a segment
/// type: synth/planner.hpp; `o.plan` is then not used, the planner's policy is). `overrides`
/// replace or scale the keys of single phone occurrences (KeyOverrideOf<K>).
template <detail::ModelOrPlanner By, class K>
AnimationOf<K> synthesize(By&& by, const PhoneSequence& phones, const KeySetOf<K>& keys,
                          const SynthOptions& o = {},
                          std::span<const KeyOverrideOf<std::type_identity_t<K>>> overrides = {}) {
  using B = std::remove_cvref_t<By>;
  if constexpr (detail::is_planner<B>) {
    return detail::synthesize_with(by.model(), &by, phones, keys, o, overrides);
  } else {
    return detail::synthesize_model(static_cast<const B&>(by), phones, keys, o, overrides);
  }
}

#ifdef COART_PRECOMPILED
// Compiled once, in coart::precompiled (synth/synthesize.cpp; core/precompiled.hpp).
#define COART_DETAIL_INSTANCES(D, N)                                             \
  extern template Animation detail::synthesize_model(                            \
      const Model<Degree<D>, MaxOrder<N>>&, const PhoneSequence&, const KeySet&, \
      const SynthOptions&, std::span<const KeyOverride>);
COART_MODEL_GRID(COART_DETAIL_INSTANCES)
#undef COART_DETAIL_INSTANCES
#endif
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/synth/synthesize.cpp>
#endif
