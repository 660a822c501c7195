#include <coart/io/beat_json.hpp>
#include <coart/io/blendshape_csv.hpp>

#include "malformed.hpp"

#include <doctest/doctest.h>

TEST_CASE("BEAT JSON: the bundled take, streamed, equals its CSV copy") {
  const auto t = coart::read_beat_json(
      coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head.json"));
  CHECK(t.frames() == 3059);
  CHECK(t.channel_count() == 51);
  CHECK(t.rate == 60.0);
  CHECK(t.times.front() == doctest::Approx(1.0 / 60));
  CHECK(t.channels[24] == "jawOpen");
  CHECK(t.format == "BEAT JSON");
  CHECK(t.missing_count() == 0);
  CHECK(t.values.minCoeff() >= 0);
  CHECK(t.values.maxCoeff() <= 1);

  const auto c = coart::read_blendshape_csv(
      coart_test::data_path("beat-reamey-26-103/26_reamey_0_103_103_head.csv"));
  CHECK(c.channels == t.channels);
  CHECK(c.frames() == t.frames());
  CHECK((c.values - t.values).cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("BEAT JSON: malformed inputs") {
  const std::string ok =
      R"({"names": ["a", "b"], "frames": [{"weights": [0.1, 0.2], "time": 0.1, "rotation": [1, 2]}, {"weights": [0.3, 0.4], "time": 0.2}]})";
  CHECK(coart::parse_beat_json(ok, "ok.json").frames() == 2);
  const std::vector<coart_test::Malformed> cases = {
      {"empty", "", "invalid JSON"},
      {"truncated", ok.substr(0, ok.size() / 2), "byte"},
      {"too few weights", R"({"names": ["a", "b"], "frames": [{"weights": [0.1], "time": 0.1}]})",
       "frame 0 has 1 weights for 2 names"},
      {"too many weights", R"({"names": ["a"], "frames": [{"weights": [0.1, 0.2], "time": 0.1}]})",
       "more weights than"},
      {"text weight", R"({"names": ["a"], "frames": [{"weights": ["x"], "time": 0.1}]})",
       "frame 0"},
      {"NaN literal", R"({"names": ["a"], "frames": [{"weights": [NaN], "time": 0.1}]})",
       "invalid JSON"},
      {"null weight", R"({"names": ["a"], "frames": [{"weights": [null], "time": 0.1}]})",
       "not a finite number"},
      {"no time", R"({"names": ["a"], "frames": [{"weights": [0.5]}]})", "no numeric \"time\""},
      {"text time", R"({"names": ["a"], "frames": [{"weights": [0.5], "time": "x"}]})",
       "expected a number for \"time\""},
      {"time backwards",
       R"({"names": ["a"], "frames": [{"weights": [0.5], "time": 0.2}, {"weights": [0.5], "time": 0.1}]})",
       "does not come after"},
      {"no names", R"({"frames": []})", "before \"names\""},
      {"no frames", R"({"names": ["a"]})", "no \"frames\""},
      // a second "names" after the frames once made the weights too few for the matrix
      {"second names",
       R"({"names": ["a", "b"], "frames": [{"weights": [0.1, 0.2], "time": 0.1}], "names": ["a", "b", "c", "d", "e", "f", "g", "h", "i"]})",
       "a second \"names\" array"},
      {"second frames",
       R"({"names": ["a"], "frames": [{"weights": [0.1], "time": 0.1}], "frames": []})",
       "a second \"frames\" array"},
  };
  coart_test::check_malformed(cases, "bad.json", [](const std::string& in, const std::string& src) {
    coart::parse_beat_json(in, src);
  });
}
