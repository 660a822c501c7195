#pragma once
/// \file live.hpp
/// Live speech animation: audio chunks in (16 kHz mono, as they arrive from a microphone or a
/// pipe), animation frames out as soon as they are final. PhoneStream recognizes the phones
/// without a transcript (PocketSphinx's allphone search) and gives each one out once it is final;
/// coart::Stream plans the model's n-gram curves over them and gives out each frame once no later
/// phone can change it. Needs the coart::audio CMake target; not included by coart/coart.hpp.
///
/// Latency, the audio time of a frame to the moment it is given out, adds up from: the
/// recognizer's lag (LiveOptions::lag: a phone is final that far behind the audio fed), the rest
/// of the phone the frame is in, the stream's lookahead (LiveOptions::max_lookahead samples past
/// the settled one), and the chunk size. LatencyStats gathers measured latencies.
///
/// Template parameter M: the model type (Model<Degree<D>, MaxOrder<N>>). The keys are a KeySet
/// of the model's channels (KeySet::from_model); model and keys must outlive the animator.
///
///     coart::LiveAnimator<coart::TriphoneModel> live(model, keys, {.fps = 60});
///     auto sink = [&](double t, const Eigen::VectorXd& frame) { ... };
///     while (read(chunk)) live.feed(chunk.data(), chunk.size(), sink);
///     live.finish(sink);   // the rest, through the end of the audio fed

#include <coart/audio/sphinx.hpp>
#include <coart/synth/stream.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace coart {

struct LiveOptions {
  double fps = 60;  ///< frames per second
  /// Seconds a phone must end before the last audio fed to be final (PhoneStream's lag). Less is
  /// sooner but the recognizer revises more of what it already gave out (measured in the docs).
  double lag = 0.05;
  /// Samples waiting past the settled one before the stream commits its best cover
  /// (StreamOptions::max_lookahead); 0 = unbounded (exactly the offline plan, unbounded latency).
  int max_lookahead = 1;
  /// Seconds added to every sample time (SynthOptions::lag).
  double sample_lag = 0;
  SpeechOptions speech{};  ///< the recognizer's model and settings
};

/// Latencies (seconds), one per frame: median, a quantile, the largest.
class LatencyStats {
 public:
  void add(double seconds) { v_.push_back(seconds); }
  std::size_t size() const { return v_.size(); }
  /// The q-quantile (0 <= q <= 1) by the nearest rank; NaN when empty.
  double quantile(double q) const {
    if (v_.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::vector<double> s = v_;
    const auto k = static_cast<std::size_t>(std::clamp(
        std::ceil(q * static_cast<double>(s.size())) - 1, 0.0, static_cast<double>(s.size() - 1)));
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(k), s.end());
    return s[k];
  }
  double median() const { return quantile(0.5); }
  double max() const {
    return v_.empty() ? std::numeric_limits<double>::quiet_NaN()
                      : *std::max_element(v_.begin(), v_.end());
  }
  const std::vector<double>& values() const { return v_; }

 private:
  std::vector<double> v_;
};

/// Audio chunks in, frames out: PhoneStream into Stream<M> (the file comment).
template <class M>
class LiveAnimator {
 public:
  LiveAnimator(const M& model, const KeySet& keys, const LiveOptions& o = {})
      : o_(o),
        phones_(o.speech, o.lag),
        stream_(model, keys, synth_options(o), StreamOptions{o.max_lookahead}) {}
  LiveAnimator(const M&& the_model_must_outlive_the_animator, const KeySet&,
               const LiveOptions& = {}) = delete;
  LiveAnimator(const M&, const KeySet&& the_key_set_must_outlive_the_animator,
               const LiveOptions& = {}) = delete;
  LiveAnimator(const M&& the_model_must_outlive_the_animator, const KeySet&&,
               const LiveOptions& = {}) = delete;
  LiveAnimator(const LiveAnimator&) = delete;
  LiveAnimator& operator=(const LiveAnimator&) = delete;

  /// Feed `n` samples (16 kHz, in [-1, 1]); the frames that became final go to sink(time, frame)
  /// (a const Eigen::VectorXd& of the key set's channels), in time order.
  template <class Sink>
  void feed(const float* samples, std::size_t n, Sink&& sink) {
    for (const auto& p : phones_.feed(samples, n)) push(p, sink);
  }
  /// No more audio: the remaining frames, through the end of the audio fed.
  template <class Sink>
  void finish(Sink&& sink) {
    for (const auto& p : phones_.finish()) push(p, sink);
    if (!recognized_.empty()) stream_.finish(sink, phones_.fed());
  }

  /// Seconds of audio fed so far.
  double fed() const { return phones_.fed(); }
  /// The phones given to the stream so far.
  const std::vector<TimedPhone>& phones() const { return recognized_; }
  std::size_t frames_emitted() const { return stream_.frames_emitted(); }
  const PhoneStream& recognizer() const { return phones_; }

 private:
  static SynthOptions synth_options(const LiveOptions& o) {
    if (!(o.fps > 0) || o.fps > 1000) throw OptionError("live: fps must be in (0, 1000]");
    SynthOptions s;
    s.fps = o.fps;
    s.lag = o.sample_lag;
    s.max_frames = std::numeric_limits<std::size_t>::max();
    return s;
  }
  template <class Sink>
  void push(const TimedPhone& p, Sink& sink) {
    recognized_.push_back(p);
    stream_.push(p, sink);
  }

  LiveOptions o_;
  PhoneStream phones_;
  Stream<M> stream_;
  std::vector<TimedPhone> recognized_;
};

}  // namespace coart
