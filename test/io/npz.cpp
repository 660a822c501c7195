#include <coart/io/head_rotations.hpp>
#include <coart/io/npz.hpp>
#include <coart/io/read.hpp>
#include <coart/prep/em_pca.hpp>
#include <coart/prep/motion_track.hpp>

#include "malformed.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace {
const std::string npz_take = coart_test::data_path("beat2-scott-2/2_scott_0_1_1_head.npz");
const std::string grid = coart_test::data_path("beat2-scott-2/2_scott_0_1_1.TextGrid");

std::string unhex(const char* hex) {
  std::string out;
  for (const char* p = hex; p[0] && p[1]; p += 2)
    out += static_cast<char>(std::stoi(std::string(p, 2), nullptr, 16));
  return out;
}

// np.savez_compressed(f, expressions=[[0.5, -1.25, 2.0], [0.25, 0.0, -3.5]] (<f8),
// poses=zeros((2, 69), <f4) with columns 66..68 = [[0.125, -0.5, 1.0], [0.375, 0.5, -1.0]],
// mocap_frame_rate=np.array(60, <i8), model=np.array('smplx2020')): four deflated entries.
const char* deflated_hex =
    "504b030414000000080000002100ac9afa715b000000b00000000f00140065787072657373696f6e732e6e70790100"
    "10"
    "00b0000000000000005b000000000000009bec17ea1b10c9c850c650ad9e925a9c5ca46ea5a06e9366a1aea3a09e96"
    "5f"
    "54529498179f5f94920a12774bcc294e058a17672416a402f91a463a0ac69a3a0ab50a64032e063078600fa1bfec87"
    "d0"
    "0c0e10ea02541c06780e0000504b030414000000080000002100b4412e8960000000a802000009001400706f736573"
    "2e"
    "6e707901001000a80200000000000060000000000000009bec17ea1b10c9c850c650ad9e925a9c5ca46ea5a06e9366"
    "a2"
    "aea3a09e965f54529498179f5f94920a12774bcc294e058a17672416a402f91a463a0a66969a3a0ab50ae4022e8651"
    "00"
    "037640bc9f81a1c17ea01d3278c001509800c3a3613f00504b03041400000008000000210008f757b4460000008800"
    "00"
    "00140014006d6f6361705f6672616d655f726174652e6e707901001000880000000000000046000000000000009bec"
    "17"
    "ea1b10c9c850c650ad9e925a9c5ca46ea5a06e9369a1aea3a09e965f54529498179f5f94920a12774bcc294e058a17"
    "67"
    "2416a402f91a9a3a0ab50a14012e1b06080000504b030414000000080000002100ecd749be55000000a40000000900"
    "14"
    "006d6f64656c2e6e707901001000a40000000000000055000000000000009bec17ea1b10c9c850c650ad9e925a9c5c"
    "a4"
    "6ea5a06e136aa9aea3a09e965f54529498179f5f94920a12774bcc294e058a17672416a402f91a9a3a0ab50a1401ae"
    "62"
    "0606865c202e00e21c20ae006223203640a201504b0102140314000000080000002100ac9afa715b000000b0000000"
    "0f"
    "000000000000000000000080010000000065787072657373696f6e732e6e7079504b01021403140000000800000021"
    "00"
    "b4412e8960000000a802000009000000000000000000000080019c000000706f7365732e6e7079504b010214031400"
    "00"
    "0008000000210008f757b446000000880000001400000000000000000000008001370100006d6f6361705f6672616d"
    "65"
    "5f726174652e6e7079504b0102140314000000080000002100ecd749be55000000a400000009000000000000000000"
    "00"
    "008001c30100006d6f64656c2e6e7079504b05060000000004000400ed000000530200000000";
}  // namespace

TEST_CASE("npz: the BEAT2 FLAME take (stored entries) as motion") {
  const auto t = coart::read_npz_motion(npz_take);
  CHECK(t.frames() == 1200);
  CHECK(t.channel_count() == 103);
  CHECK(t.rate == 30);
  CHECK(t.times.front() == 0);
  CHECK(t.times[30] == doctest::Approx(1.0));
  CHECK(t.times.back() == doctest::Approx(1199.0 / 30));
  CHECK(t.channels[0] == "expr00");
  CHECK(t.channels[99] == "expr99");
  CHECK(t.channels[100] == "jaw.x");
  CHECK(t.channels[102] == "jaw.z");
  CHECK(t.missing_count() == 0);
  CHECK(t.format == "BEAT2 FLAME .npz (expressions + SMPL-X jaw, smplx2020)");
  // known answers, read once with numpy: expressions float64 (exact), poses float32
  CHECK(t.values(0, 0) == 0.2038870034613324);
  CHECK(t.values(0, 99) == 0.3005656306479618);
  CHECK(t.values(600, 5) == 0.6458748132329047);
  CHECK(t.values(1199, 42) == 0.7979296319401203);
  CHECK(t.values(0, 100) == 0.001247570849955082);
  CHECK(t.values(600, 101) == -0.003261706791818142);
  CHECK(t.values(1199, 100) == 0.03256106376647949);
  CHECK(t.values(1199, 102) == 0.0020164093002676964);

  const auto z = coart::read_npz(npz_take);
  REQUIRE(z.find("poses"));
  CHECK(z.find("poses")->shape == std::vector<std::size_t>{1200, 165});
  CHECK(z.find("poses")->descr == "<f4");
  CHECK(z.find("betas")->shape == std::vector<std::size_t>{300});
  CHECK(z.find("gender")->strings == std::vector<std::string>{"neutral"});
  CHECK(z.find("mocap_frame_rate")->values == std::vector<double>{30});
  CHECK(z.find("nothing") == nullptr);
  CHECK(coart::file_kind(npz_take) == coart::FileKind::motion);
}

