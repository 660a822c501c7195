// The bodies of coart/eval/evaluate.hpp (core/precompiled.hpp).
#include <coart/eval/evaluate.hpp>

#include <coart/learn/key_shapes.hpp>
#include <coart/learn/relations.hpp>
#include <coart/model/midpoint_samples.hpp>
#include <coart/prep/fill_gaps.hpp>
#include <coart/prep/normalize.hpp>
#include <coart/synth/key_set.hpp>
#include <coart/synth/render.hpp>

#include <algorithm>
#include <cmath>

namespace coart {

namespace detail {
/// The test motion as the model sees it: the model's channels (a missing one: DimensionError),
/// moved into the training recordings' frame when the model was normalized, short gaps filled.
COART_FUNCTION
MotionTrack evaluation_track(const ModelInfo::KeyShapes& ks, const MotionTrack& motion,
                             const PhoneSequence& phones) {
  std::vector<Eigen::Index> cols;
  for (const auto& c : ks.channels) {
    const Eigen::Index i = motion.channel_index(c);
    if (i < 0)
      throw DimensionError(motion.source + ": no channel '" + c +
                           "', which the model was trained on");
    cols.push_back(i);
  }
  MotionTrack selected = select_channels(motion, cols);
  if (!ks.frame.empty()) {  // a recording of its own: moved where the training recordings were
    NormalizeOptions no;
    no.centre = ks.frame.centre;
    no.scale = !ks.frame.scale.isOnes();
    const RecordingFrame own = recording_frame(selected, phones, no);
    selected = normalize(std::move(selected), own, ks.frame);
  }
  return fill_gaps(selected, 0.1).track;
}

/// The test samples: the phones inside the range whose midpoint (plus the model's lag) lies in
/// the motion; at least two.
COART_FUNCTION
MidpointSamples evaluation_samples(const ModelInfo& info, const PhoneSequence& phones,
                                   const std::vector<double>& times, const EvalOptions& o) {
  MidpointSamples s = midpoint_samples(phones, info.lag, times, [&](const TimedPhone& p) {
    return !(p.start < o.range_start - 1e-9 || p.end > o.range_end + 1e-9);
  });
  for (const PhoneId id : s.phones)
    if (id >= info.phones.size())
      throw DimensionError("evaluate: phone id beyond the model's phone set");
  if (s.times.size() < 2)
    throw OptionError("evaluate: fewer than two test phones inside the motion");
  return s;
}

/// r.times and r.truth: the frames of `m` from the first to the last sample; returns their count.
COART_FUNCTION
Eigen::Index take_scored_frames(const MotionTrack& m, const std::vector<double>& st,
                                const std::string& source, EvalResult& r) {
  Eigen::Index first = -1, last = -1;
  for (std::size_t f = 0; f < m.times.size(); ++f)
    if (m.times[f] >= st.front() && m.times[f] <= st.back()) {
      if (first < 0) first = static_cast<Eigen::Index>(f);
      last = static_cast<Eigen::Index>(f);
    }
  const Eigen::Index n = last - first + 1;
  r.times.assign(m.times.begin() + first, m.times.begin() + last + 1);
  r.truth = m.values.middleRows(first, n);
  Eigen::Index complete = 0;
  for (Eigen::Index f = 0; f < n; ++f) complete += r.truth.row(f).allFinite();
  if (complete < 2) throw NumericError(source + ": no complete frames inside the scored span");
  return n;
}

/// Frames the capture misses (a gap too long to fill: no face tracked) are not scored: the rows
/// of r.truth with a missing value leave r.times, r.truth and every method's prediction.
inline void drop_missing_frames(EvalResult& r) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index f = 0; f < r.truth.rows(); ++f)
    if (r.truth.row(f).allFinite()) keep.push_back(f);
  if (static_cast<Eigen::Index>(keep.size()) == r.truth.rows()) return;
  auto rows = [&](const Eigen::MatrixXd& x) {
    Eigen::MatrixXd y(static_cast<Eigen::Index>(keep.size()), x.cols());
    for (std::size_t i = 0; i < keep.size(); ++i)
      y.row(static_cast<Eigen::Index>(i)) = x.row(keep[i]);
    return y;
  };
  r.truth = rows(r.truth);
  for (auto& m : r.methods) m.pred = rows(m.pred);
  std::vector<double> times;
  for (Eigen::Index f : keep) times.push_back(r.times[static_cast<std::size_t>(f)]);
  r.times = std::move(times);
}

