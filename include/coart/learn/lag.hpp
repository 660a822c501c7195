#pragma once
/// \file lag.hpp
/// Estimating the audio-to-motion lag: learn at each candidate lag and keep the one whose model
/// explains the training motion best.
///
/// Criterion (default, LagCriterion::resynthesis): the mean squared error, in PCA space, of the
/// training frames re-synthesized from their own phone samples with the learned diphone curves
/// (each frame between two samples as F_s(t) P_s + F_e(t) P_e). It rewards a lag at which phone
/// samples land on the mouth shapes that the motion passes through. The paper-faithful
/// alternative (LagCriterion::coarticulation) minimizes the per-point co-articulation fitting
/// error instead; on the bundled BEAT data that criterion is flat/misleading (see
/// docs/learning.md), the resynthesis one finds 0.15 s.

#include <coart/learn/dataset.hpp>
#include <coart/learn/learner.hpp>
#include <coart/model/visit_model_type.hpp>

#include <cmath>
#include <vector>

namespace coart {

enum class LagCriterion { resynthesis, coarticulation };

struct LagOptions {
  double min = -0.3, max = 0.3, step = 0.01;
  LagCriterion criterion = LagCriterion::resynthesis;
  LearnOptions learn{};
};

/// The model that estimate_lag learns at each candidate lag unless told otherwise: cubic curves
/// (the paper's degree) up to diphones, all the resynthesis criterion reads.
using LagSearchModel = Model<Degree<3>, MaxOrder<2>>;

struct LagSearch {
  double best = 0;
  std::vector<double> lags, scores;
};

/// The resynthesis error of a model on utterances: mean over the frames from the first to the
/// last sample of |P_T - (F_s(t) K_s + F_e(t) K_e)|^2, with the pooled diphone curve F and
/// K = each phone's mean sample (its data-driven key shape, PCA space). Phone means
/// make it measure whether the labels land on consistent mouth shapes, which is what the lag
/// changes.
template <class M>
double resynthesis_error(const M& model, const std::vector<Utterance>& us) {
  const std::size_t phones = model.info.phones.size();
  const Eigen::Index k = us.empty() ? 0 : us.front().coeffs.cols();
  std::vector<std::vector<PhoneSample>> all;
  for (const auto& u : us) all.push_back(phone_samples(u.times, u.phones));
  const Eigen::MatrixXd keys =
      phone_means(
          all, [&](std::size_t u) -> const Eigen::MatrixXd& { return us[u].coeffs; }, phones, k)
          .means;
  double sse = 0;
  std::size_t n = 0;
  for (std::size_t ui = 0; ui < us.size(); ++ui) {
    const auto& u = us[ui];
    const auto& s = all[ui];
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
      // the pooled diphone curve: one learned transition shape for all (rare diphones' own
      // curves are too noisy at lambda = 0 to judge a lag by)
      const auto* e = &model.template pooled<2>();
      const double span = s[i + 1].time - s[i].time;
      if (!(span > 0)) continue;
      for (Eigen::Index f = s[i].frame; f < s[i + 1].frame; ++f) {
        const double t = (u.times[static_cast<std::size_t>(f)] - s[i].time) / span;
        const auto w = e->weights(t);
        sse += (u.coeffs.row(f) - w[0] * keys.row(s[i].id) - w[1] * keys.row(s[i + 1].id))
                   .squaredNorm();
        ++n;
      }
    }
  }
  return n ? sse / static_cast<double>(n) : INFINITY;
}

/// Learn M at each lag of o.min..o.max (o.step apart) and score it by o.criterion; any Model
/// type (visit_model_type.hpp picks one at run time), LagSearchModel by default.
template <class M = LagSearchModel>
LagSearch estimate_lag(const Dataset& ds, const LagOptions& o = {}) {
  if (!(o.step > 0) || o.max < o.min) throw OptionError("lag search: bad range or step");
  LagSearch r;
  double best = INFINITY;
  const int steps = static_cast<int>(std::floor((o.max - o.min) / o.step + 1e-9));
  for (int i = 0; i <= steps; ++i) {
    const double lag = o.min + i * o.step;
    const auto us = ds.utterances(lag);
    const M model = learn<M>(us, o.learn);
    const double score = o.criterion == LagCriterion::resynthesis ? resynthesis_error(model, us)
                                                                  : mean_relation_error(model);
    r.lags.push_back(lag);
    r.scores.push_back(score);
    if (score < best) best = score, r.best = lag;
  }
  return r;
}

/// estimate_lag with the model's degree and order at run time, through Types::visit
/// (visit_model_type.hpp: every model type by default, or a part of them to compile fewer).
template <class Types = AllModelTypes>
LagSearch estimate_lag(const Dataset& ds, int degree, int order, const LagOptions& o = {}) {
  return Types::visit(degree, order, [&]<class M>() { return estimate_lag<M>(ds, o); });
}

}  // namespace coart
