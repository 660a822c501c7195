#pragma once
/// \file stream.hpp
/// Streaming synthesis: push timed phones one at a time (from a TTS engine or a live aligner) and
/// receive each frame as soon as no later phone can change it.
///
/// The planner's DP runs online (OnlineSegmentDp): after each phone it knows the prefix of the
/// cheapest cover that every cover still in the running shares; frames up to that prefix's last
/// sample are final and go to the sink. With `max_lookahead = 0` (unbounded) the frames are exactly
/// synthesize()'s. A positive max_lookahead bounds the latency: when more than that many samples
/// wait past the settled one, the current best cover is committed up to the sample max_lookahead
/// back, and later segments start there; frames can then differ from the offline result (only
/// around the forced sample, and only when a longer n-gram would have crossed it).
///
///     coart::Stream<Model> stream(model, keys, {.fps = 60});   // keys: a KeySet
///     auto sink = [&](double t, const Eigen::VectorXd& frame) { ... };
///     for (const auto& phone : phones) stream.push(phone, sink);
///     stream.finish(sink);   // the rest, through the last phone's end
///
/// StreamOf<K, M, Policy, S> streams key shapes of any type K from a KeySetOf<K>, its sink
/// receiving (time, const K&); Stream<M, Policy, S> is the stream of channel vectors (a KeySet,
/// frames of Eigen::VectorXd). It plans with Planner<M, Policy, S> (synth/planner.hpp): a cost
/// policy and a segment type of your own stream the same way; pass the policy as the second
/// argument when it is not made from SynthOptions::plan.
///
///     coart::StreamOf<ArkitMouth, Model> stream(model, mouth, {.fps = 60});

#include <coart/synth/synthesize.hpp>

namespace coart {

struct StreamOptions {
  int max_lookahead = 0;  ///< samples waiting past the settled one before forcing; 0 = unbounded
};

/// Streaming into key shapes of any type K (a KeySetOf<K>: a KeySet, key_set_of<K>(),
/// mesh_key_set()): the sink receives (time, const K&).
///
/// A stream keeps references to its model and its key set (a key set of meshes is large): both
/// must outlive it, and temporaries do not compile. It copies the overrides (a few per sentence),
/// so these may be temporaries.
template <class K, class M, class Policy = BackoffPolicy,
          class S = PlanSegment<M::degree, M::max_order>>
class StreamOf {
 public:
  using PlannerType = Planner<M, Policy, S>;
  using PlanType = typename PlannerType::PlanType;
  using Keys = KeySetOf<K>;
  using Overrides = std::span<const KeyOverrideOf<K>>;

  /// The policy made from `o.plan` (PlanOptions).
  StreamOf(const M& model, const Keys& keys, const SynthOptions& o = {}, StreamOptions so = {},
           Overrides overrides = {}) requires std::constructible_from<Policy, const PlanOptions&>
      : StreamOf(model, Policy(o.plan), keys, o, so, overrides) {}

  /// Any policy (o.plan is not used).
  StreamOf(const M& model, Policy policy, const Keys& keys, const SynthOptions& o = {},
           StreamOptions so = {}, Overrides overrides = {})
      : o_(o),
        so_(so),
        overrides_(overrides.begin(), overrides.end()),
        samples_(model, keys, o, Overrides(overrides_)),
        planner_(model, std::move(policy)),
        dp_(planner_.max_span()),
        frame_(keys.origin) {
    if (so.max_lookahead < 0) throw OptionError("stream: max_lookahead must be >= 0");
  }

