// learn/track_of.hpp: a user's frames of any key-shape type as the track learning takes; on the
// bundled BEAT take (frames of a struct of its 28 mouth channels learn exactly what the capture
// learns) and on small frames with known answers.
#include <coart/io/beat_json.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/learn/track_of.hpp>

#include "../io/malformed.hpp"

#include <doctest/doctest.h>
#include <boost/hana/define_struct.hpp>

#include <array>
#include <cmath>
#include <vector>

namespace {
struct TrackMouth28 {  // the 28 ARKit mouth channels, in the capture's order
  BOOST_HANA_DEFINE_STRUCT(
      TrackMouth28, (double, cheekPuff), (double, jawForward), (double, jawLeft), (double, jawOpen),
      (double, jawRight), (double, mouthClose), (double, mouthDimpleLeft),
      (double, mouthDimpleRight), (double, mouthFrownLeft), (double, mouthFrownRight),
      (double, mouthFunnel), (double, mouthLeft), (double, mouthLowerDownLeft),
      (double, mouthLowerDownRight), (double, mouthPressLeft), (double, mouthPressRight),
      (double, mouthPucker), (double, mouthRight), (double, mouthRollLower),
      (double, mouthRollUpper), (double, mouthShrugLower), (double, mouthShrugUpper),
      (double, mouthSmileLeft), (double, mouthSmileRight), (double, mouthStretchLeft),
      (double, mouthStretchRight), (double, mouthUpperUpLeft), (double, mouthUpperUpRight));
};
struct TrackJaw {
  BOOST_HANA_DEFINE_STRUCT(TrackJaw, (float, jawOpen), (float, mouthClose));
};
}  // namespace

TEST_CASE("track_of: frames of a struct learn what the capture they came from learns") {
  const std::string b = coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head");
  const coart::MotionTrack capture = coart::read_beat_json(b + ".json");
  const coart::PhoneSequence phones = coart::read_textgrid(b + ".TextGrid");
  // the user's frames: one TrackMouth28 per capture frame, each member from its channel
  const auto names = coart::channel_names<TrackMouth28>();
  std::vector<TrackMouth28> frames(static_cast<std::size_t>(capture.frames()));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Eigen::Index c = capture.channel_index(names[i]);
    REQUIRE(c >= 0);
    for (std::size_t f = 0; f < frames.size(); ++f)
      coart::KeyShapeTraits<TrackMouth28>::coeffs(frames[f])[static_cast<Eigen::Index>(i)] =
          capture.values(static_cast<Eigen::Index>(f), c);
  }
  const coart::MotionTrack t = coart::track_of<TrackMouth28>(frames, capture.times);
  REQUIRE(t.frames() == capture.frames());
  CHECK(t.channels == std::vector<std::string>(names.begin(), names.end()));
  CHECK(t.times == capture.times);
  CHECK(t.rate == doctest::Approx(capture.rate).epsilon(0.01));
  CHECK(t.values.col(3) == capture.values.col(capture.channel_index("jawOpen")));

  coart::TakeInput mine{t, phones}, theirs{capture, phones};
  mine.range_end = theirs.range_end = 39.9;
  const coart::Dataset from_frames = coart::build_dataset({mine});
  const coart::Dataset from_capture = coart::build_dataset({theirs});
  CHECK(from_frames.channels == from_capture.channels);  // the same 28, in the same order
  CHECK(from_frames.pca.dims() == from_capture.pca.dims());
  REQUIRE(from_frames.pieces.size() == from_capture.pieces.size());
  for (std::size_t p = 0; p < from_frames.pieces.size(); ++p) {
    CHECK(from_frames.pieces[p].times == from_capture.pieces[p].times);
    CHECK(from_frames.pieces[p].coeffs == from_capture.pieces[p].coeffs);  // bit for bit
  }
}

TEST_CASE("track_of: channel names from K, from the options, or c0, c1, ...; the rate") {
  const std::vector<TrackJaw> jaw{{0.5f, 0.25f}, {1.0f, 0.0f}};
  const std::vector<double> times{1.0, 1.5};
  const auto a = coart::track_of<TrackJaw>(jaw, times);
  CHECK(a.channels == std::vector<std::string>{"jawOpen", "mouthClose"});
  CHECK(a.values(0, 0) == 0.5);
  CHECK(a.values(0, 1) == 0.25);
  CHECK(a.values(1, 0) == 1.0);
  CHECK(a.rate == 2.0);  // one frame in 0.5 s
  CHECK(a.source == "frames");

  using Pair = std::array<double, 2>;
  const std::vector<Pair> pairs{{1, 2}, {3, 4}, {5, 6}};
  const auto p = coart::track_of<Pair>(pairs, 30.0, 2.0);  // at 30 fps from 2 s
  CHECK(p.channels == std::vector<std::string>{"c0", "c1"});
  CHECK(p.rate == 30.0);
  REQUIRE(p.times.size() == 3);
  CHECK(p.times[2] == doctest::Approx(2.0 + 2.0 / 30));
  CHECK(p.values(2, 1) == 6);
  const auto named = coart::track_of<Pair>(
      pairs, std::vector<double>{0, 1, 2},
      {.channels = {"lip.x", "lip.y"}, .source = "my tracker", .per_recording_origin = true});
  CHECK(named.channels == std::vector<std::string>{"lip.x", "lip.y"});
  CHECK(named.per_recording_origin);
  CHECK(named.source == "my tracker");

  // meshes (#V by 3) flatten column by column, as their coefficients are laid out
  using Mesh = Eigen::Matrix<double, Eigen::Dynamic, 3>;
  Mesh m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  const auto mt = coart::track_of<Mesh>(std::vector<Mesh>{m}, std::vector<double>{0.0});
  REQUIRE(mt.channel_count() == 6);
  CHECK(mt.values(0, 1) == 4);  // vertex 1's x
  CHECK(mt.values(0, 2) == 2);  // vertex 0's y
}

TEST_CASE("track_of: bad input names the frame") {
  const std::vector<TrackJaw> jaw{{0.5f, 0.25f}, {1.0f, 0.0f}};
  CHECK_THROWS_AS(coart::track_of<TrackJaw>(jaw, std::vector<double>{0.0}), coart::DimensionError);
  CHECK_THROWS_WITH_AS(coart::track_of<TrackJaw>(jaw, std::vector<double>{1.0, 1.0}),
                       doctest::Contains("frame 1 at 1 s is not after frame 0"),
                       coart::OptionError);
  CHECK_THROWS_AS(coart::track_of<TrackJaw>(jaw, std::vector<double>{0.0, NAN}),
                  coart::OptionError);
  CHECK_THROWS_AS(
      coart::track_of<TrackJaw>(jaw, std::vector<double>{0, 1}, {.channels = {"a", "b"}}),
      coart::OptionError);  // TrackJaw names its own
  const std::vector<Eigen::VectorXd> ragged{Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(2)};
  CHECK_THROWS_WITH_AS(coart::track_of<Eigen::VectorXd>(ragged, std::vector<double>{0, 1}),
                       doctest::Contains("frame 1 has 2 coefficients, frame 0 3"),
                       coart::DimensionError);
  CHECK_THROWS_AS(coart::track_of<Eigen::VectorXd>(ragged, std::vector<double>{0, 1},
                                                   {.channels = {"only one"}}),
                  coart::DimensionError);
  CHECK_THROWS_AS(coart::track_of<TrackJaw>(jaw, 0.0), coart::OptionError);
}
