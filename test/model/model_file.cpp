#include <coart/learn/learner.hpp>
#include <coart/model/data_key_shapes.hpp>
#include <coart/model/model_file.hpp>

#include "../io/malformed.hpp"
#include "../learn/synthetic.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <functional>

namespace {
coart::TriphoneModel synthetic_model() {
  const auto s = coart_test::make_synthetic(6, 200, 5, 0.01, 21);
  coart::LearnOptions o;
  o.shrink = 0.5;
  auto m = coart::learn<coart::TriphoneModel>({s.utterance}, o);
  m.info.lag = 0.15;
  m.info.cm_theta = 14;
  coart::ModelInfo::KeyShapes ks;
  ks.channels = {"a", "b", "c"};
  ks.means = Eigen::MatrixXd::Random(static_cast<Eigen::Index>(m.info.phones.size()), 3);
  ks.means.row(5).setConstant(std::nan(""));
  ks.counts.assign(m.info.phones.size(), 2);  // phone 5's NaN mean loads as 0 samples
  ks.pca_mean = Eigen::Vector3d(1, 2, 3);
  ks.pca_basis = Eigen::MatrixXd::Identity(3, 2);
  ks.solved = Eigen::MatrixXd::Random(static_cast<Eigen::Index>(m.info.phones.size()), 3);
  ks.solved_ridge = 300;
  m.info.key_shapes = ks;
  return m;
}
}  // namespace

TEST_CASE("model file round trip: tables, pooled and class curves, options, key shapes") {
  const auto m = synthetic_model();
  const std::string bytes = coart::model_to_bytes(m);
  const auto back = coart::model_from_bytes<coart::TriphoneModel>(bytes, "m.coart");
  CHECK(back.info.phones == m.info.phones);
  CHECK(back.info.shrink == 0.5);
  CHECK(back.info.lag == 0.15);
  CHECK(back.info.cm_theta == 14);
  CHECK(back.counts() == m.counts());
  CHECK(back.class_table<3>().size() == m.class_table<3>().size());
  for (const auto& [k, e] : m.table<3>()) {
    const auto* f = back.table<3>().find(k);
    REQUIRE(f != nullptr);
    CHECK(f->count == e.count);
    for (int j = 0; j < 3; ++j)
      CHECK((f->curves[static_cast<std::size_t>(j)].coeffs() -
             e.curves[static_cast<std::size_t>(j)].coeffs())
                .cwiseAbs()
                .maxCoeff() <
            1e-5 * (1 + e.curves[static_cast<std::size_t>(j)].coeffs().cwiseAbs().maxCoeff()));
  }
  CHECK(back.pooled<2>().points == m.pooled<2>().points);
  REQUIRE(back.info.key_shapes.has_value());
  CHECK(back.info.key_shapes->channels == m.info.key_shapes->channels);
  CHECK(std::isnan(back.info.key_shapes->means(5, 0)));
  CHECK(back.info.key_shapes->counts[5] == 0);
  // a phone whose every sample was missing (a NaN mean with a count) loads as never sampled
  auto nan_mean = m;
  nan_mean.info.key_shapes->means.row(1).setConstant(std::nan(""));
  const auto loaded =
      coart::model_from_bytes<coart::TriphoneModel>(coart::model_to_bytes(nan_mean), "nan.coart");
  CHECK(loaded.info.key_shapes->counts[1] == 0);
  CHECK(coart::data_key_shapes(loaded.info).allFinite());
  CHECK(back.info.key_shapes->pca_basis.isApprox(m.info.key_shapes->pca_basis));
  CHECK(back.info.key_shapes->solved.isApprox(m.info.key_shapes->solved, 1e-6));
  CHECK(back.info.key_shapes->solved_ridge == 300);
}

