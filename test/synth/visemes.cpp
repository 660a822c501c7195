#include <coart/io/textgrid.hpp>
#include <coart/model/model_file.hpp>
#include <coart/synth/synthesize.hpp>
#include <coart/synth/visemes.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {
const coart::TriphoneModel& bundled_model() {
  static const coart::TriphoneModel m = [] {
    const std::string path = std::string(COART_TEST_DATA) + "/../../examples/assets/default.coart";
    return coart::model_from_bytes<coart::TriphoneModel>(coart::detail::read_file(path), path);
  }();
  return m;
}

const std::string viseme_data = std::string(COART_TEST_DATA);
/// The bundled BEAT take and the demo recording, as MFA aligned them.
const char* const viseme_takes[] = {"/beat-reamey-26-103/26_reamey_0_103_103_head.TextGrid",
                                    "/beat2-scott-2/2_scott_0_2_2_cut.TextGrid"};

/// The tool's default synthesis (solved keys for the blend, articulated, silence at the neutral
/// face), by dominance or (`ngram`) by the planned n-gram curves.
coart::Animation viseme_synth_default(const coart::PhoneSequence& phones, bool ngram,
                                      bool weight_rules = true) {
  const auto& m = bundled_model();
  const auto* dom = m.info.blend(coart::BlendMethod::dominance);
  REQUIRE(dom);
  auto keys =
      coart::KeySet::from_model(m.info, coart::KeySet::Kind::solved, ngram ? "" : "dominance");
  if (!ngram)
    keys.articulate(Eigen::VectorXd::Constant(static_cast<Eigen::Index>(keys.channels.size()),
                                              dom->articulation));
  keys.set_rest(Eigen::VectorXd::Zero(keys.phone_keys.cols()));
  if (!weight_rules) keys.weights = false;
  coart::SynthOptions o;
  if (!ngram) o.dominance = dom->dominance;
  return coart::synthesize(m, phones, keys, o);
}

/// At the midpoint of every non-silent phone of 60 ms or more: the share of phones whose own
/// Oculus viseme has the largest weight (weights #frames by 15, frame f at f / fps).
double own_viseme_share(const coart::PhoneSequence& phones, const Eigen::MatrixXd& w, double fps,
                        std::size_t* count = nullptr) {
  const auto& ps = coart::PhoneSet::arpabet();
  const auto& vm = coart::VisemeMap::oculus15();
  std::size_t n = 0, own = 0;
  for (const auto& p : phones.phones) {
    const auto id = ps.find(p.label, coart::LabelDialect::arpabet);
    if (!id || vm.of(*id) == 0 || p.end - p.start < 0.06) continue;
    const auto f = static_cast<Eigen::Index>(std::lround(0.5 * (p.start + p.end) * fps));
    if (f >= w.rows()) continue;
    Eigen::Index best = 0;
    w.row(f).maxCoeff(&best);
    ++n;
    own += best == vm.of(*id);
  }
  if (count) *count = n;
  return n ? static_cast<double>(own) / static_cast<double>(n) : 0;
}
}  // namespace

TEST_CASE("Oculus visemes from the blend: the phone's own viseme weighs most at its midpoint") {
  for (const char* take : viseme_takes)
    for (bool ngram : {false, true}) {
      const std::string name = std::string(take) + (ngram ? ", ngram" : ", dominance");
      CAPTURE(name);
      const auto phones = coart::read_textgrid(viseme_data + take);
      const auto a = viseme_synth_default(phones, ngram);
      const auto v = coart::blend_visemes(a, bundled_model().info.phones);
      REQUIRE(v.weights.rows() == static_cast<Eigen::Index>(a.times.size()));
      REQUIRE(v.weights.cols() == 15);
      CHECK(v.names[12] == "viseme_I");
      // weights in [0, 1], each frame's sum 1 (at most 1 to rounding)
      CHECK(v.weights.minCoeff() >= 0);
      CHECK(v.weights.maxCoeff() <= 1);
      CHECK((v.weights.rowwise().sum().array() <= 1 + 1e-9).all());
      CHECK((v.weights.rowwise().sum().array() >= 1 - 1e-6).all());
      CHECK(v.weights(0, 0) == doctest::Approx(1));  // before the speech: sil
      std::size_t n = 0;
      const double share = own_viseme_share(phones, v.weights, a.fps, &n);
      // the weights fitted to the channels, as before (for the record)
      const auto fit =
          coart::fit_visemes(coart::oculus_viseme_keys(bundled_model().info), a.channels, a.values);
      const double fitted = own_viseme_share(phones, fit.weights, a.fps);
      MESSAGE(name, ": own viseme largest at ", 100 * share, "% of ", n,
              " phones (fitted to the channels: ", 100 * fitted, "%, max weight ",
              fit.weights.maxCoeff(), ", max frame sum ", fit.weights.rowwise().sum().maxCoeff(),
              ")");
      CHECK(n > 80);
      CHECK(share >= 0.9);
    }
}

