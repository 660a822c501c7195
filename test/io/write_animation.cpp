#include <coart/io/blendshape_csv.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/io/write_animation.hpp>
#include <coart/model/model_file.hpp>

#include "../test_rigs.hpp"

#include <doctest/doctest.h>
#include <boost/hana/define_struct.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {
/// 10 frames at 10 fps over jawOpen, mouthClose (and `extra`): the first half weighs AA most,
/// the second half M.
coart::Animation test_animation(const std::vector<std::string>& extra = {}) {
  coart::Animation a;
  a.fps = 10;
  a.channels = {"jawOpen", "mouthClose"};
  a.channels.insert(a.channels.end(), extra.begin(), extra.end());
  const Eigen::Index n = 10, c = static_cast<Eigen::Index>(a.channels.size());
  a.values.resize(n, c);
  a.weight_begin.push_back(0);
  for (Eigen::Index f = 0; f < n; ++f) {
    a.times.push_back(0.1 * static_cast<double>(f));
    const float w = f < 5 ? 0.8f : 0.3f;  // AA's weight; M has the rest
    for (Eigen::Index j = 0; j < c; ++j) a.values(f, j) = 0.01 * static_cast<double>(f + 3 * j);
    a.weights.push_back({1, w});
    a.weights.push_back({2, 1 - w});
    a.weight_begin.push_back(static_cast<std::uint32_t>(a.weights.size()));
  }
  return a;
}
const std::vector<std::string> key_names{"sil", "AA", "M"};

struct Folder {
  fs::path dir = fs::temp_directory_path() / "coart_write_animation_test";
  Folder() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string operator/(const char* name) const { return (dir / name).string(); }
  std::size_t files() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
  }
};
}  // namespace

TEST_CASE("animation_format: by the extension, then the layout; a mismatch names the path") {
  using coart::AnimationFormat, coart::AnimationLayout;
  const coart::AnimationWriteOptions automatic;
  CHECK(coart::animation_format("a.csv", automatic) == AnimationFormat::curves_csv);
  CHECK(coart::animation_format("a.JSON", automatic) == AnimationFormat::curves_json);
  CHECK(coart::animation_format("a.tsv", automatic) == AnimationFormat::rhubarb_tsv);
  CHECK(coart::animation_format("dir.v2/a.glb", automatic) == AnimationFormat::glb);
  coart::AnimationWriteOptions o;
  o.layout = *coart::animation_layout_named("livelink");
  CHECK(coart::animation_format("a.csv", o) == AnimationFormat::live_link_csv);
  CHECK_THROWS_WITH_AS(coart::animation_format("a.json", o),
                       "coart: a.json: Live Link Face CSV is written as .csv", coart::OptionError);
  CHECK_THROWS_AS(coart::animation_format("a.glb", o), coart::OptionError);
  o.layout = AnimationLayout::rhubarb;
  CHECK(coart::animation_format("a.txt", o) == AnimationFormat::rhubarb_tsv);
  CHECK(coart::animation_format("a.json", o) == AnimationFormat::rhubarb_json);
  CHECK_THROWS_AS(coart::animation_format("a.csv", o), coart::OptionError);
  o.oculus_visemes = true;
  CHECK_THROWS_WITH_AS(coart::animation_format("a.tsv", o),
                       "coart: a.tsv: mouth cues are chosen from the phones; visemes do not apply",
                       coart::OptionError);
  CHECK_THROWS_WITH_AS(coart::animation_format("a.fbx", automatic),
                       "coart: a.fbx: unknown output format (use .csv, .json, .glb, or .tsv, .xml "
                       "or .dat for mouth cues)",
                       coart::OptionError);
  // Rhubarb's XML and DAT: by their extension, or under the rhubarb layout
  CHECK(coart::animation_format("a.XML", automatic) == AnimationFormat::rhubarb_xml);
  CHECK(coart::animation_format("a.dat", automatic) == AnimationFormat::rhubarb_dat);
  o.oculus_visemes = false;
  CHECK(coart::animation_format("a.dat", o) == AnimationFormat::rhubarb_dat);
  CHECK_THROWS_WITH_AS(coart::animation_format("a.glb", o),
                       "coart: a.glb: format rhubarb writes .tsv, .json, .xml or .dat, not a rig",
                       coart::OptionError);
  o.rhubarb_dat.frame_rate = 12;
  CHECK_THROWS_WITH_AS(coart::animation_format("a.dat", o),
                       "coart: a.dat: Rhubarb DAT: frame rate 12: expected 24 to 100 frames per "
                       "second",
                       coart::OptionError);
  CHECK(coart::animation_format("a.xml", o) == AnimationFormat::rhubarb_xml);  // DAT's only
  CHECK_THROWS_AS(coart::animation_format("csv", automatic), coart::OptionError);
  CHECK_FALSE(coart::animation_layout_named("fbx"));
}