TEST_CASE("model files: another version, a truncated file, a flipped byte, the wrong type") {
  const std::string bytes = coart::model_to_bytes(synthetic_model());
  std::string v2 = bytes;
  v2[8] = 9;
  std::string degree0 = bytes;
  degree0[12] = 0;
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x10);
  const std::vector<coart_test::Malformed> cases = {
      {"empty", "", "byte 0: not a coart model file"},
      {"not a model", "hello world, this is text", "not a coart model file"},
      {"another version", v2, "byte 8: model file version 9; this coart reads versions 1 to 7"},
      {"degree byte 0", degree0, "byte 12: the degree byte is 0; a model's degree is 1 to 8"},
      {"truncated", bytes.substr(0, bytes.size() - 100), "checksum mismatch"},
      {"flipped byte", flipped, "checksum mismatch"},
  };
  coart_test::check_malformed(cases, "m.coart", [](const std::string& in, const std::string& src) {
    coart::model_from_bytes<coart::TriphoneModel>(in, src);
  });
  CHECK_THROWS_WITH_AS(
      coart::model_from_bytes<coart::DiphoneModel>(bytes, "m.coart"),
      "coart: m.coart: model has degree 3 and max order 3; expected degree 3 and max order 2",
      coart::ParseError);
  const auto h = coart::peek_model_file(bytes, "m.coart");
  CHECK(h.degree == 3);
  CHECK(h.max_order == 3);
}

TEST_CASE("version-1 model files keep loading") {
  // test/data/models/v1-synthetic.coart was written by coart 0.1 with model file version 1 (from
  // the synthetic model above, before version 2 added the Cohen-Massaro fit); it must still load.
  const auto path = coart_test::data_path("models/v1-synthetic.coart");
  REQUIRE(std::filesystem::exists(path));
  const auto m = coart::load_model<coart::TriphoneModel>(path);
  CHECK(m.info.lag == 0.15);
  CHECK(m.info.shrink == 0.5);
  CHECK(m.table<2>().size() == synthetic_model().table<2>().size());
  CHECK(m.info.key_shapes.has_value());
  CHECK(m.info.cm_theta == 20);  // version 1 has no fitted baseline: the defaults
}

TEST_CASE("version-2 model files (no solved key shapes) keep loading") {
  // A version-2 file is the version-3 layout without the solved-key-shape flag byte; version 3
  // is version 4 without its blends (f64 ridge, u8 count); version 4 is version 5 without the
  // channel-range flag (and without gain flags, which only blends with keys have); version 5 is
  // version 6 without the normalization byte; version 6 is version 7 without the context flag.
  auto m = synthetic_model();
  m.info.key_shapes->solved.resize(0, 0);
  std::string bytes = coart::model_to_bytes(m);
  REQUIRE(bytes[bytes.size() - 5] == 0);  // no context keys: version 7 ends with that flag
  bytes.erase(bytes.size() - 5, 1);
  REQUIRE(bytes[bytes.size() - 5] == 0);  // not normalized: version 6 ends with that byte
  bytes.erase(bytes.size() - 5, 1);
  REQUIRE(bytes[bytes.size() - 5] == 0);  // no channel range: version 5 ends with its flag
  bytes.erase(bytes.size() - 5, 1);
  REQUIRE(bytes[bytes.size() - 5] == 0);  // no blends
  bytes.erase(bytes.size() - 13, 9);
  REQUIRE(bytes[bytes.size() - 5] == 0);  // the solved flag
  bytes.erase(bytes.size() - 5, 1);
  bytes[8] = 2;
  const std::uint32_t crc =
      coart::detail::crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  const auto back = coart::model_from_bytes<coart::TriphoneModel>(bytes, "v2.coart");
  CHECK(back.info.cm_theta == 14);
  REQUIRE(back.info.key_shapes.has_value());
  CHECK(back.info.key_shapes->solved.size() == 0);
  // and the same bytes claiming version 3 are one byte short
  bytes[8] = 3;
  const std::uint32_t crc3 =
      coart::detail::crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
  std::memcpy(bytes.data() + bytes.size() - 4, &crc3, 4);
  CHECK_THROWS_AS(coart::model_from_bytes<coart::TriphoneModel>(bytes, "v3.coart"),
                  coart::ParseError);
}

