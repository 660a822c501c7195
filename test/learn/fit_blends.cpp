#include <coart/learn/fit_blends.hpp>

#include "../synth/beat_model.hpp"

#include <doctest/doctest.h>

#include <random>

namespace {
// Random phones of the model's phone set laid end to end, and frames at 100 fps.
coart::BlendPiece random_piece(const coart::ModelInfo& info, unsigned seed, int phones) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(1, static_cast<int>(info.phones.size()) - 1);
  std::uniform_int_distribution<int> dur(4, 12);
  coart::BlendPiece p;
  double t = 0;
  for (int i = 0; i < phones; ++i) {
    const double d = dur(rng) / 100.0;
    p.sample_times.push_back(t + d / 2);
    p.durations.push_back(d);
    p.phones.push_back(static_cast<coart::PhoneId>(pick(rng)));
    t += d;
  }
  for (double x = p.sample_times.front(); x <= p.sample_times.back(); x += 0.01)
    p.times.push_back(x);
  return p;
}
Eigen::MatrixXd random_keys(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd k(rows, cols);
  for (Eigen::Index i = 0; i < k.size(); ++i) k.data()[i] = g(rng);
  return k;
}
double training_rmse(const std::vector<coart::BlendPiece>& pieces, const coart::ModelInfo& info,
                     const coart::ModelInfo::Blend& b, const Eigen::VectorXd& origin) {
  double se = 0, n = 0;
  for (const auto& p : pieces) {
    const coart::BlendMatrix w =
        b.linear ? coart::linear_blend(p.sample_times, p.times)
                 : b.dominance.blend(coart::dominance_samples(p, info), p.times);
    se += (w.apply(coart::detail::sample_keys(p, b.keys), origin) - p.frames).squaredNorm();
    n += static_cast<double>(p.frames.size());
  }
  return std::sqrt(se / n);
}
}  // namespace

TEST_CASE("solve_blend_keys recovers the keys of linearly blended frames") {
  const auto m = coart::learn<coart::TriphoneModel>({});
  const auto P = static_cast<Eigen::Index>(m.info.phones.size());
  const Eigen::MatrixXd truth = random_keys(P, 3, 7);
  coart::BlendPiece p = random_piece(m.info, 3, 400);
  const coart::BlendMatrix w = coart::linear_blend(p.sample_times, p.times);
  const Eigen::VectorXd origin = Eigen::Vector3d(0.5, -1, 2);
  p.frames = w.apply(coart::detail::sample_keys(p, truth), origin);
  const Eigen::MatrixXd prior = Eigen::MatrixXd::Zero(P, 3);
  const Eigen::MatrixXd k = coart::solve_blend_keys({p}, {w}, prior, origin, 1e-6);
  for (std::size_t i = 1; i < m.info.phones.size(); ++i) {
    CAPTURE(i);
    CHECK((k.row(static_cast<Eigen::Index>(i)) - truth.row(static_cast<Eigen::Index>(i))).norm() <
          1e-4);
  }
  CHECK_THROWS_AS(coart::solve_blend_keys({p}, {w}, prior, origin, 0), coart::OptionError);
  CHECK_THROWS_AS(coart::solve_blend_keys({p}, {}, prior, origin, 1), coart::DimensionError);
}

TEST_CASE("fit_dominance recovers per-class dominance rates from frames it made") {
  const auto m = coart::learn<coart::TriphoneModel>({});
  const auto P = static_cast<Eigen::Index>(m.info.phones.size());
  const std::size_t V = m.info.classes.size();
  REQUIRE(V > 2);
  coart::Dominance truth;
  truth.theta.assign(V, 12.0);
  truth.theta[m.info.class_of_phone(m.info.phones.size() > 1 ? 1 : 0)] = 30.0;
  truth.c = {1.0};
  const Eigen::MatrixXd keys = random_keys(P, 2, 11);
  const Eigen::VectorXd origin = Eigen::Vector2d::Zero();
  std::vector<coart::BlendPiece> pieces{random_piece(m.info, 5, 600)};
  for (auto& p : pieces)
    p.frames = truth.blend(coart::dominance_samples(p, m.info), p.times)
                   .apply(coart::detail::sample_keys(p, keys), origin);
  coart::DominanceFitOptions o;
  o.shrink = 1e-4;
  o.iterations = 25;
  const auto r = coart::fit_dominance(pieces, m.info, keys, origin, o);
  CHECK(r.rmse < 0.05 * r.shared_rmse + 1e-6);
  // alpha and theta trade off inside normalization; the dominance at 50 ms is what is identified
  const auto v = m.info.class_of_phone(1);
  const auto other = static_cast<coart::VisemeId>((v + 1) % V);
  auto ratio = [&](const coart::Dominance& d) { return d(v, 0.05) / d(other, 0.05); };
  CHECK(ratio(r.dominance) == doctest::Approx(ratio(truth)).epsilon(0.1));
}

