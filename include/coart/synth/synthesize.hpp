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

#include <coart/phone/alignment.hpp>
#include <coart/prep/motion_track.hpp>
#include <coart/synth/key_set.hpp>
#include <coart/synth/render.hpp>

#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <span>
#include <string>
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

/// One blend weight of a frame: the key of `phone` (the key set's row) times `weight` (gains
/// included), about the origin.
struct KeyWeight {
  PhoneId phone = 0;
  float weight = 0;
};

struct Animation {
  double fps = 60;
  std::vector<std::string> channels;
  std::vector<double> times;  ///< #frames
  Eigen::MatrixXd values;     ///< #frames by #C
  /// Frame f's weights are weights[weight_begin[f] .. weight_begin[f + 1]) (CSR); a frame with
  /// none holds the silence key. Overridden channel values are not expressible as weights.
  std::vector<std::uint32_t> weight_begin;
  std::vector<KeyWeight> weights;
  std::array<double, 4> coverage{};  ///< exact, class, pooled, linear fractions of segments
  std::size_t samples = 0;

  /// As a MotionTrack, for io/write.hpp (CSV, JSON).
  MotionTrack track(std::string source = "coart synth") const {
    MotionTrack t;
    t.times = times;
    t.values = values;
    t.channels = channels;
    t.rate = fps;
    t.source = std::move(source);
    t.format = "coart animation";
    return t;
  }
};

namespace detail {

/// The samples of a synthesis and their keys about the origin, filled phone by phone; shared by
/// synthesize() and Stream so that both render the same frames.
template <class M>
class SampleKeys {
 public:
  SampleKeys(const M& model, const KeySet& set, const SynthOptions& o,
             std::span<const KeyOverride> overrides)
      : keys_(set), o_(o), overrides_(overrides) {
    if (set.keys.rows() != static_cast<Eigen::Index>(model.info.phones.size()))
      throw DimensionError(set.source + ": " + std::to_string(set.keys.rows()) +
                           " key shapes for the model's " +
                           std::to_string(model.info.phones.size()) + " phones");
    if (!(o.fps > 0) || !std::isfinite(o.fps)) throw OptionError("synthesis: fps must be > 0");
    silence_ = set.sample_key(0);
  }

  /// Add the phone at input position `index` as the next sample.
  void add(const TimedPhone& p, std::size_t index) {
    if (!std::isfinite(p.start) || !std::isfinite(p.end) || p.end < p.start)
      throw OptionError("phone " + std::to_string(index) + " ('" + p.label + "'): bad times");
    const double t = p.mid() + o_.lag;
    if (!times.empty() && t < times.back())
      throw OptionError("phone " + std::to_string(index) + " ('" + p.label +
                        "') starts before the one before it: phones must come in time order");
    if (p.id >= keys_.keys.rows())
      throw DimensionError("phone " + std::to_string(index) + " ('" + p.label +
                           "') is outside the model's phone set");
    const KeyOverride* ov = nullptr;
    for (const auto& o : overrides_)
      if (o.index == index) ov = &o;
    times.push_back(t);
    phones.push_back(p.id);
    durations.push_back(p.end - p.start);
    gains.push_back(keys_.gain.empty() ? 1.0 : keys_.gain[p.id] * (ov ? ov->gain : 1.0));
    keys.push_back(keys_.sample_key(p.id, ov));
    ptrs.push_back(&keys.back());
  }

  /// The frame blended by `b` (renderer weights over these samples) into `out`, absolute values.
  template <class R>
  void frame(const BlendWeights<R::MaxN>& b,
             Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> out,
             Eigen::VectorXd& scratch) const {
    R::blend_weights(b, std::span<const Eigen::VectorXd* const>(ptrs), silence_, scratch);
    out = (scratch + keys_.origin).transpose();
    keys_.clamp(out);
  }