TEST_CASE("npz: jaw opening peaks at an open vowel, not at a closure (real data)") {
  const auto t = coart::read_npz_motion(npz_take);
  const auto phones = coart::read_alignment(grid);
  const Eigen::Index jaw = t.channel_index("jaw.x");
  Eigen::Index peak;
  t.values.col(jaw).maxCoeff(&peak);
  const double when = t.times[static_cast<std::size_t>(peak)];
  std::string at;
  for (const auto& p : phones.phones)
    if (p.start <= when && when < p.end) at = coart::PhoneSet::arpabet().name(p.id);
  CAPTURE(when);
  CHECK(at == "AO");  // frame 1024, 34.13 s
  // and on average over the take: open vowels open the jaw more than P, B, M
  double open = 0, closed = 0;
  int n_open = 0, n_closed = 0;
  for (const auto& p : phones.phones) {
    const auto f = static_cast<Eigen::Index>(std::lround(p.mid() * t.rate));
    if (f >= t.frames()) continue;
    const std::string name(coart::PhoneSet::arpabet().name(p.id));
    if (name == "AA" || name == "AE" || name == "AO" || name == "AW" || name == "AY")
      open += t.values(f, jaw), ++n_open;
    if (name == "P" || name == "B" || name == "M") closed += t.values(f, jaw), ++n_closed;
  }
  REQUIRE(n_open > 20);
  REQUIRE(n_closed > 20);
  CHECK(open / n_open > 2.5 * (closed / n_closed));
}

TEST_CASE("npz: deflated entries (np.savez_compressed), frame rate from the archive") {
  const auto z = coart::parse_npz(unhex(deflated_hex), "small.npz");
  CHECK(z.arrays.size() == 4);
  CHECK(z.describe() ==
        "expressions (2, 3) <f8, poses (2, 69) <f4, mocap_frame_rate () <i8, model () <U9");
  const auto t = coart::npz_motion(z);
  CHECK(t.channels ==
        std::vector<std::string>{"expr00", "expr01", "expr02", "jaw.x", "jaw.y", "jaw.z"});
  CHECK(t.rate == 60);
  CHECK(t.times[1] == doctest::Approx(1.0 / 60));
  CHECK(t.values(0, 1) == -1.25);
  CHECK(t.values(1, 2) == -3.5);
  CHECK(t.values(0, 3) == 0.125);
  CHECK(t.values(1, 3) == 0.375);
  CHECK(t.values(1, 4) == 0.5);
  CHECK(t.values(1, 5) == -1.0);
}

TEST_CASE("npz: errors name the archive and the entry") {
  const std::string good = unhex(deflated_hex);
  std::string corrupt = good;
  corrupt[120] = static_cast<char>(corrupt[120] ^ 0x55);  // inside the deflated expressions
  coart_test::check_malformed(
      {
          {"not a zip", "\x93NUMPY not a zip", "byte 0: not an .npz"},
          {"truncated", good.substr(0, 300), "not a readable zip archive"},
          {"corrupt deflate data", corrupt, "small.npz/expressions.npy"},
      },
      "small.npz",
      [](const std::string& in, const std::string& src) { coart::parse_npz(in, src); });
  // an archive without motion: mocap_frame_rate only
  coart::NpzArchive z;
  z.source = "empty.npz";
  CHECK_THROWS_WITH_AS(coart::npz_motion(z), doctest::Contains("empty.npz: no motion"),
                       coart::ParseError);
  CHECK_THROWS_WITH_AS(coart::read_motion(npz_take), doctest::Contains("read_npz_motion"),
                       coart::ParseError);
}