TEST_CASE("Oculus visemes from the blend: classes summed, negatives 0, sums above 1 scaled") {
  coart::Animation a;
  a.times = {0, 0.1, 0.2, 0.3};
  const std::vector<std::string> phones{"sil", "P", "B", "AA", "UW1", "w"};
  // frame 0: nothing (silence); 1: P + B = PP 0.7, AA 0.2; 2: AA 0.9 + UW 0.6 (sum 1.5);
  // 3: W 0.5, P -0.3 (overshoot)
  a.weight_begin = {0, 0, 3, 5, 7};
  a.weights = {{1, 0.4f}, {2, 0.3f}, {3, 0.2f}, {3, 0.9f}, {4, 0.6f}, {5, 0.5f}, {1, -0.3f}};
  const auto v = coart::blend_visemes(a, phones);
  const auto& w = v.weights;
  CHECK(w(0, 0) == 1);
  CHECK(w.row(0).tail(14).sum() == 0);
  CHECK(w(1, 1) == doctest::Approx(0.7));
  CHECK(w(1, 10) == doctest::Approx(0.2));
  CHECK(w(1, 0) == doctest::Approx(0.1));
  CHECK(w(2, 10) == doctest::Approx(0.6));
  CHECK(w(2, 14) == doctest::Approx(0.4));
  CHECK(std::abs(w(2, 0)) < 1e-9);
  CHECK(w(3, 14) == doctest::Approx(0.5));
  CHECK(w(3, 1) == 0);
  CHECK(w(3, 0) == doctest::Approx(0.5));
  // a weight of a key the phones do not name, or a phone outside ARPAbet
  a.weights[0].phone = 9;
  CHECK_THROWS_AS(coart::blend_visemes(a, phones), coart::DimensionError);
  const std::vector<std::string> other{"sil", "P", "B", "AA", "UW", "xyz"};
  CHECK_THROWS_WITH_AS(coart::blend_visemes(a, other), doctest::Contains("'xyz'"),
                       coart::OptionError);
}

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
  o.dominance = m.info.blend(coart::BlendMethod::dominance)->dominance;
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

TEST_CASE("the tool's default synthesis: mouthClose at most jawOpen, weights in [0, 1]") {
  for (const char* take : viseme_takes) {
    const auto phones = coart::read_textgrid(viseme_data + take);
    auto share_over = [](const coart::Animation& a, double by) {
      Eigen::Index close = -1, jaw = -1;
      for (std::size_t c = 0; c < a.channels.size(); ++c) {
        if (a.channels[c] == "mouthClose") close = static_cast<Eigen::Index>(c);
        if (a.channels[c] == "jawOpen") jaw = static_cast<Eigen::Index>(c);
      }
      REQUIRE(close >= 0);
      REQUIRE(jaw >= 0);
      const auto over = a.values.col(close) - a.values.col(jaw);
      return std::pair{
          static_cast<double>((over.array() > by).count()) / static_cast<double>(a.values.rows()),
          over.maxCoeff()};
    };
    const auto before = share_over(viseme_synth_default(phones, false, false), 0.05);
    const auto a = viseme_synth_default(phones, false);
    const auto after = share_over(a, 0);
    MESSAGE(std::string(take), ": mouthClose above jawOpen by > 0.05 in ", 100 * before.first,
            "% of frames, by up to ", before.second,
            " without the rules; with them: ", 100 * after.first, "% of frames");
    CHECK(after.first == 0);
    CHECK(after.second <= 1e-12);
    CHECK(a.values.minCoeff() >= 0);
    CHECK(a.values.maxCoeff() <= 1);
  }
}