TEST_CASE("version-4 model files carry the fitted blends; bad blend parameters are refused") {
  auto m = synthetic_model();
  coart::ModelInfo::Blend lin;
  lin.method = coart::BlendMethod::linear;
  lin.linear = true;
  lin.keys = Eigen::MatrixXd::Random(static_cast<Eigen::Index>(m.info.phones.size()), 3);
  coart::ModelInfo::Blend dom;
  dom.method = coart::BlendMethod::dominance;
  dom.dominance.theta.assign(m.info.classes.size(), 30.0);
  dom.dominance.alpha.assign(m.info.classes.size(), 1.5);
  dom.dominance.c = {1.25};
  dom.dominance.timing.assign(m.info.classes.size(), 0.4);
  dom.dominance.undershoot = {0.1, -0.2};
  m.info.blends = {lin, dom};
  m.info.blend_ridge = 100;
  const std::string bytes = coart::model_to_bytes(m);
  const auto back = coart::model_from_bytes<coart::TriphoneModel>(bytes, "v4.coart");
  REQUIRE(back.info.blends.size() == 2);
  CHECK(back.info.blend_ridge == 100);
  CHECK(back.info.blend(coart::BlendMethod::linear)->linear);
  CHECK(back.info.blend(coart::BlendMethod::linear)
            ->keys.isApprox(lin.keys.cast<float>().cast<double>()));
  const auto* d = back.info.blend(coart::BlendMethod::dominance);
  REQUIRE(d != nullptr);
  CHECK(d->dominance.theta == dom.dominance.theta);
  CHECK(d->dominance.timing == dom.dominance.timing);
  CHECK(d->dominance.undershoot == dom.dominance.undershoot);
  CHECK(d->keys.size() == 0);
  CHECK(back.info.find_blend("nothing") == nullptr);
  CHECK(back.info.find_blend("dominance") == d);
  // a CRC-valid file whose blend has an infinite rate is refused, naming the blend
  m.info.blends[1].dominance.theta[0] = INFINITY;
  std::string message;
  try {
    coart::model_from_bytes<coart::TriphoneModel>(coart::model_to_bytes(m), "bad.coart");
  } catch (const coart::ParseError& e) {
    message = e.what();
  }
  CHECK(message.find("bad.coart") != std::string::npos);
  CHECK(message.find("blend dominance: theta") != std::string::npos);
  // a blend name that is not a blending method (CRC-valid): refused, naming the file and the name
  m.info.blends[1].dominance.theta[0] = 30;
  std::string renamed = coart::model_to_bytes(m);
  const auto at = renamed.find("dominance");
  REQUIRE(at != std::string::npos);
  renamed.replace(at, 9, "dominanse");
  const std::uint32_t crc =
      coart::detail::crc32(std::string_view(renamed).substr(0, renamed.size() - 4));
  std::memcpy(renamed.data() + renamed.size() - 4, &crc, 4);
  CHECK_THROWS_WITH_AS(coart::model_from_bytes<coart::TriphoneModel>(renamed, "renamed.coart"),
                       doctest::Contains("renamed.coart"), coart::ParseError);
  CHECK_THROWS_WITH_AS(coart::model_from_bytes<coart::TriphoneModel>(renamed, "renamed.coart"),
                       doctest::Contains("blend 'dominanse' is not a blending method"),
                       coart::ParseError);
}

