// The bodies of coart/learn/fit_blends.hpp (core/precompiled.hpp).
#include <coart/learn/fit_blends.hpp>

#include <coart/learn/key_shapes.hpp>

#include <array>

namespace coart {

COART_FUNCTION_BODY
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

COART_FUNCTION_BODY
KeyRidgeSearch choose_key_ridge(const std::vector<BlendPiece>& pieces, const Eigen::MatrixXd& prior,
                                const Eigen::VectorXd& origin, int folds,
                                std::vector<double> ridges) {
  if (folds < 2) throw OptionError("choosing the key ridge: at least 2 folds");
  KeyRidgeSearch s;
  s.ridges = ridges;
  std::vector<double> se(ridges.size(), 0.0);
  double cells = 0;
  for_each_fold(pieces, folds, [&](const auto& outside, const auto& inside) {
    std::vector<BlendMatrix> train;
    for (const auto& p : outside) train.push_back(linear_blend(p.sample_times, p.times));
    for (std::size_t r = 0; r < ridges.size(); ++r) {
      const Eigen::MatrixXd keys = solve_blend_keys(outside, train, prior, origin, ridges[r]);
      for (const auto& p : inside) {
        const Eigen::MatrixXd pred =
            linear_blend(p.sample_times, p.times).apply(detail::sample_keys(p, keys), origin);
        se[r] += (pred - p.frames).squaredNorm();
        if (r == 0) cells += static_cast<double>(p.frames.size());
      }
    }
  });
  if (!(cells > 0)) throw OptionError("choosing the key ridge: too little training data to fold");
  std::size_t best = 0;
  for (std::size_t r = 0; r < ridges.size(); ++r) {
    s.rmse.push_back(std::sqrt(se[r] / cells));
    if (s.rmse[r] < s.rmse[best]) best = r;
  }
  s.best = ridges[best];
  return s;
}

COART_FUNCTION_BODY
ExponentChoice choose_dominance_exponent(const std::vector<BlendPiece>& pieces,
                                         const ModelInfo& info, const Eigen::MatrixXd& prior,
                                         const Eigen::VectorXd& origin, DominanceFitOptions d,
                                         int folds) {
  if (folds < 2) throw OptionError("choosing the dominance exponent: at least 2 folds");
  std::array<double, 2> se{};
  double cells = 0;
  for_each_fold(pieces, folds, [&](const auto& outside, const auto& inside) {
    for (std::size_t v = 0; v < 2; ++v) {
      d.per_class_c = v == 1;
      const DominanceFitResult r = fit_dominance(outside, info, prior, origin, d);
      for (const auto& p : inside) {
        const Eigen::MatrixXd pred = r.dominance.blend(dominance_samples(p, info), p.times)
                                         .apply(detail::sample_keys(p, r.keys), origin);
        se[v] += (pred - p.frames).squaredNorm();
        if (v == 0) cells += static_cast<double>(p.frames.size());
      }
    }
  });
  if (!(cells > 0))
    throw OptionError("choosing the dominance exponent: too little training data to fold");
  ExponentChoice c;
  c.rmse_shared = std::sqrt(se[0] / cells);
  c.rmse_per_class = std::sqrt(se[1] / cells);
  c.per_class = c.rmse_per_class < c.rmse_shared;
  return c;
}

namespace detail {
/// A piece's linear blend (linear_blend of its samples at its frames).
inline BlendMatrix piece_linear_blend(const BlendPiece& p) {
  return linear_blend(p.sample_times, p.times);
}

/// The options of the learned dominance blend ("dominance"): the features o asks for; with
/// o.learned_c == Learn::by_folds the exponent per class or shared as the folds choose (the
/// choice into `exponent`).
COART_FUNCTION
DominanceFitOptions learned_dominance_options(const std::vector<BlendPiece>& pieces,
                                              const ModelInfo& info, const Eigen::MatrixXd& means,
                                              const Eigen::VectorXd& origin, double ridge,
                                              const BlendFitOptions& o,
                                              std::optional<ExponentChoice>& exponent) {
  DominanceFitOptions learned;
  learned.per_class_c = o.learned_c == Learn::yes;
  learned.timing = o.learned_timing;
  learned.undershoot = o.learned_undershoot;
  if (o.learned_c == Learn::by_folds) {
    if (o.progress) o.progress("choosing the dominance exponent by cross-validation");
    DominanceFitOptions d = learned;
    d.key_ridge = ridge;
    d.shrink = o.shrink;
    d.iterations = o.iterations;
    exponent = choose_dominance_exponent(pieces, info, means, origin, d, o.folds);
    learned.per_class_c = exponent->per_class;
  }
  return learned;
}

/// What every method's fit in fit_blends() shares: the training pieces, the phone means and
/// the PCA origin they are solved about, the ridge, the options.
struct BlendFitSetup {
  const ModelInfo& info;
  const ModelInfo::KeyShapes& ks;
  const std::vector<BlendPiece>& pieces;
  const Eigen::MatrixXd& means;
  const Eigen::VectorXd& origin;
  const BlendFitOptions& o;
  double ridge = 0;