TEST_CASE("write_animation: curves as CSV, read back; nothing on disk before commit") {
  const Folder tmp;
  const coart::Animation a = test_animation();
  coart::OutputSet out;
  const auto w = coart::write_animation(out, tmp / "a.csv", {a, key_names}, {});
  CHECK(w.format == coart::AnimationFormat::curves_csv);
  CHECK(w.summary.empty());
  CHECK_FALSE(fs::exists(tmp / "a.csv"));
  out.commit();
  const coart::MotionTrack t = coart::read_blendshape_csv(tmp / "a.csv");
  CHECK(t.channels == a.channels);
  CHECK(t.times == a.times);
  CHECK(t.values == a.values);  // shortest round-trip digits: exact
}

TEST_CASE("write_animation: JSON curves with the key-shape names and the sparse weights") {
  const Folder tmp;
  const coart::Animation a = test_animation();
  coart::OutputSet out;
  coart::write_animation(out, tmp / "a.json", {a, key_names}, {});
  out.commit();
  const nlohmann::json j = coart::parse_json(coart::read_file(tmp / "a.json"), "a.json");
  CHECK(j["key_shapes"] == nlohmann::json(key_names));
  REQUIRE(j["weights"].size() == 10);
  CHECK(j["weights"][0][0][0] == 1);
  CHECK(j["weights"][0][0][1].get<double>() == doctest::Approx(0.8));
  CHECK(j["weights"][9][1][0] == 2);
  CHECK(j["weights"][9][1][1].get<double>() == doctest::Approx(0.7));
  REQUIRE(j["frames"].size() == 10);
  CHECK(j["frames"][4][1].get<double>() == a.values(4, 1));
  CHECK(j["channels"] == nlohmann::json(a.channels));
  CHECK(coart::read_file(tmp / "a.json").back() == '\n');
  // the far tails of a blend are written as 0, in the weights and in the curves
  coart::Animation dust = a;
  dust.weights[0].weight = 3e-25f;
  dust.values(0, 0) = -3e-25;
  dust.values(0, 1) = 2e-6;
  const nlohmann::json d = coart::animation_json(dust, key_names);
  CHECK(d["weights"][0][0][1] == 0);
  CHECK(d["frames"][0][0] == 0);
  CHECK(d["frames"][0][1] == 2e-6);
  CHECK(d.dump().find("e-25") == std::string::npos);
}

TEST_CASE(
    "write_animation: Live Link Face CSV, read back, with the channels it has no column for") {
  const Folder tmp;
  const coart::Animation a = test_animation({"notAShape"});
  coart::AnimationWriteOptions o;
  o.layout = coart::AnimationLayout::live_link;
  coart::OutputSet out;
  const auto w = coart::write_animation(out, tmp / "ll.csv", {a, key_names}, o);
  out.commit();
  CHECK(w.format == coart::AnimationFormat::live_link_csv);
  CHECK(w.dropped_channels == std::vector<std::string>{"notAShape"});
  const coart::MotionTrack t = coart::read_blendshape_csv(tmp / "ll.csv");
  CHECK(t.frames() == 10);
  Eigen::Index jaw = -1;
  for (std::size_t c = 0; c < t.channels.size(); ++c)
    if (coart::equals_ci(t.channels[c], "jawOpen")) jaw = static_cast<Eigen::Index>(c);
  REQUIRE(jaw >= 0);
  for (Eigen::Index f = 0; f < 10; ++f) CHECK(t.values(f, jaw) == doctest::Approx(a.values(f, 0)));
  CHECK(t.times[9] == doctest::Approx(0.9));
}