/// The index of the time in `times` (increasing, not empty) nearest `t`.
inline Eigen::Index nearest_frame(const std::vector<double>& times, double t) {
  auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.end()) return static_cast<Eigen::Index>(times.size() - 1);
  if (it != times.begin() && t - *(it - 1) < *it - t) --it;
  return static_cast<Eigen::Index>(it - times.begin());
}

/// The key shape of every sample (#S by #C) a method blends, by EvalOptions::keys: the oracle
/// (the truth frame nearest each sample, through the PCA), the method's solved keys when asked
/// for and present, else the phone means.
struct SampleKeySource {
  KeySource source;
  const std::vector<PhoneId>* ids;  ///< #S
  Eigen::Index phone_count;         ///< the model's phones
  Eigen::MatrixXd oracle, phone_means;
  Eigen::MatrixXd context;  ///< #S by #C context offsets (model/context_keys.hpp), or empty

  /// The keys of every sample; with `in_context`, plus the context offsets ("+context").
  std::pair<Eigen::MatrixXd, std::string> keys_for(const Eigen::MatrixXd& solved,
                                                   bool in_context = false) const {
    if (source == KeySource::oracle) return {oracle, "oracle"};
    const bool use = source == KeySource::solved && solved.rows() == phone_count;
    const Eigen::MatrixXd& phone_keys = use ? solved : phone_means;
    Eigen::MatrixXd k(static_cast<Eigen::Index>(ids->size()), phone_keys.cols());
    for (std::size_t i = 0; i < ids->size(); ++i)
      k.row(static_cast<Eigen::Index>(i)) = phone_keys.row((*ids)[i]);
    if (in_context) k += context;
    return {k, std::string(use ? "solved" : "data") + (in_context ? "+context" : "")};
  }
};

COART_FUNCTION
SampleKeySource sample_key_source(const ModelInfo& info, const MidpointSamples& s,
                                  const EvalResult& r, KeySource source) {
  const auto& ks = *info.key_shapes;
  SampleKeySource k{
      source, &s.phones, static_cast<Eigen::Index>(info.phones.size()), {}, data_key_shapes(info),
      {}};
  if (source == KeySource::oracle) {
    const Eigen::RowVectorXd mu = ks.pca_mean.transpose();
    Eigen::MatrixXd centred(static_cast<Eigen::Index>(s.times.size()), r.truth.cols());
    for (std::size_t i = 0; i < s.times.size(); ++i)
      centred.row(static_cast<Eigen::Index>(i)) =
          r.truth.row(nearest_frame(r.times, s.times[i])) - mu;
    k.oracle = pca_reconstruct(ks, centred);
    for (std::size_t i = 0; i < s.times.size(); ++i)  // a sample where the capture has a gap
      if (!k.oracle.row(static_cast<Eigen::Index>(i)).allFinite())
        k.oracle.row(static_cast<Eigen::Index>(i)) = k.phone_means.row(s.phones[i]);
  }
  if (!ks.context.empty() && source != KeySource::oracle)
    k.context = ks.context.sample_offsets(s.phones, PhoneSet::silence());
  if (source == KeySource::solved &&
      ks.solved.rows() != static_cast<Eigen::Index>(info.phones.size()))
    throw OptionError("evaluate: the model has no solved key shapes (learn_recipe(\"best\"))");
  return k;
}