TEST_CASE("version-5/6 model files carry gains, the articulation, the channel range, the frame") {
  auto m = synthetic_model();
  coart::ModelInfo::Blend lin;
  lin.method = coart::BlendMethod::linear;
  lin.linear = true;
  lin.keys = Eigen::MatrixXd::Random(static_cast<Eigen::Index>(m.info.phones.size()), 3);
  lin.gain = Eigen::Vector3d(1.5, 2, 0.75);
  lin.articulation = 1.25;
  m.info.blends = {lin};
  m.info.key_shapes->lo = Eigen::Vector3d(0, -1, 2);
  m.info.key_shapes->hi = Eigen::Vector3d(1, 1, 2.5);
  m.info.key_shapes->frame = {coart::Centre::rest, Eigen::Vector3d(10, -20, 0.5),
                              Eigen::Vector3d(1, 2, 0.25)};
  const auto back = coart::model_from_bytes<coart::TriphoneModel>(coart::model_to_bytes(m), "v5");
  const auto* b = back.info.blend(coart::BlendMethod::linear);
  REQUIRE(b != nullptr);
  CHECK(b->gain == lin.gain);
  CHECK(b->articulation == 1.25);
  CHECK(back.info.key_shapes->lo == m.info.key_shapes->lo);
  CHECK(back.info.key_shapes->hi == m.info.key_shapes->hi);
  CHECK(back.info.key_shapes->frame.centre == coart::Centre::rest);
  CHECK(back.info.key_shapes->frame.offset == m.info.key_shapes->frame.offset);
  CHECK(back.info.key_shapes->frame.scale == m.info.key_shapes->frame.scale);
  // CRC-valid files with a bad gain, articulation or range are refused, naming the field
  auto refused = [](coart::TriphoneModel bad) {
    try {
      coart::model_from_bytes<coart::TriphoneModel>(coart::model_to_bytes(bad), "bad.coart");
    } catch (const coart::ParseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto bad = m;
  bad.info.blends[0].gain[1] = NAN;
  CHECK(refused(bad).find("blend 'linear': a gain is not finite") != std::string::npos);
  bad = m;
  bad.info.blends[0].articulation = 0;
  CHECK(refused(bad).find("the articulation must be > 0") != std::string::npos);
  bad = m;
  bad.info.key_shapes->lo[2] = 3;
  CHECK(refused(bad).find("channel range of 'c' is empty") != std::string::npos);
  bad = m;
  bad.info.key_shapes->frame.scale[1] = 0;
  CHECK(refused(bad).find("the recording scale of 'b' must be > 0") != std::string::npos);
  bad = m;
  bad.info.key_shapes->frame.centre = coart::Centre::none;
  CHECK(refused(bad).find("normalization 1: expected 0, 2 or 3") != std::string::npos);
  bad = m;
  bad.info.key_shapes->hi.resize(2);
  CHECK_THROWS_AS(coart::model_to_bytes(bad), coart::DimensionError);
  bad = m;
  bad.info.key_shapes->frame.offset.resize(2);
  CHECK_THROWS_AS(coart::model_to_bytes(bad), coart::DimensionError);
}

TEST_CASE("CRC-valid model files with bad fields are refused, naming the field") {
  using M = coart::TriphoneModel;
  struct Case {
    const char* what;
    std::function<void(M&)> spoil;
    const char* expect;
  };
  // one coefficient of the first entry of an n-gram table (entries are copied out and back)
  auto spoil_first = [](auto& table, int curve, int coeff, double v) {
    auto [k, e] = *table.begin();
    e.curves[static_cast<std::size_t>(curve)].coeffs()[coeff] = v;
    table[k] = e;
  };
  const std::vector<Case> cases = {
      {"lag NaN", [](M& m) { m.info.lag = std::nan(""); }, "lag: must be a finite number"},
      {"lag 1e300", [](M& m) { m.info.lag = 1e300; },
       "lag: must be a finite number in [-5, 5], not 1e+300"},
      {"shrink inf", [](M& m) { m.info.shrink = INFINITY; }, "lambda (shrink)"},
      {"coverage 2", [](M& m) { m.info.pca_covered = 2; }, "PCA coverage"},
      {"theta 0", [](M& m) { m.info.cm_theta = 0; }, "Cohen-Massaro theta"},
      {"NaN curve", [=](M& m) { spoil_first(m.table<3>(), 1, 2, std::nan("")); },
       "a curve coefficient is not finite"},
      {"inf pooled curve", [](M& m) { m.pooled<2>().curves[0].coeffs()[0] = INFINITY; },
       "the pooled 2-gram: a curve coefficient is not finite"},
      {"NaN class curve", [=](M& m) { spoil_first(m.class_table<2>(), 0, 1, std::nan("")); },
       "the class 2-gram"},
      {"NaN key shape", [](M& m) { m.info.key_shapes->means(1, 2) = std::nan(""); },
       "key shape of phone 'AA'[0][2]: not a finite number"},
      {"every phone mean NaN", [](M& m) { m.info.key_shapes->means.setConstant(std::nan("")); },
       "key shapes: no phone has a key shape (every phone mean is NaN)"},
      {"inf PCA mean", [](M& m) { m.info.key_shapes->pca_mean[1] = INFINITY; },
       "PCA mean[1][0]: not a finite number"},
      {"NaN solved key", [](M& m) { m.info.key_shapes->solved(0, 0) = std::nan(""); },
       "solved key shapes[0][0]"},
      {"0 channels",
       [](M& m) {
         auto& ks = *m.info.key_shapes;
         ks.channels.clear();
         ks.means.resize(ks.means.rows(), 0);
         ks.solved.resize(0, 0);
         ks.pca_mean.resize(0);
         ks.pca_basis.resize(0, 0);
       },
       "key shapes: 0 channels"},
      {"repeated channel", [](M& m) { m.info.key_shapes->channels[2] = "a"; },
       "key-shape channels[2]: 'a' repeats key-shape channels[0]"},
      {"renamed phone", [](M& m) { m.info.phones[3] = m.info.phones[1]; },
       "phones[3]: 'AA' repeats"},
      {"empty phone", [](M& m) { m.info.phones[2] = ""; }, "phones[2]: empty name"},
      {"phone with a space", [](M& m) { m.info.phones[2] = "A A"; }, "phones[2]: not a printable"},
      {"class id out of range",
       [](M& m) {
         auto e = m.class_table<2>().begin()->second;
         m.class_table<2>()[{200, 0}] = e;
       },
       "class id 200 out of range"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.what);
    auto m = synthetic_model();
    c.spoil(m);
    std::string message = "no error";
    try {
      coart::model_from_bytes<M>(coart::model_to_bytes(m), "bad.coart");
    } catch (const coart::ParseError& e) {
      message = e.what();
    }
    CAPTURE(message);
    CHECK(message.rfind("coart: bad.coart: ", 0) == 0);
    CHECK(message.find(c.expect) != std::string::npos);
  }
}

TEST_CASE("version-7 model files carry context keys; a bad context table is refused") {
  using K = coart::ContextKeys::Key;
  auto m = synthetic_model();
  const auto C = static_cast<Eigen::Index>(m.info.key_shapes->channels.size());
  coart::ContextKeys& ck = m.info.key_shapes->context;
  ck.shrink = 10;
  ck.keys = {K{1, 2, 3}, K{1, 2, coart::ContextKeys::any}};  // sorted
  ck.counts = {7, 3};
  ck.offsets = Eigen::MatrixXd::Constant(2, C, 0.25);
  ck.offsets(1, 0) = -0.5;
  const std::string bytes = coart::model_to_bytes(m);
  const auto back = coart::model_from_bytes<coart::TriphoneModel>(bytes, "m.coart");
  const coart::ContextKeys& b = back.info.key_shapes->context;
  CHECK(b.shrink == 10);
  CHECK(b.keys == ck.keys);
  CHECK(b.counts == ck.counts);
  CHECK(b.offsets.isApprox(ck.offsets, 1e-6));
  // a phone id beyond the phone set, with the checksum made right: refused, naming the field
  std::string bad = bytes;
  const std::size_t first_key = bad.size() - 4 - 2 * (3 * 2 + 4 + 4 * static_cast<std::size_t>(C));
  bad[first_key + 2] = static_cast<char>(0xF0);  // the phone of the first context
  const std::uint32_t crc = coart::detail::crc32(std::string_view(bad).substr(0, bad.size() - 4));
  std::memcpy(bad.data() + bad.size() - 4, &crc, 4);
  CHECK_THROWS_WITH_AS(coart::model_from_bytes<coart::TriphoneModel>(bad, "m.coart"),
                       doctest::Contains("context keys"), coart::ParseError);
}