  /// Temporaries would dangle: a model or a key set made in the call does not compile.
  StreamOf(const M&& the_model_must_outlive_the_stream, const Keys&, const SynthOptions& = {},
           StreamOptions = {}, Overrides = {}) = delete;
  StreamOf(const M&, const Keys&& the_key_set_must_outlive_the_stream, const SynthOptions& = {},
           StreamOptions = {}, Overrides = {}) = delete;
  StreamOf(const M&& the_model_must_outlive_the_stream, const Keys&&, const SynthOptions& = {},
           StreamOptions = {}, Overrides = {}) = delete;
  StreamOf(const M&& the_model_must_outlive_the_stream, Policy, const Keys&,
           const SynthOptions& = {}, StreamOptions = {}, Overrides = {}) = delete;
  StreamOf(const M&, Policy, const Keys&& the_key_set_must_outlive_the_stream,
           const SynthOptions& = {}, StreamOptions = {}, Overrides = {}) = delete;
  StreamOf(const M&& the_model_must_outlive_the_stream, Policy, const Keys&&,
           const SynthOptions& = {}, StreamOptions = {}, Overrides = {}) = delete;

  /// Add the next phone; final frames go to sink(time, frame).
  template <class Sink>
  void push(const TimedPhone& p, Sink&& sink) {
    samples_.add(p, pushed_++);
    plan_.times.push_back(samples_.times.back());
    plan_.phones.push_back(samples_.phones.back());
    last_end_ = p.end;
    auto edge = [this](int i, int j) { return planner_.edge(plan_.phones, i, j, nullptr); };
    dp_.push(edge);
    const int n = dp_.size();
    if (so_.max_lookahead > 0 && n - 1 - dp_.settled() > so_.max_lookahead)
      dp_.force(n - 1 - so_.max_lookahead, edge);
    commit();
    // frames up to the end of the committed segments are final (before the first sample: silence)
    emit_until(plan_.segments.empty() ? -std::numeric_limits<double>::infinity()
                                      : plan_.times[static_cast<std::size_t>(dp_.settled())],
               sink);
  }

  /// No more phones: the remaining frames, through `end` (NaN: the last phone's end).
  template <class Sink>
  void finish(Sink&& sink, double end = std::numeric_limits<double>::quiet_NaN()) {
    dp_.finish();
    commit();
    const double last = std::isnan(end) ? (std::isnan(o_.end) ? last_end_ : o_.end) : end;
    emit_until(std::numeric_limits<double>::infinity(), sink,
               detail::frame_count(o_.start, last, o_.fps));
  }

  /// The plan so far (committed segments only).
  const PlanType& plan() const { return plan_; }
  /// How many frames went to the sink so far.
  std::size_t frames_emitted() const { return next_frame_; }

 private:
  void commit() {
    for (auto [i, j] : dp_.take_settled()) {
      S s;
      planner_.edge(plan_.phones, i, j, &s);
      plan_.segments.push_back(s);
    }
  }

  /// Frames while t <= t_final (and all before the first sample), at most max_frames in all.
  template <class Sink>
  void emit_until(double t_final, Sink& sink,
                  std::size_t max_frames = std::numeric_limits<std::size_t>::max()) {
    if (plan_.times.empty()) return;
    if (!std::isnan(o_.end))
      max_frames = std::min(max_frames, detail::frame_count(o_.start, o_.end, o_.fps));
    for (; next_frame_ < max_frames; ++next_frame_) {
      const double t = o_.start + static_cast<double>(next_frame_) / o_.fps;
      if (t >= plan_.times.front() && t > t_final) return;
      renderer_.frame(plan_, samples_.keys, t, frame_);
      sink(t, static_cast<const K&>(frame_));
    }
  }

  SynthOptions o_;
  StreamOptions so_;
  std::vector<KeyOverrideOf<K>> overrides_;  ///< the samples' (a move keeps their addresses)
  detail::SynthSamples<K> samples_;
  PlannerType planner_;
  OnlineSegmentDp dp_;
  PlanType plan_;
  Renderer<PlanType> renderer_;
  K frame_;
  std::size_t pushed_ = 0, next_frame_ = 0;
  double last_end_ = 0;
};

/// Streaming in channel space (a KeySet): the sink receives (time, const Eigen::VectorXd&), the
/// frame over the key set's channels. Model and key set must outlive the stream.
template <class M, class Policy = BackoffPolicy, class S = PlanSegment<M::degree, M::max_order>>
using Stream = StreamOf<Eigen::VectorXd, M, Policy, S>;

}  // namespace coart