/// Every method's prediction over r.times, in the table's order, into r.methods.
COART_FUNCTION
void predict_methods(const ModelInfo& info, const MidpointSamples& s, const EvalOptions& o,
                     const SampleKeySource& keys, const LearnedBlend& learned, EvalResult& r) {
  const auto& ks = *info.key_shapes;
  const std::vector<double>& st = s.times;
  // Blend about the training mean: the curves were learned on centred PCA coefficients, so a
  // weight sum below 1 means "toward the mean face", not toward all-zero channels.
  const Eigen::VectorXd& origin = ks.pca_mean;
  // with context keys in the model, each method a second time with them ("<name>_context")
  std::vector<MethodResult> in_context;
  auto add = [&](std::string name, const BlendMatrix& w, const Eigen::MatrixXd& solved) {
    for (bool context : {false, true}) {
      if (context && keys.context.size() == 0) break;
      auto [k, source] = keys.keys_for(solved, context);
      MethodResult mr;
      mr.name = context ? name + "_context" : name;
      mr.keys = source;
      mr.pred = w.apply(k, origin);
      (context ? in_context : r.methods).push_back(std::move(mr));
    }
  };
  const DominanceSamples ds =
      dominance_samples(s.times, s.durations, s.phones, info.phones, info.class_of);
  add("learned", learned(st, s.phones, r.times, r.coverage), ks.solved);  // the learned curves
  const Eigen::MatrixXd none;
  if (const auto* b = info.blend(BlendMethod::dominance)) {
    const BlendMatrix dominance = b->dominance.blend(ds, r.times);
    add("dominance", dominance, b->keys);
    // the articulated default of synthesis: more motion than the RMSE-optimal fit, clamped to
    // the training range and, for blendshape weights, to their rules (KeySet::clamp)
    if (o.keys == KeySource::solved && r.methods.back().keys == "solved" && b->articulation != 1) {
      MethodResult mr = r.methods.back();
      mr.name = "dominance_articulated";
      mr.pred =
          scale_about(mr.pred, origin, Eigen::VectorXd::Constant(origin.size(), b->articulation));
      clamp_rows(mr.pred, ks.lo, ks.hi);
      const WeightRules rules = weight_rules(ks.channels, blendshape_weight_channels(ks.channels));
      for (Eigen::Index f = 0; f < mr.pred.rows(); ++f) rules.apply(mr.pred.row(f));
      r.methods.push_back(std::move(mr));
    }
    // distinct shapes: the keys articulated, then clamped into their bounds; the frames blended
    // and clamped to the range (grown to the bounded keys) and the weight rules
    const bool solved = b->keys.rows() == static_cast<Eigen::Index>(info.phones.size());
    if (o.shapes && o.keys == KeySource::solved && solved) {
      const WeightRules rules = weight_rules(ks.channels, blendshape_weight_channels(ks.channels));
      for (double gain : {1.0, b->articulation}) {
        Eigen::MatrixXd k =
            scale_about(b->keys, origin, Eigen::VectorXd::Constant(origin.size(), gain));
        Eigen::VectorXd lo = ks.lo, hi = ks.hi;
        bound_phone_keys(k, ks.channels, *o.shapes, info, &lo, &hi);
        MethodResult mr;
        mr.name = gain == 1.0 ? "distinct_fit" : "distinct_articulated";
        mr.keys = "solved";
        mr.pred = dominance.apply(keys.keys_for(k).first, origin);
        clamp_rows(mr.pred, lo, hi);
        for (Eigen::Index f = 0; f < mr.pred.rows(); ++f) rules.apply(mr.pred.row(f));
        r.methods.push_back(std::move(mr));
        if (b->articulation == 1.0) break;
      }
    }
  }
  {
    const auto* b = info.blend(BlendMethod::linear);
    add("linear", linear_blend(st, r.times), b ? b->keys : none);
  }
  Dominance shared;  // the classic baseline: version 2 files' theta and c, fitted on the means
  shared.theta = {info.cm_theta};
  shared.c = {info.cm_c};
  const auto* full = info.blend(BlendMethod::cohen_massaro);
  const auto* sh = info.blend(BlendMethod::cohen_massaro_shared);
  // with solved keys the shared baseline uses the parameters fitted with its solved keys
  const bool shared_solved = sh && o.keys == KeySource::solved;
  add("cohen_massaro", full ? full->dominance.blend(ds, r.times) : shared.blend(ds, r.times),
      full ? full->keys : none);
  if (full)
    add("cohen_massaro_shared", (shared_solved ? sh->dominance : shared).blend(ds, r.times),
        sh ? sh->keys : none);
  for (auto& mr : in_context) r.methods.push_back(std::move(mr));
}

/// Every method's scores and metrics over all of r.truth's frames (r.fps, r.bilabial_rows), and
/// the named shortcuts; returns the predictions, for the bootstrap.
COART_FUNCTION
std::vector<Eigen::MatrixXd> score_every_method(const ModelInfo& info, const Aperture& ap,
                                                const EvalOptions& o, EvalResult& r) {
  std::vector<Eigen::MatrixXd> preds;
  for (auto& mr : r.methods) {
    mr.scores = score(mr.pred, r.truth, 0, r.truth.rows() - 1, r.bilabial_rows, ap);
    mr.metrics = compute_metrics(mr.pred, r.truth, r.fps, r.bilabial_rows, ap, o.boot.metrics,
                                 info.key_shapes->channels);
    preds.push_back(mr.pred);
  }
  r.learned = r.method("learned")->scores;
  r.linear = r.method("linear")->scores;
  r.cohen_massaro = r.method("cohen_massaro")->scores;
  r.pred_learned = r.method("learned")->pred;
  r.pred_linear = r.method("linear")->pred;
  r.pred_cm = r.method("cohen_massaro")->pred;
  return preds;
}

