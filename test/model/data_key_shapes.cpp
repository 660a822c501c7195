// model/data_key_shapes.hpp: key shapes through the PCA, unseen phones from their class or the
// grand mean, with known answers.
#include <coart/model/data_key_shapes.hpp>

#include <doctest/doctest.h>

#include <cmath>

TEST_CASE("pca_reconstruct and data_key_shapes: through the PCA; unseen phones take means") {
  coart::ModelInfo info;
  info.phones = {"sil", "AA", "AE", "B", "M"};
  info.classes = {"sil", "aa", "PP"};
  info.class_of = {0, 1, 1, 2, 2};
  coart::ModelInfo::KeyShapes ks;
  ks.channels = {"a", "b"};
  ks.pca_mean = Eigen::Vector2d(1, 1);
  ks.pca_basis = Eigen::Vector2d(1, 0);  // keeps the first channel only
  Eigen::MatrixXd centred(2, 2);
  centred << 2, 5, -1, 3;
  const Eigen::MatrixXd r = coart::pca_reconstruct(ks, centred);
  CHECK(r.row(0) == Eigen::RowVector2d(3, 1));
  CHECK(r.row(1) == Eigen::RowVector2d(0, 1));
  // means: sil (1 sample), AA (3 samples), B (1 sample); AE and M unseen
  ks.means.resize(5, 2);
  ks.means << 1, 1, 4, 9, NAN, NAN, 8, 9, NAN, NAN;
  ks.counts = {1, 3, 0, 1, 0};
  ks.pca_basis = Eigen::Matrix2d::Identity();  // full: nothing lost
  info.key_shapes = ks;
  const Eigen::MatrixXd k = coart::data_key_shapes(info);
  CHECK(k.row(1).isApprox(Eigen::RowVector2d(4, 9)));
  CHECK(k.row(2).isApprox(k.row(1)));  // AE: its class aa's mean
  CHECK(k.row(4).isApprox(k.row(3)));  // M: its class PP's mean
  info.class_of = {0, 1, 2, 1, 2};     // now M's class holds only unseen AE and M
  const Eigen::MatrixXd g = coart::data_key_shapes(info);
  // the grand mean, weighted by counts: (1*1 + 3*4 + 1*8) / 5, (1 + 27 + 9) / 5
  CHECK(g.row(4).isApprox(Eigen::RowVector2d(21.0 / 5, 37.0 / 5)));
  // a mean that is NaN although counted (every sample missing) is an unseen phone, never a NaN key
  info.class_of = {0, 1, 1, 2, 2};
  info.key_shapes->means.row(3).setConstant(NAN);
  const Eigen::MatrixXd n = coart::data_key_shapes(info);
  CHECK(n.allFinite());
  CHECK(n.row(3).isApprox(Eigen::RowVector2d(13.0 / 4, 28.0 / 4)));  // the grand mean of the rest
  info.key_shapes.reset();
  CHECK_THROWS_AS(coart::data_key_shapes(info), coart::OptionError);
}