TEST_CASE(
    "on the bundled take every baseline's fit lowers its training error below the shared "
    "version, with one cross-validated ridge for all") {
  const auto& b = coart_test::beat_model();
  coart::BlendFitOptions o;
  o.iterations = 3;  // enough to show the descent; the tool uses more
  o.learned_c = coart::Learn::yes;
  const coart::BlendFit fit = coart::fit_blends(b.dataset, b.lag, b.model.info, o);
  CHECK(fit.search.ridges.size() == fit.search.rmse.size());
  CHECK(std::find(fit.search.ridges.begin(), fit.search.ridges.end(), fit.ridge) !=
        fit.search.ridges.end());
  coart::ModelInfo info = b.model.info;
  info.blends = fit.blends;
  const auto* shared = info.blend(coart::BlendMethod::cohen_massaro_shared);
  const auto* full = info.blend(coart::BlendMethod::cohen_massaro);
  const auto* learned = info.blend(coart::BlendMethod::dominance);
  const auto* linear = info.blend(coart::BlendMethod::linear);
  REQUIRE((shared && full && learned && linear));
  CHECK(shared->dominance.shared());
  CHECK(full->dominance.theta.size() == info.classes.size());
  CHECK(learned->dominance.c.size() == info.classes.size());  // the exponent per class
  const auto pieces = coart::blend_pieces(b.dataset, b.lag);
  const Eigen::VectorXd& origin = info.key_shapes->pca_mean;
  const double e_shared = training_rmse(pieces, info, *shared, origin);
  const double e_full = training_rmse(pieces, info, *full, origin);
  const double e_learned = training_rmse(pieces, info, *learned, origin);
  MESSAGE("training RMSE: shared "
          << e_shared << ", per class " << e_full << ", learned " << e_learned << ", linear "
          << training_rmse(pieces, info, *linear, origin) << " (ridge " << fit.ridge << ")");
  CHECK(e_full < e_shared);
  CHECK(e_learned < e_shared);
  // keys solved for linear blending fit the training frames better than the phone means do
  coart::ModelInfo::Blend means = *linear;
  means.keys = coart::data_key_shapes(info);
  CHECK(training_rmse(pieces, info, *linear, origin) < training_rmse(pieces, info, means, origin));
}

TEST_CASE("the folds choose a per-class exponent when the frames have one, and not for noise") {
  const auto m = coart::learn<coart::TriphoneModel>({});
  const auto P = static_cast<Eigen::Index>(m.info.phones.size());
  const std::size_t V = m.info.classes.size();
  const Eigen::MatrixXd keys = random_keys(P, 2, 13);
  const Eigen::VectorXd origin = Eigen::Vector2d::Zero();
  coart::DominanceFitOptions o;
  o.shrink = 1e-3;
  o.iterations = 12;
  auto frames_of = [&](const coart::Dominance& d, double noise, unsigned seed) {
    std::vector<coart::BlendPiece> pieces{random_piece(m.info, seed, 500)};
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0, noise);
    for (auto& p : pieces) {
      p.frames = d.blend(coart::dominance_samples(p, m.info), p.times)
                     .apply(coart::detail::sample_keys(p, keys), origin);
      for (Eigen::Index i = 0; i < p.frames.size(); ++i) p.frames.data()[i] += g(rng);
    }
    return pieces;
  };
  coart::Dominance per_class;  // soft and sharp dominance alternating over the classes
  per_class.theta.assign(V, 20.0);
  per_class.c.resize(V);
  for (std::size_t v = 0; v < V; ++v) per_class.c[v] = v % 2 ? 0.5 : 2.0;
  const auto a =
      coart::choose_dominance_exponent(frames_of(per_class, 0.01, 17), m.info, keys, origin, o, 4);
  MESSAGE("per-class truth: held-out " << a.rmse_shared << " shared, " << a.rmse_per_class
                                       << " per class");
  CHECK(a.per_class);
  CHECK(a.rmse_per_class < 0.8 * a.rmse_shared);

  coart::Dominance shared;  // one exponent, and frames mostly noise: a per-class c fits noise
  shared.theta.assign(V, 20.0);
  shared.c = {1.0};
  const auto b =
      coart::choose_dominance_exponent(frames_of(shared, 0.5, 19), m.info, keys, origin, o, 4);
  MESSAGE("shared truth: held-out " << b.rmse_shared << " shared, " << b.rmse_per_class
                                    << " per class");
  CHECK_FALSE(b.per_class);
  CHECK(b.rmse_shared <= b.rmse_per_class);
  CHECK_THROWS_AS(
      coart::choose_dominance_exponent(frames_of(shared, 0, 1), m.info, keys, origin, o, 1),
      coart::OptionError);
}

