#pragma once
/// \file evaluate.hpp
/// Held-out evaluation of a learned model beside the baselines, in one code path: every method
/// is a blend of per-sample key shapes (core/blend_matrix.hpp) scored over the same frames, from
/// the first to the last test sample, with the same metrics (eval/channel_metrics.hpp) and paired
/// bootstrap intervals (eval/bootstrap.hpp).
///
/// | method                 | what                                                            |
/// |------------------------|-----------------------------------------------------------------|
/// | `learned`              | the model's n-gram curves, planned by the DP (the paper)        |
/// | `dominance`            | the model's learned dominance blend (when the model has it)     |
/// | `linear`               | linear interpolation between the samples                        |
/// | `cohen_massaro`        | Cohen-Massaro at full strength (per-class dominance), when the  |
/// |                        | model has it; else the shared one                               |
/// | `cohen_massaro_shared` | one dominance for every phone (the classic baseline)            |
/// | `<method>_context`     | a method with context-dependent keys (model/context_keys.hpp),  |
/// |                        | when the model has them: its keys plus the context offsets      |
///
/// Key shapes: `data` = the model's phone means (training samples), reconstructed through the
/// training PCA so that truncation counts (a phone never seen in training takes its viseme class's
/// mean, else the mean of all phones), for every method; `solved` = every method uses key shapes
/// solved for its own blending on the training data (the learned curves: learn/
/// solve_key_shapes.hpp; the others: learn/fit_blends.hpp), and a method the model has no solved
/// keys for keeps the means (MethodResult::keys says which); `oracle` = each test phone's own
/// sample (the truth frame at its midpoint, PCA-reconstructed), for every method, which isolates
/// the co-articulation part. No method's score depends on which others ran.
///
///     auto r = coart::evaluate(model, test_motion, test_phones, {.keys =
///     coart::KeySource::solved}); r.learned.rmse, r.linear.rmse, r.cohen_massaro.rmse, r.coverage
///     r.method("dominance")->metrics.overall.corr, r.bootstrap->diff(a, b, coart::Metric::rmse)

#include <coart/core/blend_matrix.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/eval/bootstrap.hpp>
#include <coart/eval/channel_metrics.hpp>
#include <coart/eval/cohen_massaro.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/learn/relations.hpp>
#include <coart/model/model.hpp>
#include <coart/synth/planner.hpp>
#include <coart/synth/shape_bounds.hpp>

#include <array>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace coart {

enum class KeySource { data, solved, oracle };

struct EvalOptions {
  PlanOptions plan{};
  KeySource keys = KeySource::data;
  double range_start = -std::numeric_limits<double>::infinity();  ///< alignment time
  double range_end = std::numeric_limits<double>::infinity();
  std::string aperture;   ///< lip aperture expression (Aperture::parse); empty = by channel names
  bool bootstrap = true;  ///< paired block-bootstrap intervals for every method and difference
  BootstrapOptions boot{};
  /// Distinct shapes (synth/shape_bounds.hpp): with solved keys and a dominance blend, that
  /// blend is also scored with its keys clamped into these bounds, at the fit
  /// ("distinct_fit") and articulated ("distinct_articulated"), as synthesis makes the frames.
  std::optional<ShapeBounds> shapes;
};

/// One method's held-out prediction and scores.
struct MethodResult {
  std::string name;
  std::string keys;      ///< the key shapes it used: "data", "solved" or "oracle"
  Eigen::MatrixXd pred;  ///< #scored frames by #C
  Scores scores;
  Metrics metrics;
};

struct EvalResult {
  Scores learned, linear, cohen_massaro;     ///< as methods "learned", "linear", "cohen_massaro"
  std::vector<MethodResult> methods;         ///< every method, in the table's order
  std::optional<BootstrapResult> bootstrap;  ///< over `methods`, in the same order
  double fps = 0;                            ///< of the scored frames