TEST_CASE("write_animation: Rhubarb mouth cues as TSV and JSON, parsed back") {
  const Folder tmp;
  const coart::Animation a = test_animation();
  const auto expected = coart::animation_mouth_cues(a, key_names, 0.9, "GHX");
  REQUIRE(expected.size() == 2);
  CHECK(expected[0].shape == coart::rhubarb_shape("AA"));
  CHECK(expected[1].shape == 'A');  // M: closed lips
  coart::OutputSet out;
  const auto tsv = coart::write_animation(out, tmp / "cues.tsv", {a, key_names}, {});
  coart::AnimationWriteOptions o;
  o.layout = coart::AnimationLayout::rhubarb;
  o.sound_file = "speech.wav";
  const auto json = coart::write_animation(out, tmp / "cues.json", {a, key_names}, o);
  out.commit();
  CHECK(tsv.format == coart::AnimationFormat::rhubarb_tsv);
  CHECK(json.format == coart::AnimationFormat::rhubarb_json);
  CHECK(tsv.summary["mouth_cues"] == 2);
  CHECK(coart::parse_mouth_cues(coart::read_file(tmp / "cues.tsv"), "cues.tsv") == expected);
  const std::string j = coart::read_file(tmp / "cues.json");
  CHECK(coart::parse_mouth_cues(j, "cues.json") == expected);
  CHECK(j.find("speech.wav") != std::string::npos);
  // XML and DAT: the same cues as the library's writers give them
  coart::OutputSet more;
  o.layout = coart::AnimationLayout::automatic;
  o.rhubarb_dat = {.frame_rate = 30, .preston_blair = true};
  const auto xml = coart::write_animation(more, tmp / "cues.xml", {a, key_names}, o);
  const auto dat = coart::write_animation(more, tmp / "cues.dat", {a, key_names}, o);
  more.commit();
  CHECK(xml.format == coart::AnimationFormat::rhubarb_xml);
  CHECK(dat.format == coart::AnimationFormat::rhubarb_dat);
  CHECK(dat.summary["mouth_cues"] == 2);
  CHECK(coart::read_file(tmp / "cues.xml") == coart::mouth_cues_xml(expected, "speech.wav"));
  CHECK(coart::read_file(tmp / "cues.dat") ==
        coart::mouth_cues_dat(expected, "GHX", o.rhubarb_dat));
  CHECK(coart::read_file(tmp / "cues.dat") == "MohoSwitch1\n1 AI\n16 MBP\n28 rest\n");
}

TEST_CASE("write_animation: the rig .glb animated; a bad rig fails and leaves no file") {
  const Folder tmp;
  const std::string rig = tmp / "rig.glb";
  coart::write_file_atomically(rig,
                               coart::test::make_rig({{"face", {"jawOpen", "mouthClose", "x"}}}));
  const coart::Animation a = test_animation();
  coart::PhoneSequence phones;
  phones.phones.push_back({0, 0, 0.5, "AA"});
  phones.phones.push_back({0, 0.5, 0.9, "M"});
  coart::AnimationWriteOptions o;
  o.rig = rig;
  {
    coart::OutputSet out;
    const auto w = coart::write_animation(out, tmp / "a.glb", {a, key_names, &phones}, o);
    out.commit();
    CHECK(w.format == coart::AnimationFormat::glb);
    CHECK(w.summary["rig"]["animated"] == 2);
    CHECK(w.summary["rig"]["targets"] == 3);
    CHECK(w.summary["rig"]["path"] == rig);
    CHECK_FALSE(w.rig_report.empty());
    const coart::Glb g = coart::parse_glb(coart::read_file(tmp / "a.glb"), "a.glb");
    REQUIRE(g.doc["animations"].size() == 1);
    CHECK(g.doc["animations"][0]["name"] == "coart");
    CHECK(g.doc["animations"][0]["extras"]["phones"].size() == 2);
    // the same bytes as animation_rig() gives
    CHECK(coart::animation_rig({a, key_names, &phones}, o).glb == coart::read_file(tmp / "a.glb"));
  }
  const std::size_t before = tmp.files();
  coart::write_file_atomically(tmp / "broken.glb", "not a glb");
  o.rig = tmp / "broken.glb";
  {
    coart::OutputSet out;
    CHECK_THROWS_AS(coart::write_animation(out, tmp / "b.glb", {a, key_names}, o),
                    coart::ParseError);
  }
  CHECK_FALSE(fs::exists(tmp / "b.glb"));
  CHECK(tmp.files() == before + 1);  // the broken rig only: no temporary left
  o.rig.clear();
  coart::OutputSet out;
  CHECK_THROWS_AS(coart::write_animation(out, tmp / "c.glb", {a, key_names}, o),
                  coart::OptionError);
}