TEST_CASE("cross_validate_gain finds the scale that keys pulled to a shrunken prior miss") {
  const auto m = coart::learn<coart::TriphoneModel>({});
  const auto P = static_cast<Eigen::Index>(m.info.phones.size());
  const Eigen::MatrixXd truth = random_keys(P, 3, 21);
  const Eigen::VectorXd origin = Eigen::Vector3d(0.2, -1, 3);
  std::vector<coart::BlendPiece> pieces{random_piece(m.info, 9, 800)};
  auto linear = [](const coart::BlendPiece& p) {
    return coart::linear_blend(p.sample_times, p.times);
  };
  for (auto& p : pieces) p.frames = linear(p).apply(coart::detail::sample_keys(p, truth), origin);
  // a prior at half (channel 0), a quarter (1) and all (2) of each key's motion; a huge ridge
  // keeps the keys at the prior, so the held-out scale is exactly 2, 4 and 1
  Eigen::MatrixXd prior = truth.rowwise() - origin.transpose();
  prior.col(0) *= 0.5;
  prior.col(1) *= 0.25;
  prior.rowwise() += origin.transpose();
  // no cap on the articulation's cost here (checked below)
  const coart::GainFit g =
      coart::cross_validate_gain(pieces, linear, prior, origin, 1e12, 4, 0.8, INFINITY);
  CHECK(g.gain[0] == doctest::Approx(2).epsilon(1e-4));
  CHECK(g.gain[1] == doctest::Approx(4).epsilon(1e-4));
  CHECK(g.gain[2] == doctest::Approx(1).epsilon(1e-4));
  CHECK(g.range_ratio == doctest::Approx(1).epsilon(1e-3));  // the gained output is the truth
  CHECK(g.solved_range_ratio == doctest::Approx((0.5 + 0.25 + 1) / 3).epsilon(1e-3));
  CHECK(g.articulation == 1);  // already past the 0.8 target
  CHECK(g.solved_articulation == doctest::Approx(0.8 / ((0.5 + 0.25 + 1) / 3)).epsilon(1e-3));
  // a target above what the fit keeps asks for more motion (no cost cap)
  const coart::GainFit more =
      coart::cross_validate_gain(pieces, linear, prior, origin, 1e12, 4, 1.5, INFINITY);
  CHECK(more.articulation == doctest::Approx(1.5).epsilon(1e-3));
  // the default cap: articulating the shrunken keys to the 0.8 target costs more than 20% of
  // held-out RMSE here, so the articulation stops where the cost is exactly 20%
  CHECK(g.solved_articulation_cost > 1.2);
  const coart::GainFit capped =
      coart::cross_validate_gain(pieces, linear, prior, origin, 1e12, 4, 0.8);
  CHECK(capped.solved_articulation > 1.05);
  CHECK(capped.solved_articulation < g.solved_articulation);
  CHECK(capped.solved_articulation_cost == doctest::Approx(1.2).epsilon(1e-6));
  CHECK(capped.articulation == 1);  // the gained output needs none
  // scale_about applies a gain about the origin
  const Eigen::MatrixXd scaled = coart::scale_about(prior, origin, g.gain);
  CHECK((scaled - truth).cwiseAbs().maxCoeff() < 1e-6);
  CHECK_THROWS_AS(coart::cross_validate_gain(pieces, linear, prior, origin, 1, 1),
                  coart::OptionError);
}
