#include <coart/learn/solve_key_shapes.hpp>
#include <coart/synth/render.hpp>

#include "../synth/beat_model.hpp"

#include <doctest/doctest.h>

#include <random>

TEST_CASE("solved key shapes recover the true keys of linearly blended data") {
  // Frames made by linear blending of known keys between phone midpoints; a model without curves
  // plans linear segments, so least squares must give back the keys of every phone used.
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  auto m = coart::learn<coart::TriphoneModel>({});
  const Eigen::Index P = static_cast<Eigen::Index>(m.info.phones.size()), C = 4;
  Eigen::MatrixXd truth(P, C);
  for (Eigen::Index i = 0; i < truth.size(); ++i) truth.data()[i] = g(rng);
  coart::Dataset ds;
  ds.channels = {"a", "b", "c", "d"};
  coart::DatasetPiece piece;
  std::uniform_int_distribution<int> pick(1, 12), dur(4, 9);
  double t = 0;
  for (int i = 0; i < 200; ++i) {
    const double d = dur(rng) / 50.0;
    piece.phones.phones.push_back({static_cast<coart::PhoneId>(pick(rng)), t, t + d, ""});
    t += d;
  }
  const auto& ph = piece.phones.phones;
  piece.channels.resize(static_cast<Eigen::Index>(t * 100), C);
  for (Eigen::Index f = 0; f < piece.channels.rows(); ++f) {
    const double tf = static_cast<double>(f) / 100;
    piece.times.push_back(tf);
    std::size_t i = 0;
    while (i + 2 < ph.size() && ph[i + 1].mid() <= tf) ++i;
    const double u = std::clamp((tf - ph[i].mid()) / (ph[i + 1].mid() - ph[i].mid()), 0.0, 1.0);
    piece.channels.row(f) = (1 - u) * truth.row(ph[i].id) + u * truth.row(ph[i + 1].id);
  }
  ds.pieces.push_back(piece);
  coart::ModelInfo::KeyShapes ks;
  ks.channels = ds.channels;
  ks.means = Eigen::MatrixXd::Zero(P, C);  // a prior far from the truth
  ks.counts.assign(static_cast<std::size_t>(P), 1);
  ks.pca_mean = Eigen::VectorXd::Zero(C);
  ks.pca_basis = Eigen::MatrixXd::Identity(C, C);
  m.info.key_shapes = ks;
  coart::SolveKeyOptions o;
  o.ridge = 1e-6;
  o.plan = coart::PlanOptions::paper();
  const Eigen::MatrixXd solved = coart::solve_key_shapes(m, ds, 0.0, o);
  for (coart::PhoneId p = 1; p <= 12; ++p) CHECK((solved.row(p) - truth.row(p)).norm() < 1e-4);
  CHECK(solved.row(20).norm() < 1e-12);  // a phone never used keeps its prior
  o.ridge = 0;
  CHECK_THROWS_AS(coart::solve_key_shapes(m, ds, 0.0, o), coart::OptionError);
}

TEST_CASE("on BEAT, solved key shapes fit the training frames better than the phone means") {
  const auto& b = coart_test::beat_model();
  auto m = b.model;
  const Eigen::MatrixXd solved = coart::solve_key_shapes(m, b.dataset, b.lag);
  REQUIRE(solved.rows() == static_cast<Eigen::Index>(m.info.phones.size()));
  CHECK(solved.allFinite());
  // training RMSE of the model's own synthesis with either key set
  auto training_rmse = [&](const Eigen::MatrixXd& keys) {
    coart::Planner<coart::TriphoneModel> planner(m);
    double se = 0;
    std::size_t n = 0;
    for (const auto& piece : b.dataset.pieces) {
      std::vector<double> st;
      std::vector<coart::PhoneId> ids;
      for (const auto& p : piece.phones.phones)
        if (p.mid() + b.lag >= piece.times.front() && p.mid() + b.lag <= piece.times.back())
          st.push_back(p.mid() + b.lag), ids.push_back(p.id);
      const auto plan = planner.plan(st, ids);
      coart::Renderer<coart::Plan<coart::TriphoneModel>> r;
      for (std::size_t f = 0; f < piece.times.size(); ++f) {
        const auto w = r.weights(plan, piece.times[f]);
        if (w.count == 0) continue;
        Eigen::RowVectorXd v = m.info.key_shapes->pca_mean.transpose();
        for (int k = 0; k < w.count; ++k)
          v += w.weight[static_cast<std::size_t>(k)] *
               (keys.row(ids[static_cast<std::size_t>(w.sample[static_cast<std::size_t>(k)])]) -
                m.info.key_shapes->pca_mean.transpose());
        se += (v - piece.channels.row(static_cast<Eigen::Index>(f))).squaredNorm();
        n += static_cast<std::size_t>(v.size());
      }
    }
    return std::sqrt(se / static_cast<double>(n));
  };
  const double with_means = training_rmse(coart::data_key_shapes(m.info));
  const double with_solved = training_rmse(solved);  // ridge 300, the default
  coart::SolveKeyOptions loose;
  loose.ridge = 1;
  const double with_loose = training_rmse(coart::solve_key_shapes(m, b.dataset, b.lag, loose));
  MESSAGE("training RMSE: phone means " << with_means << ", solved (ridge 300) " << with_solved
                                        << ", solved (ridge 1) " << with_loose);
  CHECK(with_solved < with_means);
  CHECK(with_loose < with_solved);
  CHECK(with_loose < 0.98 * with_means);
}
