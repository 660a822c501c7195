#include <coart/io/est.hpp>
#include <coart/prep/rigid_normalize.hpp>

#include <doctest/doctest.h>

#include <random>

TEST_CASE("a rigidly moved copy of a marker track normalizes back to the original") {
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1);
  const std::vector<std::string> names{"Nose", "LEye", "REye", "ULip", "LLip", "LCorner"};
  coart::MotionTrack t;
  for (const auto& n : names)
    for (const char* a : {".x", ".y", ".z"}) t.channels.push_back(n + a);
  const int frames = 50;
  Eigen::Matrix<double, 6, 3> face;
  face << 0, 0, 0, -3, 4, -2, 3, 4, -2, 0, -2, 1, 0, -4, 1, -2, -3, 0.5;
  t.values.resize(frames, 18);
  for (int f = 0; f < frames; ++f) {
    t.times.push_back(f / 100.0);
    Eigen::Matrix<double, 6, 3> p = face;
    p.row(4) += Eigen::RowVector3d(0, -0.5 * std::sin(f * 0.3), 0);  // the jaw moves
    p.row(5) += Eigen::RowVector3d(0.2 * g(rng), 0, 0);
    for (int k = 0; k < 6; ++k) t.values.row(f).segment<3>(3 * k) = p.row(k);
  }
  coart::MotionTrack moved = t;
  for (int f = 1; f < frames; ++f) {  // frame 0, the reference, stays as it is
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.3 * g(rng), Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d s(10 * g(rng), 10 * g(rng), 10 * g(rng));
    for (int k = 0; k < 6; ++k)
      moved.values.row(f).segment<3>(3 * k) =
          (r * t.values.row(f).segment<3>(3 * k).transpose() + s).transpose();
  }
  coart::RigidOptions o{"Nose", {"Nose", "LEye", "REye"}, 0, "ULip", "LLip"};
  const auto a = coart::rigid_normalize(moved, o);
  CHECK(a.max_residual < 1e-9);
  CHECK((a.track.values - t.values).cwiseAbs().maxCoeff() <
        1e-9);  // reference 0 is the original pose

  o.reference = -1;  // choose the neutral closed-mouth frame
  const auto b = coart::rigid_normalize(moved, o);
  CHECK(b.reference >= 0);
  CHECK_THROWS_AS(coart::rigid_normalize(moved, {"Chin", {"Nose", "LEye", "REye"}, -1, "", ""}),
                  coart::OptionError);
}

namespace {
/// `names` as 3-D (or 2-D) marker channels, one column per axis, axes grouped by marker.
coart::MotionTrack marker_track(const std::vector<std::string>& names, int dims, int frames) {
  coart::MotionTrack t;
  t.per_recording_origin = true;
  t.source = "take.trc";
  for (const auto& n : names)
    for (int a = 0; a < dims; ++a) t.channels.push_back(n + (a == 0 ? ".x" : a == 1 ? ".y" : ".z"));
  t.values.resize(frames, static_cast<Eigen::Index>(t.channels.size()));
  for (int f = 0; f < frames; ++f) t.times.push_back(f / 100.0);
  return t;
}
}  // namespace