/// Every method's scores and metrics over the n scored frames, the named shortcuts, and the
/// paired bootstrap when asked for and the span holds two blocks.
COART_FUNCTION
void score_methods(const ModelInfo& info, const MidpointSamples& s, Eigen::Index n,
                   const Aperture& ap, const EvalOptions& o, EvalResult& r) {
  std::vector<Eigen::Index> bilabial;
  const auto& ps = info.phones;
  for (std::size_t i = 0; i < s.times.size(); ++i) {
    const auto& name = ps[s.phones[i]];
    if (name == "P" || name == "B" || name == "M")
      bilabial.push_back(nearest_frame(r.times, s.times[i]));
  }
  r.bilabial_rows = bilabial;
  r.fps = n > 1 ? static_cast<double>(n - 1) / (r.times.back() - r.times.front()) : 60.0;
  const std::vector<Eigen::MatrixXd> preds = score_every_method(info, ap, o, r);
  const double span = r.times.back() - r.times.front();
  if (o.bootstrap && span >= 2 * o.boot.block_seconds)
    r.bootstrap = coart::bootstrap(r.truth, preds, r.fps, bilabial, ap, o.boot);
}

COART_FUNCTION_BODY
EvalResult evaluate_with(const ModelInfo& info, const MotionTrack& motion,
                         const PhoneSequence& phones, const EvalOptions& o,
                         const LearnedBlend& learned) {
  if (!info.key_shapes)
    throw OptionError("evaluate: the model has no key shapes (learn it with learn_model())");
  const auto& ks = *info.key_shapes;
  const MotionTrack m = evaluation_track(ks, motion, phones);
  EvalResult r;
  r.channels = ks.channels;
  // the lip aperture first: a bad expression fails before any work
  const Aperture ap = o.aperture.empty() ? Aperture::for_channels(ks.channels)
                                         : Aperture::parse(o.aperture, ks.channels);
  r.aperture = ap.expression;
  const MidpointSamples s = evaluation_samples(info, phones, m.times, o);
  r.phones = s.times.size();
  take_scored_frames(m, s.times, motion.source, r);
  const SampleKeySource keys = sample_key_source(info, s, r, o.keys);
  predict_methods(info, s, o, keys, learned, r);
  drop_missing_frames(r);
  score_methods(info, s, r.truth.rows(), ap, o, r);
  return r;
}
}  // namespace detail

namespace detail {
/// A plan's blend at `times` (increasing): each frame's samples and weights as the renderer
/// finds them (no weights outside the samples).
template <class P>
BlendMatrix plan_blend(const P& plan, const std::vector<double>& times) {
  Renderer<P> rd;
  BlendMatrix w;
  for (double t : times) {
    const auto b = rd.weights(plan, t);
    for (int k = 0; k < b.count; ++k)
      w.add(static_cast<std::size_t>(b.sample[static_cast<std::size_t>(k)]),
            b.weight[static_cast<std::size_t>(k)]);
    w.end_row();
  }
  return w;
}
}  // namespace detail

template <class M>
EvalResult evaluate(const M& model, const MotionTrack& motion, const PhoneSequence& phones,
                    const EvalOptions& o) {
  return detail::evaluate_with(
      model.info, motion, phones, o,
      [&](const std::vector<double>& st, const std::vector<PhoneId>& ids,
          const std::vector<double>& times, std::array<double, 4>& coverage) {
        Planner<M> planner(model, o.plan);
        const auto plan = planner.plan(st, ids);
        coverage = plan.coverage();
        return detail::plan_blend(plan, times);
      });
}