  /// The sparse weights of `b`, merged per phone, gains included, appended to `out`.
  template <int MaxN>
  void weights(const BlendWeights<MaxN>& b, std::vector<KeyWeight>& out) const {
    const std::size_t first = out.size();
    for (int m = 0; m < b.count; ++m) {
      const auto s = static_cast<std::size_t>(b.sample[static_cast<std::size_t>(m)]);
      const auto w = static_cast<float>(b.weight[static_cast<std::size_t>(m)] * gains[s]);
      bool merged = false;
      for (std::size_t k = first; k < out.size(); ++k)
        if (out[k].phone == phones[s]) out[k].weight += w, merged = true;
      if (!merged) out.push_back({phones[s], w});
    }
  }

  /// The frame of sparse sample weights (index, weight) into `out`, absolute values, and its
  /// per-phone weights appended to `w`.
  void frame(std::span<const std::uint32_t> sample, std::span<const double> weight,
             Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> out,
             std::vector<KeyWeight>& w) const {
    Eigen::RowVectorXd v = keys_.origin.transpose();
    const std::size_t first = w.size();
    for (std::size_t k = 0; k < sample.size(); ++k) {
      v += weight[k] * ptrs[sample[k]]->transpose();
      const auto x = static_cast<float>(weight[k] * gains[sample[k]]);
      bool merged = false;
      for (std::size_t j = first; j < w.size(); ++j)
        if (w[j].phone == phones[sample[k]]) w[j].weight += x, merged = true;
      if (!merged) w.push_back({phones[sample[k]], x});
    }
    keys_.clamp(v);
    out = v;
  }
  /// The silence frame (no weights) into `out`.
  void silence(Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> out) const {
    out = (silence_ + keys_.origin).transpose();
    keys_.clamp(out);
  }

  std::vector<double> times;
  std::vector<PhoneId> phones;
  std::vector<double> durations;
  std::vector<double> gains;
  std::deque<Eigen::VectorXd> keys;  ///< stable addresses as samples are added
  std::vector<const Eigen::VectorXd*> ptrs;

 private:
  const KeySet& keys_;
  SynthOptions o_;
  std::span<const KeyOverride> overrides_;
  Eigen::VectorXd silence_;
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

}  // namespace detail

namespace detail {
/// synthesize() by dominance blending: inside the samples' span each frame blends every sample
/// within the dominance window; outside it the silence key is held.
template <class M>
Animation synthesize_dominance(const M& model, const SampleKeys<M>& s, const PhoneSequence& phones,
                               const KeySet& keys, const SynthOptions& o) {
  const Dominance& d = *o.dominance;
  d.validate(std::max<std::size_t>(model.info.classes.size(), 1), "synthesis: dominance");
  DominanceSamples ds;
  ds.mids = s.times;
  ds.durations = s.durations;
  for (auto id : s.phones) {
    ds.classes.push_back(model.info.class_of.empty() ? VisemeId{0} : model.info.class_of_phone(id));
    ds.vowel.push_back(is_vowel_name(model.info.phones.at(id)) ? 1 : 0);
  }
  Animation a;
  a.fps = o.fps;
  a.channels = keys.channels;
  a.samples = s.times.size();
  const double end = std::isnan(o.end) ? phones.end() : o.end;
  const std::size_t n = frame_count(o.start, end, o.fps, o.max_frames);
  a.values.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(keys.channels.size()));
  for (std::size_t f = 0; f < n; ++f) a.times.push_back(o.start + static_cast<double>(f) / o.fps);
  const BlendMatrix w = d.blend(ds, a.times);
  for (std::size_t f = 0; f < n; ++f) {
    a.weight_begin.push_back(static_cast<std::uint32_t>(a.weights.size()));
    const auto row = a.values.row(static_cast<Eigen::Index>(f));
    if (a.times[f] < s.times.front() || a.times[f] > s.times.back()) {
      s.silence(row);
      continue;
    }
    const std::size_t b = w.row_start[f], e = w.row_start[f + 1];
    s.frame(std::span<const std::uint32_t>(w.sample.data() + b, e - b),
            std::span<const double>(w.weight.data() + b, e - b), row, a.weights);
  }
  a.weight_begin.push_back(static_cast<std::uint32_t>(a.weights.size()));
  return a;
}
}  // namespace detail