TEST_CASE("write_animation: Oculus viseme weights are the blend weights summed per class") {
  const Folder tmp;
  const coart::Animation a = test_animation();
  coart::AnimationWriteOptions o;
  o.oculus_visemes = true;
  coart::OutputSet out;
  // the weights must name ARPAbet phones
  CHECK_THROWS_AS(coart::write_animation(out, tmp / "v.csv", {a, {}}, o), coart::OptionError);
  const std::vector<std::string> other{"sil", "AA", "mmm"};
  CHECK_THROWS_WITH_AS(coart::write_animation(out, tmp / "v.csv", {a, other}, o),
                       doctest::Contains("'mmm' is not an ARPAbet phone"), coart::OptionError);
  // the 15 weights are written instead of the channels: aa = AA's weight, PP = M's
  const auto w = coart::write_animation(out, tmp / "v.csv", {a, key_names}, o);
  out.commit();
  CHECK(w.summary["visemes"]["set"] == "oculus");
  const coart::MotionTrack t = coart::read_blendshape_csv(tmp / "v.csv");
  CHECK(t.channels == std::vector<std::string>(coart::oculus_viseme_targets.begin(),
                                               coart::oculus_viseme_targets.end()));
  REQUIRE(t.frames() == 10);
  CHECK(t.values(0, 10) == doctest::Approx(0.8));  // viseme_aa
  CHECK(t.values(0, 1) == doctest::Approx(0.2));   // viseme_PP
  CHECK(t.values(9, 10) == doctest::Approx(0.3));
  CHECK(t.values(9, 1) == doctest::Approx(0.7));
  CHECK(std::abs(t.values(0, 0)) < 1e-6);  // sil: nothing left
  CHECK((t.values.array() >= 0).all());
  CHECK((t.values.array() <= 1).all());
}

