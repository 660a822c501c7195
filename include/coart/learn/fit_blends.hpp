#pragma once
/// \file fit_blends.hpp
/// The blending methods a model carries beside its curves (ModelInfo::blends), fitted on the same
/// training data, each with key shapes solved for its own blending and one ridge for all:
///
/// | name                   | what                                                            |
/// |------------------------|-----------------------------------------------------------------|
/// | `linear`               | linear interpolation between the phone samples                  |
/// | `cohen_massaro_shared` | one dominance for every phone (theta, c), the classic baseline   |
/// | `cohen_massaro`        | Cohen-Massaro at full strength: alpha, theta per viseme class    |
/// | `dominance`            | coart's learned dominance: per class alpha, theta, c, target     |
/// |                        | timing, and duration undershoot                                 |
///
/// The ridge is chosen by k-fold cross-validation over contiguous time blocks of the training
/// part (choose_key_ridge), with linear blending; it is then used for every method, so that no
/// method gets keys regularized differently from its peers.
///
///     auto blends = coart::fit_blends(dataset, lag, model.info);   // needs phone-mean keys
///     model.info.blends = blends.blends;  model.info.blend_ridge = blends.ridge;

#include <coart/learn/blend_keys.hpp>
#include <coart/learn/fit_dominance.hpp>
#include <coart/learn/key_shapes.hpp>

#include <functional>
#include <vector>