TEST_CASE("remove_head_motion: a known rigid head motion of 3-D markers is recovered exactly") {
  const std::vector<std::string> names{"LFHD", "RFHD", "LBHD", "RBHD", "ULip", "LLip", "Chin"};
  const int frames = 60;
  coart::MotionTrack still = marker_track(names, 3, frames);
  Eigen::Matrix<double, 7, 3> face;
  face << -6, 10, 8, 6, 10, 8, -6, 10, -6, 6, 10, -6, 0, -2, 10, 0, -4, 10, 0, -8, 8;
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  for (int f = 0; f < frames; ++f) {
    Eigen::Matrix<double, 7, 3> p = face;
    const double open = 0.5 + 0.5 * std::sin(0.4 * f);  // the jaw moves, the head markers do not
    p.row(5) += Eigen::RowVector3d(0, -2 * open, 0);
    p.row(6) += Eigen::RowVector3d(0, -3 * open, 0.2 * open);
    for (int k = 0; k < 7; ++k) still.values.row(f).segment<3>(3 * k) = p.row(k);
  }
  coart::MotionTrack moved = still;
  for (int f = 1; f < frames; ++f) {  // frame 0, the reference, stays as it is
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.4 * g(rng), Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d s(30 * g(rng), 30 * g(rng), 30 * g(rng));
    for (int k = 0; k < 7; ++k)
      moved.values.row(f).segment<3>(3 * k) =
          (r * still.values.row(f).segment<3>(3 * k).transpose() + s).transpose();
  }
  REQUIRE((moved.values - still.values).cwiseAbs().maxCoeff() > 1);
  const auto a = coart::remove_head_motion(moved, coart::parse_head_motion("auto"));
  CHECK(a.markers == std::vector<std::string>{"LFHD", "RFHD", "LBHD", "RBHD"});
  CHECK(a.reference == 0);
  CHECK(a.max_residual < 1e-9);
  CHECK((a.track.values - still.values).cwiseAbs().maxCoeff() < 1e-9);
  const auto b = coart::remove_head_motion(moved, coart::parse_head_motion("LFHD,RFHD,RBHD"));
  CHECK((b.track.values - still.values).cwiseAbs().maxCoeff() < 1e-9);
  // markers that are not rigid leave a residual
  const auto c = coart::remove_head_motion(moved, coart::parse_head_motion("LFHD,RFHD,Chin"));
  CHECK(c.max_residual > 0.1);
  // a missing rigid marker's frame is left for gap filling; the others are still recovered
  moved.values(7, 0) = std::nan("");
  const auto d = coart::remove_head_motion(moved, coart::parse_head_motion("auto"));
  CHECK((d.track.values.row(8) - still.values.row(8)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(d.track.values.row(7).tail(3) == moved.values.row(7).tail(3));
}

TEST_CASE("remove_head_motion: 2-D EMA coils, MOCHA's bn and ui, wherever their columns are") {
  // MOCHA's order: every x, then every y
  coart::MotionTrack still;
  still.per_recording_origin = true;
  still.channels = {"ui.x", "ll.x", "bn.x", "ui.y", "ll.y", "bn.y"};
  const int frames = 40;
  still.values.resize(frames, 6);
  for (int f = 0; f < frames; ++f) {
    still.times.push_back(f / 500.0);
    still.values.row(f) << 0, -1 + 0.3 * std::cos(0.5 * f), 5, 0, -20 - 8 * std::sin(0.5 * f), 30;
  }
  coart::MotionTrack moved = still;
  for (int f = 0; f < frames; ++f) {
    const double a = 0.2 * std::sin(0.3 * f + 1), c = std::cos(a), s = std::sin(a);
    const Eigen::Vector2d shift(3 * std::sin(0.2 * f), 2 * std::cos(0.7 * f));
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p(still.values(f, k), still.values(f, k + 3));
      const Eigen::Vector2d q = Eigen::Matrix2d{{c, -s}, {s, c}} * p + shift;
      moved.values(f, k) = q.x(), moved.values(f, k + 3) = q.y();
    }
  }
  const auto r = coart::remove_head_motion(moved, coart::parse_head_motion("auto"));
  CHECK(r.markers == std::vector<std::string>{"ui", "bn"});
  CHECK(r.max_residual < 1e-9);
  // every frame is in the frame of the first: the still take moved as frame 0 was moved
  const double a0 = 0.2 * std::sin(1.0);
  const Eigen::Matrix2d r0{{std::cos(a0), -std::sin(a0)}, {std::sin(a0), std::cos(a0)}};
  const Eigen::Vector2d s0(0, 2);
  double worst = 0;
  for (int f = 0; f < frames; ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d want =
          r0 * Eigen::Vector2d(still.values(f, k), still.values(f, k + 3)) + s0;
      worst = std::max(
          worst, (want - Eigen::Vector2d(r.track.values(f, k), r.track.values(f, k + 3))).norm());
    }
  CHECK(worst < 1e-9);
}

TEST_CASE("remove_head_motion on the MOCHA utterance: its reference coils hardly move apart") {
  const auto t = coart::read_est(COART_TEST_DATA "/mocha-fsew0-001/fsew0_001.ema");
  const auto r = coart::remove_head_motion(t, coart::parse_head_motion("auto"));
  CHECK(r.markers == std::vector<std::string>{"ui", "bn"});
  CHECK(r.reference == 0);
  // the coils are 1/100 mm: the bn-ui distance changes by well under a millimetre
  MESSAGE("largest rigid residual: " << r.max_residual / 100 << " mm");
  CHECK(r.max_residual < 100);
  const Eigen::Index ui_x = t.channel_index("ui.x"), ui_y = t.channel_index("ui.y");
  for (Eigen::Index f = 0; f < t.frames(); f += 100)
    CHECK(std::hypot(r.track.values(f, ui_x) - r.track.values(0, ui_x),
                     r.track.values(f, ui_y) - r.track.values(0, ui_y)) < 100);
}

TEST_CASE("head motion options: parsed, and a bad choice names the marker and the take") {
  using Mode = coart::HeadMotionOptions::Mode;
  CHECK(coart::parse_head_motion("none").mode == Mode::keep);
  CHECK(coart::parse_head_motion("auto").mode == Mode::automatic);
  const auto o = coart::parse_head_motion("a, b,c");
  CHECK(o.mode == Mode::markers);
  CHECK(o.markers == std::vector<std::string>{"a", "b", "c"});
  CHECK_THROWS_AS(coart::parse_head_motion("a,,b"), coart::OptionError);
  CHECK_THROWS_AS(coart::parse_head_motion("a"), coart::OptionError);
  CHECK_THROWS_AS(coart::parse_head_motion(""), coart::OptionError);

  coart::MotionTrack t = marker_track({"LFHD", "RFHD", "LBHD", "Lip"}, 3, 3);
  t.values.setRandom();
  CHECK_THROWS_WITH_AS(coart::remove_head_motion(t, coart::parse_head_motion("LFHD,Nose,LBHD")),
                       "coart: rigid markers: no marker 'Nose' (channels Nose.x, Nose.y) in "
                       "take.trc",
                       coart::OptionError);
  CHECK_THROWS_AS(coart::remove_head_motion(t, coart::parse_head_motion("LFHD,RFHD")),
                  coart::OptionError);  // 3-D needs 3
  // nothing to do: kept, or no reference markers found (blendshape weights)
  CHECK(coart::remove_head_motion(t, {}).track.values == t.values);
  coart::MotionTrack weights;
  weights.channels = {"jawOpen", "mouthClose"};
  weights.values = Eigen::MatrixXd::Random(4, 2);
  const auto w = coart::remove_head_motion(weights, coart::parse_head_motion("auto"));
  CHECK(w.markers.empty());
  CHECK(w.track.values == weights.values);
  CHECK(coart::reference_markers(t) == std::vector<std::string>{"LFHD", "RFHD", "LBHD"});
  t.values.col(0).setConstant(std::nan(""));
  t.values.col(3).setConstant(std::nan(""));
  CHECK_THROWS_AS(coart::remove_head_motion(t, coart::parse_head_motion("auto")),
                  coart::InputError);  // no frame has every rigid marker
}