namespace detail {
COART_FUNCTION_BODY
EvalResult combine_evaluations(std::vector<EvalResult> parts, const ModelInfo& info,
                               const EvalOptions& o) {
  if (parts.size() < 2) throw OptionError("evaluate: a set needs two recordings or more");
  EvalResult r;
  r.channels = parts[0].channels;
  r.aperture = parts[0].aperture;
  r.fps = parts[0].fps;
  r.recordings.clear();
  Eigen::Index rows = 0;
  for (const auto& p : parts) rows += p.truth.rows();
  r.truth.resize(rows, parts[0].truth.cols());
  for (const auto& m : parts[0].methods) {
    r.methods.push_back({m.name, m.keys, Eigen::MatrixXd(rows, m.pred.cols()), {}, {}});
  }
  Eigen::Index at = 0;
  double phones = 0;
  for (const auto& p : parts) {
    const Eigen::Index n = p.truth.rows();
    r.recordings.push_back(at);
    r.truth.middleRows(at, n) = p.truth;
    for (std::size_t i = 0; i < r.methods.size(); ++i)
      r.methods[i].pred.middleRows(at, n) = p.methods.at(i).pred;
    for (Eigen::Index b : p.bilabial_rows) r.bilabial_rows.push_back(at + b);
    const double shift = r.times.empty() ? 0 : r.times.back() + 1 / r.fps - p.times.front();
    for (double t : p.times) r.times.push_back(t + shift);
    for (std::size_t k = 0; k < 4; ++k)
      r.coverage[k] += p.coverage[k] * static_cast<double>(p.phones);
    phones += static_cast<double>(p.phones);
    r.phones += p.phones;
    at += n;
  }
  for (auto& c : r.coverage) c /= phones > 0 ? phones : 1;
  const Aperture ap = o.aperture.empty() ? Aperture::for_channels(r.channels)
                                         : Aperture::parse(o.aperture, r.channels);
  const std::vector<Eigen::MatrixXd> preds = score_every_method(info, ap, o, r);
  if (o.bootstrap) {
    BootstrapOptions b = o.boot;
    b.segments = r.recordings;
    r.bootstrap = coart::bootstrap(r.truth, preds, r.fps, r.bilabial_rows, ap, b);
  }
  return r;
}
}  // namespace detail

COART_FUNCTION_BODY
CohenMassaro fit_cohen_massaro(const std::vector<Eigen::MatrixXd>& channels,
                               const std::vector<Utterance>& us,
                               const Eigen::MatrixXd& phone_keys) {
  CohenMassaro best;
  double best_err = INFINITY;
  for (double c : {0.5, 0.75, 1.0, 1.25, 1.5, 2.0})
    for (double theta = 2; theta <= 60; theta += 2) {
      CohenMassaro cm;
      cm.theta = theta;
      cm.c = c;
      double se = 0;
      std::size_t cnt = 0;
      for (std::size_t u = 0; u < us.size(); ++u) {
        std::vector<double> st;
        Eigen::MatrixXd keys(static_cast<Eigen::Index>(us[u].phones.size()), phone_keys.cols());
        Eigen::Index k = 0;
        for (const auto& p : us[u].phones.phones) {
          st.push_back(p.mid());
          keys.row(k++) = phone_keys.row(p.id);
        }
        if (st.size() < 2) continue;
        std::vector<double> times;
        std::vector<Eigen::Index> rows;
        for (std::size_t f = 0; f < us[u].times.size(); ++f)
          if (us[u].times[f] >= st.front() && us[u].times[f] <= st.back())
            times.push_back(us[u].times[f]), rows.push_back(static_cast<Eigen::Index>(f));
        if (times.empty()) continue;
        const Eigen::MatrixXd pred = cm.render(st, keys.topRows(k), times);
        for (std::size_t i = 0; i < rows.size(); ++i)
          se += (pred.row(static_cast<Eigen::Index>(i)) - channels[u].row(rows[i])).squaredNorm();
        cnt += rows.size() * static_cast<std::size_t>(phone_keys.cols());
      }
      const double err = cnt ? se / static_cast<double>(cnt) : INFINITY;
      if (err < best_err) best_err = err, best = cm;
    }
  return best;
}

#ifdef COART_PRECOMPILED
#define COART_DETAIL_INSTANCES(D, N)                                                  \
  template EvalResult evaluate<Model<Degree<D>, MaxOrder<N>>>(                        \
      const Model<Degree<D>, MaxOrder<N>>&, const MotionTrack&, const PhoneSequence&, \
      const EvalOptions&);
COART_MODEL_GRID(COART_DETAIL_INSTANCES)
#undef COART_DETAIL_INSTANCES
#endif
}  // namespace coart