namespace coart {

/// The pieces cut at [t0, t1): `inside` holds the samples and frames within, `outside` the parts
/// before and after (each a piece of its own when it keeps two samples or more).
struct PieceSplit {
  std::vector<BlendPiece> inside, outside;
};

template <class = void>
PieceSplit split_pieces(const std::vector<BlendPiece>& pieces, double t0, double t1) {
  PieceSplit s;
  auto cut = [](const BlendPiece& p, auto&& keep) {
    BlendPiece q;
    for (std::size_t i = 0; i < p.sample_times.size(); ++i)
      if (keep(p.sample_times[i])) {
        q.sample_times.push_back(p.sample_times[i]);
        q.phones.push_back(p.phones[i]);
        q.durations.push_back(p.durations[i]);
      }
    if (q.sample_times.size() >= 2) take_frames_between_samples(p.times, p.frames, q);
    return q;
  };
  auto push = [](std::vector<BlendPiece>& dest, BlendPiece q) {
    if (q.sample_times.size() >= 2 && !q.times.empty()) dest.push_back(std::move(q));
  };
  for (const auto& p : pieces) {
    push(s.inside, cut(p, [&](double t) { return t >= t0 && t < t1; }));
    push(s.outside, cut(p, [&](double t) { return t < t0; }));
    push(s.outside, cut(p, [&](double t) { return t >= t1; }));
  }
  return s;
}

/// The time span [first sample, last sample] of the pieces cut into `folds` contiguous blocks:
/// the block edges (folds + 1 values).
inline std::vector<double> fold_edges(const std::vector<BlendPiece>& pieces, int folds) {
  double a = INFINITY, b = -INFINITY;
  for (const auto& p : pieces) {
    a = std::min(a, p.sample_times.front());
    b = std::max(b, p.sample_times.back());
  }
  std::vector<double> e;
  for (int k = 0; k <= folds; ++k) e.push_back(a + (b - a) * k / folds);
  e.back() = std::nextafter(b, INFINITY);
  return e;
}

struct KeyRidgeSearch {
  double best = 0;
  std::vector<double> ridges, rmse;  ///< cross-validated RMSE per ridge
};

/// The key-shape ridge by k-fold cross-validation over contiguous time blocks, with keys solved
/// for linear blending on the other folds and scored on the held-out fold.
template <class = void>
KeyRidgeSearch choose_key_ridge(const std::vector<BlendPiece>& pieces, const Eigen::MatrixXd& prior,
                                const Eigen::VectorXd& origin, int folds = 4,
                                std::vector<double> ridges = {3, 10, 30, 100, 300, 1000, 3000}) {
  if (folds < 2) throw OptionError("choosing the key ridge: at least 2 folds");
  KeyRidgeSearch s;
  s.ridges = ridges;
  const auto edges = fold_edges(pieces, folds);
  std::vector<double> se(ridges.size(), 0.0);
  double cells = 0;
  for (int k = 0; k < folds; ++k) {
    const PieceSplit sp = split_pieces(pieces, edges[static_cast<std::size_t>(k)],
                                       edges[static_cast<std::size_t>(k) + 1]);
    if (sp.inside.empty() || sp.outside.empty()) continue;
    std::vector<BlendMatrix> train;
    for (const auto& p : sp.outside) train.push_back(linear_blend(p.sample_times, p.times));
    for (std::size_t r = 0; r < ridges.size(); ++r) {
      const Eigen::MatrixXd keys = solve_blend_keys(sp.outside, train, prior, origin, ridges[r]);
      for (const auto& p : sp.inside) {
        const Eigen::MatrixXd pred =
            linear_blend(p.sample_times, p.times).apply(detail::sample_keys(p, keys), origin);
        se[r] += (pred - p.frames).squaredNorm();
        if (r == 0) cells += static_cast<double>(p.frames.size());
      }
    }
  }
  if (!(cells > 0)) throw OptionError("choosing the key ridge: too little training data to fold");
  std::size_t best = 0;
  for (std::size_t r = 0; r < ridges.size(); ++r) {
    s.rmse.push_back(std::sqrt(se[r] / cells));
    if (s.rmse[r] < s.rmse[best]) best = r;
  }
  s.best = ridges[best];
  return s;
}

struct BlendFitOptions {
  double ridge = 0;                 ///< key-shape ridge; 0 = chosen by choose_key_ridge
  int folds = 4;                    ///< for the ridge search
  bool learned = true;              ///< also fit coart's learned dominance blend, with:
  bool learned_c = true;            ///<   the exponent c per class
  bool learned_timing = false;      ///<   the target's position in the phone per class
  bool learned_undershoot = false;  ///<   duration undershoot
  double shrink = 0.1;              ///< toward the shared dominance (fit_dominance)
  int iterations = 10;              ///< optimizer iterations per fit
  std::function<void(const std::string&)> progress;  ///< called before each fit
};

struct BlendFit {
  std::vector<ModelInfo::Blend> blends;
  double ridge = 0;
  KeyRidgeSearch search;  ///< empty when the ridge was given
};

/// Fit every blending method of the table above on the dataset (phones moved by +lag); `info`
/// needs the phone-mean key shapes (phone_mean_key_shapes). Key shapes go through the training
/// PCA, like the phone means.
template <class = void>
BlendFit fit_blends(const Dataset& ds, double lag, const ModelInfo& info,
                    const BlendFitOptions& o = {}) {
  if (!info.key_shapes) throw OptionError("fitting blends: the model has no phone-mean keys");
  const auto& ks = *info.key_shapes;
  const std::vector<BlendPiece> pieces = blend_pieces(ds, lag);
  if (pieces.empty()) throw OptionError("fitting blends: no training piece has two samples");
  const Eigen::MatrixXd means = data_key_shapes(info);
  const Eigen::VectorXd& origin = ks.pca_mean;
  auto say = [&](const std::string& m) {
    if (o.progress) o.progress(m);
  };
  BlendFit fit;
  if (o.ridge > 0) {
    fit.ridge = o.ridge;
  } else {
    say("choosing the key-shape ridge by cross-validation");
    fit.search = choose_key_ridge(pieces, means, origin, o.folds);
    fit.ridge = fit.search.best;
  }
  const Eigen::MatrixXd& b = ks.pca_basis;
  const Eigen::RowVectorXd mu = origin.transpose();
  auto through_pca = [&](const Eigen::MatrixXd& k) -> Eigen::MatrixXd {
    return (((k.rowwise() - mu) * b) * b.transpose()).rowwise() + mu;
  };
  {
    say("solving key shapes for linear blending");
    std::vector<BlendMatrix> w;
    for (const auto& p : pieces) w.push_back(linear_blend(p.sample_times, p.times));
    ModelInfo::Blend lin;
    lin.name = "linear";
    lin.linear = true;
    lin.keys = through_pca(solve_blend_keys(pieces, w, means, origin, fit.ridge));
    fit.blends.push_back(std::move(lin));
  }
  auto dominance = [&](const char* name, DominanceFitOptions d) {
    say(std::string("fitting ") + name);
    d.key_ridge = fit.ridge;
    d.shrink = o.shrink;
    d.iterations = o.iterations;
    const DominanceFitResult r = fit_dominance(pieces, info, means, origin, d);
    ModelInfo::Blend bl;
    bl.name = name;
    bl.dominance = r.dominance;
    bl.keys = through_pca(r.keys);
    fit.blends.push_back(std::move(bl));
  };
  DominanceFitOptions shared;
  shared.per_class = false;
  dominance("cohen_massaro_shared", shared);
  dominance("cohen_massaro", DominanceFitOptions{});
  if (o.learned) {
    DominanceFitOptions learned;
    learned.per_class_c = o.learned_c;
    learned.timing = o.learned_timing;
    learned.undershoot = o.learned_undershoot;
    dominance("dominance", learned);
  }
  return fit;
}

}  // namespace coart