  void say(const std::string& m) const {
    if (o.progress) o.progress(m);
  }
  /// The blend's output gain and articulation, by cross-validation with its own blending.
  template <class BlendOf>
  void fit_gain(ModelInfo::Blend& bl, BlendOf&& blend_of) const {
    say("cross-validating the output gain of " + bl.name());
    GainFit g = cross_validate_gain(pieces, blend_of, means, origin, ridge, o.folds, o.range_target,
                                    o.articulation_cost);
    if (!o.gain) {  // the keys as solved, articulated from the range ratio they keep
      g.gain.setOnes();
      g.range_ratio = g.solved_range_ratio;
      g.articulation = g.solved_articulation;
    }
    bl.gain = g.gain;
    bl.articulation = g.articulation;
    bl.keys = scale_about(bl.keys, origin, g.gain);
  }
};

/// Key shapes through the training PCA, like the phone means.
COART_FUNCTION
Eigen::MatrixXd through_pca(const BlendFitSetup& s, const Eigen::MatrixXd& k) {
  const Eigen::RowVectorXd mu = s.origin.transpose();
  return pca_reconstruct(s.ks, k.rowwise() - mu);
}

/// Linear blending with key shapes solved for it.
COART_FUNCTION
ModelInfo::Blend fit_linear_blend(const BlendFitSetup& s) {
  s.say("solving key shapes for linear blending");
  std::vector<BlendMatrix> w;
  for (const auto& p : s.pieces) w.push_back(piece_linear_blend(p));
  ModelInfo::Blend lin;
  lin.method = BlendMethod::linear;
  lin.linear = true;
  lin.keys = through_pca(s, solve_blend_keys(s.pieces, w, s.means, s.origin, s.ridge));
  s.fit_gain(lin, piece_linear_blend);
  return lin;
}

/// A dominance blend (`method`) fitted with the options `d`, its key shapes solved with it.
COART_FUNCTION
ModelInfo::Blend fit_dominance_blend(const BlendFitSetup& s, BlendMethod method,
                                     DominanceFitOptions d) {
  s.say("fitting " + std::string(blend_method_name(method)));
  d.key_ridge = s.ridge;
  d.shrink = s.o.shrink;
  d.iterations = s.o.iterations;
  const DominanceFitResult r = fit_dominance(s.pieces, s.info, s.means, s.origin, d);
  ModelInfo::Blend bl;
  bl.method = method;
  bl.dominance = r.dominance;
  bl.keys = through_pca(s, r.keys);
  s.fit_gain(bl, [&](const BlendPiece& p) {
    return r.dominance.blend(dominance_samples(p, s.info), p.times);
  });
  return bl;
}
}  // namespace detail

COART_FUNCTION_BODY
BlendFit fit_blends(const Dataset& ds, double lag, const ModelInfo& info,
                    const BlendFitOptions& o) {
  if (!info.key_shapes) throw OptionError("fitting blends: the model has no phone-mean keys");
  const auto& ks = *info.key_shapes;
  const std::vector<BlendPiece> pieces = blend_pieces(ds, lag);
  if (pieces.empty()) throw OptionError("fitting blends: no training piece has two samples");
  const Eigen::MatrixXd means = data_key_shapes(info);
  detail::BlendFitSetup s{info, ks, pieces, means, ks.pca_mean, o, 0};
  BlendFit fit;
  if (o.ridge > 0) {
    fit.ridge = o.ridge;
  } else {
    s.say("choosing the key-shape ridge by cross-validation");
    fit.search = choose_key_ridge(pieces, means, s.origin, o.folds);
    fit.ridge = fit.search.best;
  }
  s.ridge = fit.ridge;
  fit.blends.push_back(detail::fit_linear_blend(s));
  DominanceFitOptions shared;
  shared.per_class = false;
  fit.blends.push_back(detail::fit_dominance_blend(s, BlendMethod::cohen_massaro_shared, shared));
  fit.blends.push_back(
      detail::fit_dominance_blend(s, BlendMethod::cohen_massaro, DominanceFitOptions{}));
  if (o.learned) {
    const DominanceFitOptions learned = detail::learned_dominance_options(
        pieces, info, means, s.origin, fit.ridge, o, fit.exponent);
    if (learned.per_class_c || learned.timing || learned.undershoot) {
      fit.blends.push_back(detail::fit_dominance_blend(s, BlendMethod::dominance, learned));
    } else {  // nothing beyond per-class alpha and theta: the full-strength fit itself
      ModelInfo::Blend bl = fit.blends.back();
      bl.method = BlendMethod::dominance;
      fit.blends.push_back(std::move(bl));
    }
  }
  return fit;
}
}  // namespace coart