  const MethodResult* method(const std::string& name) const {
    for (const auto& m : methods)
      if (m.name == name) return &m;
    return nullptr;
  }
  std::size_t method_index(const std::string& name) const {
    for (std::size_t i = 0; i < methods.size(); ++i)
      if (methods[i].name == name) return i;
    throw OptionError("evaluate: no method '" + name + "'");
  }
  std::array<double, 4> coverage{};  ///< exact, class, pooled, linear
  std::size_t phones = 0;
  std::vector<double> times;                                  ///< the scored frames
  Eigen::MatrixXd truth, pred_learned, pred_linear, pred_cm;  ///< #scored frames by #C
  std::vector<std::string> channels;
  std::string aperture;                     ///< the lip aperture the bilabial score read
  std::vector<Eigen::Index> bilabial_rows;  ///< scored frames nearest a P, B or M sample
  /// The first scored frame of each recording (evaluate_set; one recording: {0}).
  std::vector<Eigen::Index> recordings{0};
};

namespace detail {
/// The learned curves as a blend: the samples at `st` (phones `ids`) planned by the model, their
/// weights at the frames `times`, and the plan's coverage. What evaluate() needs of the model's
/// type; the rest does not depend on it and is compiled once.
using LearnedBlend =
    std::function<BlendMatrix(const std::vector<double>& st, const std::vector<PhoneId>& ids,
                              const std::vector<double>& times, std::array<double, 4>& coverage)>;

/// The evaluation of a model of any type (the file comment): the model's planned curves as
/// `learned`, everything else compiled once.
COART_FUNCTION EvalResult evaluate_with(const ModelInfo& info, const MotionTrack& motion,
                                        const PhoneSequence& phones, const EvalOptions& o,
                                        const LearnedBlend& learned);
}  // namespace detail

/// `model` scored on held-out `motion` and `phones` beside the baselines (the file comment).
template <class M>
EvalResult evaluate(const M& model, const MotionTrack& motion, const PhoneSequence& phones,
                    const EvalOptions& o = {});

namespace detail {
/// Recordings evaluated one by one, laid end to end as one result (see evaluate_set).
COART_FUNCTION EvalResult combine_evaluations(std::vector<EvalResult> parts, const ModelInfo& info,
                                              const EvalOptions& o);
}  // namespace detail

/// A held-out set of recordings scored as one: each recording evaluated alone (its own frames,
/// samples and normalization; TakeInput's range), their scored frames laid end to end. The
/// metrics are over all frames (frame-weighted); the paired bootstrap resamples whole
/// recordings (BootstrapOptions::segments). EvalResult::recordings holds where each begins.
/// Throws what evaluate() throws, naming the recording.
template <class M>
EvalResult evaluate_set(const M& model, const std::vector<TakeInput>& recordings,
                        const EvalOptions& o = {}) {
  if (recordings.empty()) throw OptionError("evaluate: no recordings");
  EvalOptions one = o;
  one.range_start = recordings[0].range_start;
  one.range_end = recordings[0].range_end;
  if (recordings.size() == 1)
    return evaluate(model, recordings[0].motion, recordings[0].phones, one);
  one.bootstrap = false;
  std::vector<EvalResult> parts;
  for (const auto& t : recordings) {
    one.range_start = t.range_start;
    one.range_end = t.range_end;
    parts.push_back(evaluate(model, t.motion, t.phones, one));
  }
  return detail::combine_evaluations(std::move(parts), model.info, o);
}

/// Fit Cohen-Massaro's theta and c on training utterances (lag applied) with the given phone
/// key shapes (#phones by #C, channel space): grid search minimizing the training RMSE.
COART_FUNCTION CohenMassaro fit_cohen_massaro(const std::vector<Eigen::MatrixXd>& channels,
                                              const std::vector<Utterance>& us,
                                              const Eigen::MatrixXd& phone_keys);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/eval/evaluate.cpp>
#endif
