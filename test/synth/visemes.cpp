#include <coart/io/model_file.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/synth/synthesize.hpp>
#include <coart/synth/visemes.hpp>

#include <doctest/doctest.h>

namespace {
const coart::TriphoneModel& bundled_model() {
  static const coart::TriphoneModel m = [] {
    const std::string path = std::string(COART_TEST_DATA) + "/../../examples/assets/default.coart";
    return coart::model_from_bytes<coart::TriphoneModel>(coart::detail::read_file(path), path);
  }();
  return m;
}
}  // namespace

TEST_CASE("viseme key shapes are the class means of the model's phone means") {
  const auto& m = bundled_model();
  const auto k = coart::oculus_viseme_keys(m.info);
  REQUIRE(k.keys.rows() == 15);
  CHECK(k.names[1] == "viseme_PP");
  CHECK(k.names[12] == "viseme_I");
  const Eigen::MatrixXd phones = coart::data_key_shapes(m.info);
  const auto& ps = coart::PhoneSet::arpabet();
  // PP is P, B, M weighted by their counts
  const auto& counts = m.info.key_shapes->counts;
  Eigen::RowVectorXd pp = Eigen::RowVectorXd::Zero(phones.cols());
  double n = 0;
  for (const char* p : {"P", "B", "M"}) {
    const auto id = *ps.find(p);
    pp += static_cast<double>(counts[id]) * phones.row(id);
    n += counts[id];
  }
  CHECK((k.keys.row(1) - pp / n).norm() < 1e-9);
}

TEST_CASE("a blend of viseme key shapes is fitted back exactly; silence is sil = 1") {
  const auto k = coart::oculus_viseme_keys(bundled_model().info);
  Eigen::MatrixXd y(3, k.keys.cols());
  y.row(0).setZero();
  y.row(1) = k.keys.row(1);                                // PP
  y.row(2) = 0.6 * k.keys.row(10) + 0.3 * k.keys.row(14);  // aa + ou
  const auto fit = coart::fit_visemes(k, k.channels, y);
  CHECK(fit.weights(0, 0) == doctest::Approx(1));
  CHECK(fit.weights.row(0).tail(14).sum() == doctest::Approx(0));
  CHECK(fit.rmse < 1e-6);
  CHECK(fit.weights(1, 1) > 0.5);  // PP dominates its own key
  CHECK((fit.weights.array() >= 0).all());
  // a channel the keys need but the curves lack is an error naming it
  std::vector<std::string> other = k.channels;
  other[0] = "somethingElse";
  CHECK_THROWS_WITH_AS(coart::fit_visemes(k, other, y), doctest::Contains(k.channels[0].c_str()),
                       coart::OptionError);
}

TEST_CASE("Oculus visemes fitted to synthesized ARKit curves: reconstruction RMSE") {
  const auto& m = bundled_model();
  const auto phones = coart::read_textgrid(std::string(COART_TEST_DATA) +
                                           "/beat-reamey-26-103/26_reamey_0_103_103_head.TextGrid");
  auto keys = coart::KeySet::from_model(m.info, coart::KeySet::Kind::solved, "dominance");
  keys.phone_keys.row(0).setZero();  // silence at the neutral face, as the tool's default
  coart::SynthOptions o;
  o.dominance = m.info.blend("dominance")->dominance;
  const auto a = coart::synthesize(m, phones, keys, o);
  const auto fit = coart::fit_visemes(coart::oculus_viseme_keys(m.info), a.channels, a.values);
  MESSAGE("viseme reconstruction RMSE ", fit.rmse, " (curves RMS ", fit.rms, ") over ",
          a.values.rows(), " frames");
  // docs/formats.md#oculus-visemes
  CHECK(fit.rmse < 0.015);  // measured 0.0117, curves RMS 0.164
  CHECK(fit.rms > 0.1);
  CHECK(fit.rmse > 0);
  CHECK((fit.weights.array() >= 0).all());
}
