#pragma once
/// \file evaluate.hpp
/// Held-out evaluation of a learned model beside the baselines, in one code path: the learned
/// plan, the linear plan (same planner types and renderer) and Cohen-Massaro, all with the same
/// key shapes, scored over the frames from the first to the last test sample (eval/metrics.hpp).
///
/// Key shapes: `data` = the model's phone means (training samples), reconstructed through the
/// training PCA so that truncation counts (a phone never seen in training takes its viseme class's
/// mean, else the mean of all phones); `solved` = the learned method uses the key shapes solved
/// for its own blending (learn/solve_key_shapes.hpp) while the baselines keep the phone means;
/// `oracle` = each test phone's own sample (the truth frame at its midpoint, PCA-reconstructed),
/// for every method, which isolates the co-articulation part.
///
///     auto r = coart::evaluate(model, test_motion, test_phones, {.keys = coart::KeySource::data});
///     r.learned.rmse, r.linear.rmse, r.cohen_massaro.rmse, r.coverage

#include <coart/eval/cohen_massaro.hpp>
#include <coart/eval/metrics.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/relations.hpp>
#include <coart/prep/fill_gaps.hpp>
#include <coart/synth/render.hpp>

#include <limits>

namespace coart {

enum class KeySource { data, solved, oracle };

struct EvalOptions {
  PlanOptions plan{};
  KeySource keys = KeySource::data;
  double range_start = -std::numeric_limits<double>::infinity();  ///< alignment time
  double range_end = std::numeric_limits<double>::infinity();
  std::string aperture;  ///< lip aperture expression (Aperture::parse); empty = by channel names
};

struct EvalResult {
  Scores learned, linear, cohen_massaro;
  std::array<double, 4> coverage{};  ///< exact, class, pooled, linear
  std::size_t phones = 0;
  std::vector<double> times;                                  ///< the scored frames
  Eigen::MatrixXd truth, pred_learned, pred_linear, pred_cm;  ///< #scored frames by #C
  std::vector<std::string> channels;
  std::string aperture;  ///< the lip aperture the bilabial score read
};

template <class M>
EvalResult evaluate(const M& model, const MotionTrack& motion, const PhoneSequence& phones,
                    const EvalOptions& o = {}) {
  if (!model.info.key_shapes)
    throw OptionError("evaluate: the model has no key shapes (learn it with coart learn)");
  const auto& ks = *model.info.key_shapes;
  std::vector<Eigen::Index> cols;
  for (const auto& c : ks.channels) {
    const Eigen::Index i = motion.channel_index(c);
    if (i < 0)
      throw DimensionError(motion.source + ": no channel '" + c +
                           "', which the model was trained on");
    cols.push_back(i);
  }
  const FilledTrack filled = fill_gaps(select_channels(motion, cols), 0.1);
  const MotionTrack& m = filled.track;
  EvalResult r;
  r.channels = ks.channels;
  // the lip aperture first: a bad expression fails before any work
  const Aperture ap = o.aperture.empty() ? Aperture::for_channels(ks.channels)
                                         : Aperture::parse(o.aperture, ks.channels);
  r.aperture = ap.expression;
  // samples: the phone midpoints in motion time
  std::vector<double> st;
  std::vector<PhoneId> ids;
  for (const auto& p : phones.phones) {
    if (p.start < o.range_start - 1e-9 || p.end > o.range_end + 1e-9) continue;
    const double t = p.mid() + model.info.lag;
    if (m.times.empty() || t < m.times.front() || t > m.times.back()) continue;
    if (p.id >= model.info.phones.size())
      throw DimensionError("evaluate: phone id beyond the model's phone set");
    st.push_back(t);
    ids.push_back(p.id);
  }
  r.phones = st.size();
  if (st.size() < 2) throw OptionError("evaluate: fewer than two test phones inside the motion");
  // the scored frames
  Eigen::Index first = -1, last = -1;
  for (std::size_t f = 0; f < m.times.size(); ++f)
    if (m.times[f] >= st.front() && m.times[f] <= st.back()) {
      if (first < 0) first = static_cast<Eigen::Index>(f);
      last = static_cast<Eigen::Index>(f);
    }
  const Eigen::Index n = last - first + 1;
  r.times.assign(m.times.begin() + first, m.times.begin() + last + 1);
  r.truth = m.values.middleRows(first, n);
  if (!r.truth.allFinite())
    throw NumericError(motion.source + ": missing values inside the scored span");
  auto nearest = [&](double t) {
    auto it = std::lower_bound(r.times.begin(), r.times.end(), t);
    if (it == r.times.end()) return static_cast<Eigen::Index>(r.times.size() - 1);
    if (it != r.times.begin() && t - *(it - 1) < *it - t) --it;
    return static_cast<Eigen::Index>(it - r.times.begin());
  };
  // key shapes per sample: `keys` for the baselines, `learned_keys` for the learned method
  const auto rows = static_cast<Eigen::Index>(st.size());
  const auto width = static_cast<Eigen::Index>(ks.channels.size());
  Eigen::MatrixXd keys(rows, width), learned_keys;
  const Eigen::RowVectorXd mu = ks.pca_mean.transpose();
  if (o.keys == KeySource::oracle) {
    for (std::size_t i = 0; i < st.size(); ++i) {
      const Eigen::RowVectorXd f = r.truth.row(nearest(st[i]));
      keys.row(static_cast<Eigen::Index>(i)) =
          (f - mu) * ks.pca_basis * ks.pca_basis.transpose() + mu;
    }
  } else {
    const Eigen::MatrixXd phone_keys = data_key_shapes(model.info);
    for (std::size_t i = 0; i < st.size(); ++i)
      keys.row(static_cast<Eigen::Index>(i)) = phone_keys.row(ids[i]);
  }
  learned_keys = keys;
  if (o.keys == KeySource::solved) {
    if (ks.solved.rows() != static_cast<Eigen::Index>(model.info.phones.size()))
      throw OptionError("evaluate: the model has no solved key shapes (coart learn --preset best)");
    for (std::size_t i = 0; i < st.size(); ++i)
      learned_keys.row(static_cast<Eigen::Index>(i)) = ks.solved.row(ids[i]);
  }
  // Blend about the training mean: the curves were learned on centred PCA coefficients, so a
  // weight sum below 1 means "toward the mean face", not toward all-zero channels.
  const Eigen::VectorXd origin = ks.pca_mean;
  auto centred = [&](const Eigen::MatrixXd& k) {
    std::vector<Eigen::VectorXd> v;
    for (Eigen::Index i = 0; i < k.rows(); ++i) v.push_back(k.row(i).transpose() - origin);
    return v;
  };
  const std::vector<Eigen::VectorXd> base_vectors = centred(keys),
                                     learned_vectors = centred(learned_keys);
  auto render_plan = [&](const Plan<M>& plan, const std::vector<Eigen::VectorXd>& vectors) {
    std::vector<const Eigen::VectorXd*> ptrs;
    for (const auto& k : vectors) ptrs.push_back(&k);
    Renderer<Plan<M>> rd;
    Eigen::MatrixXd out(n, width);
    Eigen::VectorXd frame(width);
    for (Eigen::Index f = 0; f < n; ++f) {
      rd.frame(plan, std::span<const Eigen::VectorXd* const>(ptrs), vectors.front(),
               r.times[static_cast<std::size_t>(f)], frame);
      out.row(f) = (frame + origin).transpose();
    }
    return out;
  };
  Planner<M> planner(model, o.plan);
  const auto plan = planner.plan(st, ids);
  r.coverage = plan.coverage();
  r.pred_learned = render_plan(plan, learned_vectors);
  r.pred_linear = render_plan(linear_plan<M>(st, ids), base_vectors);
  CohenMassaro cm;
  cm.theta = model.info.cm_theta;
  cm.c = model.info.cm_c;
  r.pred_cm = cm.render(st, keys, r.times);

  std::vector<Eigen::Index> bilabial;
  const auto& ps = model.info.phones;
  for (std::size_t i = 0; i < st.size(); ++i) {
    const auto& name = ps[ids[i]];
    if (name == "P" || name == "B" || name == "M") bilabial.push_back(nearest(st[i]));
  }
  r.learned = score(r.pred_learned, r.truth, 0, n - 1, bilabial, ap);
  r.linear = score(r.pred_linear, r.truth, 0, n - 1, bilabial, ap);
  r.cohen_massaro = score(r.pred_cm, r.truth, 0, n - 1, bilabial, ap);
  return r;
}

/// Fit Cohen-Massaro's theta and c on training utterances (lag applied) with the given phone
/// key shapes (#phones by #C, channel space): grid search minimizing the training RMSE.
inline CohenMassaro fit_cohen_massaro(const std::vector<Eigen::MatrixXd>& channels,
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

}  // namespace coart