TEST_CASE("npz: the FLAME jaw (radians) survives the PCA beside the expressions (real data)") {
  const auto t = coart::read_npz_motion(npz_take);
  REQUIRE(t.units.size() == t.channels.size());
  CHECK(t.units[0].empty());
  CHECK(t.units[100] == "rad");
  const Eigen::Index jx = t.channel_index("jaw.x");
  const Eigen::MatrixXd x = t.values.topRows(900);  // the first 30 s
  const Eigen::MatrixXd c = x.rowwise() - x.colwise().mean();
  auto kept = [&](const coart::Pca& p) {
    const Eigen::MatrixXd r = c * p.basis * p.basis.transpose();
    return 1 - (c.col(jx) - r.col(jx)).squaredNorm() / c.col(jx).squaredNorm();
  };
  const coart::Pca raw = coart::em_pca(x),
                   balanced = coart::weighted_pca(x, coart::channel_weights(x, t.units));
  MESSAGE("jaw.x variance kept: raw " << kept(raw) << " (" << raw.dims() << " dims), balanced "
                                      << kept(balanced) << " (" << balanced.dims() << " dims)");
  CHECK(kept(raw) > 0.95);
  CHECK(kept(balanced) > 0.99);
  CHECK(raw.covered() >= 0.975);
  CHECK(raw.covered() <= 1);
}

TEST_CASE("npz: what an archive inflates to is capped (100x its size + 1 MiB, or the variable)") {
  // 8 MB of zeros deflate to some 8 KB: far more than 100 times the archive plus 1 MiB
  const std::string path =
      (std::filesystem::temp_directory_path() / "coart-test-bomb.npz").string();
  std::string npy = "\x93NUMPY\x01";
  npy += '\0';
  std::string dict = "{'descr': '|u1', 'fortran_order': False, 'shape': (8000000, 1), }";
  while ((10 + dict.size() + 1) % 64) dict += ' ';
  dict += '\n';
  npy += static_cast<char>(dict.size() & 0xff);
  npy += static_cast<char>(dict.size() >> 8);
  npy += dict + std::string(8'000'000, '\0');
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  REQUIRE(z);
  zip_source_t* s = zip_source_buffer(z, npy.data(), npy.size(), 0);
  REQUIRE(zip_file_add(z, "zeros.npy", s, 0) >= 0);
  REQUIRE(zip_close(z) == 0);
  const std::string bytes = coart::read_file(path);
  CHECK(bytes.size() < 60'000);
  try {
    coart::parse_npz(bytes, "bomb.npz");
    FAIL("no error");
  } catch (const coart::ParseError& e) {
    CHECK(std::string(e.what()).rfind(
              "coart: bomb.npz/zeros.npy: the archive inflates to more than ", 0) == 0);
    CHECK(std::string(e.what()).find("COART_NPZ_MAX_BYTES") != std::string::npos);
  }
  ::setenv("COART_NPZ_MAX_BYTES", "10000000", 1);
  CHECK(coart::parse_npz(bytes, "bomb.npz").find("zeros")->shape[0] == 8'000'000);
  ::unsetenv("COART_NPZ_MAX_BYTES");
  std::filesystem::remove(path);
}

TEST_CASE("npz: SMPL-X head and eye rotations of the BEAT2 take (real data)") {
  const coart::NpzArchive z = coart::read_npz(npz_take);
  const coart::MotionTrack h = coart::smplx_head_rotations(*z.find("poses"), 30, "poses");
  REQUIRE(h.frames() == 1200);
  REQUIRE(h.channel_count() == 9);
  CHECK(h.channels[0] == "HeadYaw");
  CHECK(h.channels[8] == "RightEyeRoll");
  CHECK(h.times[600] == doctest::Approx(20.0));
  // the neck and head joints composed, and each eye, by Rodrigues' formula on the same poses
  // (computed outside the library): frames 0, 600, 1199
  const double expect[3][9] = {{-0.130390419, 0.285495840, 0.007275387, -0.007803615, 0.036786256,
                                -0.017263943, -0.033007216, 0.012240374, 0.006489693},
                               {-0.164799603, 0.021115951, 0.062396772, 0.015660728, 0.007691500,
                                -0.039495412, -0.033389285, 0.013228021, 0.004681680},
                               {-0.093437032, 0.104403164, 0.029293171, 0.033476187, -0.011291845,
                                -0.005450688, -0.046285896, 0.026852210, 0.000477343}};
  const int frames[3] = {0, 600, 1199};
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 9; ++c) {
      CAPTURE(frames[i]);
      CAPTURE(h.channels[static_cast<std::size_t>(c)]);
      CHECK(h.values(frames[i], c) == doctest::Approx(expect[i][c]).epsilon(1e-6));
    }
  // the head turns up to about 32 degrees, the eyes a few
  CHECK(h.values.col(0).cwiseAbs().maxCoeff() == doctest::Approx(0.5631).epsilon(1e-3));
  CHECK(h.values.rightCols(6).cwiseAbs().maxCoeff() < 0.15);
  // an array that is not SMPL-X poses
  CHECK_THROWS_WITH_AS(coart::smplx_head_rotations(*z.find("trans"), 30, "x.npy"),
                       doctest::Contains("x.npy: expected SMPL-X poses"), coart::ParseError);
}
