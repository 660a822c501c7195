#include <coart/prep/motion_track.hpp>

#include <doctest/doctest.h>

#include <cmath>

TEST_CASE("channel selection by glob patterns, case-insensitive, in track order") {
  const std::vector<std::string> arkit{"browDownLeft", "cheekPuff",      "jawForward",  "jawOpen",
                                       "mouthClose",   "mouthSmileLeft", "eyeBlinkLeft"};
  CHECK(coart::match_channels(arkit, "jaw*,mouth*,cheekPuff*") ==
        std::vector<Eigen::Index>{1, 2, 3, 4, 5});
  CHECK(coart::match_channels(arkit, "JAWOPEN") == std::vector<Eigen::Index>{3});
  CHECK(coart::match_channels(arkit, "*Left") == std::vector<Eigen::Index>{0, 5, 6});
  CHECK_THROWS_WITH_AS(coart::match_channels(arkit, "jaw*, tongue*"),
                       "coart: channel pattern 'tongue*' matches no channel", coart::OptionError);
  const std::vector<std::string> ema{"ui.x", "ul.x", "ul.y", "ll.x", "ll.y", "tt.x"};
  CHECK(coart::match_channels(ema, "UL.*,LL.*") == std::vector<Eigen::Index>{1, 2, 3, 4});
  CHECK(coart::match_channels(ema, "?l.y") == std::vector<Eigen::Index>{2, 4});
}

TEST_CASE("select_channels keeps times, names and units") {
  coart::MotionTrack t;
  t.times = {0, 0.5, 1};
  t.channels = {"a", "b", "c"};
  t.units = {"mm", "mm", "rad"};
  t.rate = 2;
  t.source = "take.trc";
  t.values = Eigen::MatrixXd::Random(3, 3);
  const auto s = coart::select_channels(t, "c,a");
  CHECK(s.channels == std::vector<std::string>{"a", "c"});
  CHECK(s.units == std::vector<std::string>{"mm", "rad"});
  CHECK(s.times == t.times);
  CHECK(s.rate == 2);
  CHECK(s.source == "take.trc");
  CHECK(s.values.col(0) == t.values.col(0));
  CHECK(s.values.col(1) == t.values.col(2));
}