TEST_CASE("every writer's morph weights are in [0, 1], mouthClose at most jawOpen, after gains") {
  // the bundled model on the bundled take, with gains far past the capture's range
  const std::string root = std::string(COART_TEST_DATA) + "/../../examples/assets/";
  const auto m = coart::model_from_bytes<coart::TriphoneModel>(
      coart::read_file(root + "default.coart"), "default.coart");
  const auto phones = coart::read_textgrid(std::string(COART_TEST_DATA) +
                                           "/beat-reamey-26-103/26_reamey_0_103_103_head.TextGrid");
  auto keys = coart::KeySet::from_model(m.info, coart::KeySet::Kind::solved, "dominance");
  keys.articulate(Eigen::VectorXd::Constant(static_cast<Eigen::Index>(keys.channels.size()), 3));
  keys.set_rest(Eigen::VectorXd::Zero(keys.phone_keys.cols()));
  keys.lo.resize(0);  // no training range: the rules of weights alone
  keys.hi.resize(0);
  keys.set_gain("M", 4, m.info);
  keys.set_gain("class:aa", 3, m.info);
  coart::SynthOptions so;
  so.dominance = m.info.blend(coart::BlendMethod::dominance)->dominance;
  const coart::Animation a = coart::synthesize(m, phones, keys, so);
  auto column = [](const std::vector<std::string>& channels, const char* name) {
    for (std::size_t c = 0; c < channels.size(); ++c)
      if (coart::equals_ci(channels[c], name)) return static_cast<Eigen::Index>(c);
    return Eigen::Index{-1};
  };
  auto check_rules = [&](const Eigen::MatrixXd& v, const std::vector<std::string>& channels,
                         const char* what) {
    CAPTURE(what);
    REQUIRE(v.rows() == static_cast<Eigen::Index>(a.times.size()));
    CHECK(v.minCoeff() >= 0);
    CHECK(v.maxCoeff() <= 1);
    const Eigen::Index close = column(channels, "mouthClose"), jaw = column(channels, "jawOpen");
    REQUIRE(close >= 0);
    REQUIRE(jaw >= 0);
    CHECK((v.col(close).array() <= v.col(jaw).array() + 1e-6).all());
  };
  // the gains do reach the limits
  CHECK(a.values.maxCoeff() == doctest::Approx(1));
  check_rules(a.values, a.channels, "synthesis");
  const Folder tmp;
  const std::string rig = tmp / "rig.glb";
  coart::write_file_atomically(rig, coart::test::make_rig({{"face", {"jawOpen", "mouthClose"}}}));
  coart::OutputSet out;
  coart::AnimationWriteOptions o;
  coart::write_animation(out, tmp / "a.csv", {a, m.info.phones}, o);
  coart::write_animation(out, tmp / "a.json", {a, m.info.phones}, o);
  o.rig = rig;
  coart::write_animation(out, tmp / "a.glb", {a, m.info.phones}, o);
  o.layout = coart::AnimationLayout::live_link;
  coart::write_animation(out, tmp / "ll.csv", {a, m.info.phones}, o);
  out.commit();
  const auto csv = coart::read_blendshape_csv(tmp / "a.csv");
  check_rules(csv.values, csv.channels, "CSV");
  const auto json = nlohmann::json::parse(coart::read_file(tmp / "a.json"));
  Eigen::MatrixXd jv(static_cast<Eigen::Index>(json["frames"].size()), a.values.cols());
  for (Eigen::Index f = 0; f < jv.rows(); ++f)
    for (Eigen::Index c = 0; c < jv.cols(); ++c)
      jv(f, c) =
          json["frames"][static_cast<std::size_t>(f)][static_cast<std::size_t>(c)].get<double>();
  check_rules(jv, json["channels"].get<std::vector<std::string>>(), "JSON");
  const auto llf = coart::read_blendshape_csv(tmp / "ll.csv");
  check_rules(llf.values, llf.channels, "Live Link Face CSV");
  const auto glb = coart::test::animation_weights(coart::read_file(tmp / "a.glb"), "coart", 0);
  REQUIRE(glb.size() == 2 * a.times.size());
  Eigen::MatrixXd g(static_cast<Eigen::Index>(a.times.size()), 2);
  for (Eigen::Index f = 0; f < g.rows(); ++f)
    for (Eigen::Index t = 0; t < 2; ++t) g(f, t) = glb[static_cast<std::size_t>(2 * f + t)];
  check_rules(g, {"jawOpen", "mouthClose"}, "glb");
}

namespace {
struct WrittenMouth {  // the channels of test_animation(), as a struct of float weights
  BOOST_HANA_DEFINE_STRUCT(WrittenMouth, (float, jawOpen), (float, mouthClose));
};
}  // namespace

TEST_CASE("write_animation: frames of a K that names its channels are written as its curves") {
  // the test animation's frames as structs (exact in float: written as the same numbers)
  const coart::Animation channels = [] {
    auto a = test_animation();
    a.values = a.values.cast<float>().cast<double>();
    return a;
  }();
  coart::AnimationOf<WrittenMouth> mouth;
  mouth.fps = channels.fps;
  mouth.channels = {"jawOpen", "mouthClose"};
  mouth.times = channels.times;
  mouth.weight_begin = channels.weight_begin;
  mouth.weights = channels.weights;
  for (Eigen::Index f = 0; f < channels.values.rows(); ++f)
    mouth.frames.push_back(
        {static_cast<float>(channels.values(f, 0)), static_cast<float>(channels.values(f, 1))});
  const coart::Animation back = coart::channel_animation(mouth);
  CHECK(back.channels == channels.channels);
  CHECK(back.values == channels.values);
  CHECK(coart::animation_json(mouth, key_names) == coart::animation_json(channels, key_names));
  Folder d;
  for (const char* name : {"a.csv", "a.json", "a.tsv"}) {
    CAPTURE(name);
    coart::OutputSet out;
    const std::string theirs = d / name, mine = d / (std::string("struct_") + name).c_str();
    coart::write_animation(out, theirs, {.animation = channels, .key_shapes = key_names}, {});
    coart::write_animation(
        out, mine,
        coart::AnimationSourceOf<WrittenMouth>{.animation = mouth, .key_shapes = key_names}, {});
    out.commit();
    CHECK(coart::read_file(mine) == coart::read_file(theirs));  // byte for byte
  }
}