namespace detail {
/// The input checks of synthesize(), before anything else.
inline void check_synthesis_input(const PhoneSequence& phones, const KeySet& keys,
                                  std::span<const KeyOverride> overrides) {
  if (phones.empty()) throw OptionError(phones.source + ": no phones to synthesize");
  for (const auto& ov : overrides)
    if (ov.index >= phones.phones.size())
      throw OptionError(keys.source + ": a key override for phone index " +
                        std::to_string(ov.index) + ", but " + phones.source + " has " +
                        std::to_string(phones.phones.size()) + " phones");
}

/// synthesize() by a plan of `planner`.
template <class M, class Policy, class S>
Animation synthesize_planned(Planner<M, Policy, S>& planner, const SampleKeys<M>& s,
                             const PhoneSequence& phones, const KeySet& keys,
                             const SynthOptions& o) {
  using P = typename Planner<M, Policy, S>::PlanType;
  const auto plan = planner.plan(s.times, s.phones);
  Animation a;
  a.fps = o.fps;
  a.channels = keys.channels;
  a.samples = s.times.size();
  if constexpr (requires { plan.coverage(); }) a.coverage = plan.coverage();
  const double end = std::isnan(o.end) ? phones.end() : o.end;
  const std::size_t n = detail::frame_count(o.start, end, o.fps, o.max_frames);
  a.values.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(keys.channels.size()));
  Renderer<P> renderer;
  Eigen::VectorXd scratch(static_cast<Eigen::Index>(keys.channels.size()));
  for (std::size_t f = 0; f < n; ++f) {
    const double t = o.start + static_cast<double>(f) / o.fps;
    a.times.push_back(t);
    const auto b = renderer.weights(plan, t);  // once per frame, for the values and the weights
    s.template frame<Renderer<P>>(b, a.values.row(static_cast<Eigen::Index>(f)), scratch);
    a.weight_begin.push_back(static_cast<std::uint32_t>(a.weights.size()));
    s.weights(b, a.weights);
  }
  a.weight_begin.push_back(static_cast<std::uint32_t>(a.weights.size()));
  return a;
}
}  // namespace detail

/// The offline synthesis of a whole phone sequence.
template <class M>
requires requires(const M& m) { m.info; }
Animation synthesize(const M& model, const PhoneSequence& phones, const KeySet& keys,
                     const SynthOptions& o = {}, std::span<const KeyOverride> overrides = {}) {
  detail::check_synthesis_input(phones, keys, overrides);
  detail::SampleKeys<M> s(model, keys, o, overrides);
  for (std::size_t i = 0; i < phones.phones.size(); ++i) s.add(phones.phones[i], i);
  if (o.dominance) return detail::synthesize_dominance(model, s, phones, keys, o);
  Planner<M> planner(model, o.plan);
  return detail::synthesize_planned(planner, s, phones, keys, o);
}

/// The same with a planner of your own (a cost policy, a segment type: synth/planner.hpp);
/// `o.plan` is not used, the planner's policy is.
template <class M, class Policy, class S>
Animation synthesize(Planner<M, Policy, S>& planner, const PhoneSequence& phones,
                     const KeySet& keys, const SynthOptions& o = {},
                     std::span<const KeyOverride> overrides = {}) {
  detail::check_synthesis_input(phones, keys, overrides);
  detail::SampleKeys<M> s(planner.model(), keys, o, overrides);
  for (std::size_t i = 0; i < phones.phones.size(); ++i) s.add(phones.phones[i], i);
  if (o.dominance) return detail::synthesize_dominance(planner.model(), s, phones, keys, o);
  return detail::synthesize_planned(planner, s, phones, keys, o);
}

}  // namespace coart
