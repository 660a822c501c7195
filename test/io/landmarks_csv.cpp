#include <coart/io/landmarks_csv.hpp>
#include <coart/io/read.hpp>

#include "malformed.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

namespace {
/// A header of the GRID layout with points 0..n-1, and one row of point i at (i, 2 i) + d.
std::string grid_header(int n) {
  std::string h = "frame,time,face";
  for (int i = 0; i < n; ++i) h += ",x" + std::to_string(i) + ",y" + std::to_string(i);
  return h + "\n";
}
}  // namespace

TEST_CASE("landmark CSV: a GRID track, its gaps NaN, the points named by region") {
  const auto t = coart::read_landmarks_csv(coart_test::data_path("grid-s1/bbizzn.csv"));
  CHECK(t.frames() == 75);
  CHECK(t.channel_count() == 136);
  CHECK(t.rate == doctest::Approx(25));
  CHECK(t.channels.front() == "jaw0.x");
  CHECK(t.channel_index("lip62.y") == 2 * 62 + 1);
  CHECK(t.channel_index("nose30.x") == 60);
  CHECK(t.channel_index("eye36.x") == 72);
  CHECK(t.channel_index("brow17.x") == 34);
  CHECK(t.per_recording_origin);
  CHECK(t.rest_origin);
  // the file's first frames have no face: missing, never zeros
  CHECK(std::isnan(t.values(0, 0)));
  CHECK(t.missing_count() == 12 * 136);
  CHECK(std::isfinite(t.values(12, 0)));
  CHECK(coart::is_landmark_track(t));
  // read_motion tells a landmark CSV from a blendshape CSV by its header
  const auto via = coart::read_motion(coart_test::data_path("grid-s1/bbizzn.csv"));
  CHECK(via.channels == t.channels);
  CHECK(via.format == "landmark CSV (2-D, iBUG 68 points)");
  CHECK(coart::landmark_point_name(8) == "jaw8");
  CHECK(coart::landmark_point_name(67) == "lip67");
}

TEST_CASE("landmark CSV: OpenFace's columns by name, success and confidence honoured") {
  std::string csv = "frame, face_id, timestamp, confidence, success";
  for (int i = 0; i < 68; ++i) csv += ", x_" + std::to_string(i);
  for (int i = 0; i < 68; ++i) csv += ", y_" + std::to_string(i);
  for (const char* a : {"X", "Y", "Z"})
    for (int i = 0; i < 68; ++i) csv += ", " + std::string(a) + "_" + std::to_string(i);
  csv += "\n";
  auto row = [&](int frame, double conf, int success) {
    std::string r = std::to_string(frame) + ", 0, " + std::to_string(0.04 * frame) + ", " +
                    std::to_string(conf) + ", " + std::to_string(success);
    for (int k = 0; k < 5 * 68; ++k) r += ", " + std::to_string(k + frame);
    return r + "\n";
  };
  csv += row(1, 0.98, 1) + row(2, 0.98, 0) + row(3, 0.2, 1) + row(4, 0.9, 1);
  const auto two = coart::parse_landmarks_csv(csv, "of.csv");
  REQUIRE(two.frames() == 4);
  CHECK(two.channel_count() == 136);
  CHECK(two.format == "OpenFace CSV (2-D, iBUG 68 points)");
  CHECK(two.values(0, two.channel_index("lip48.x")) == 48 + 1);
  CHECK(two.values(0, two.channel_index("lip48.y")) == 68 + 48 + 1);
  CHECK(std::isnan(two.values(1, 0)));  // success 0
  CHECK(std::isnan(two.values(2, 0)));  // confidence 0.2 < 0.5
  CHECK(two.values(3, 0) == 4);
  coart::LandmarkCsvOptions o;
  o.dims = 3;
  const auto three = coart::parse_landmarks_csv(csv, "of.csv", o);
  CHECK(three.channel_count() == 204);
  CHECK(three.values(0, three.channel_index("nose30.z")) == 4 * 68 + 30 + 1);
}

TEST_CASE("landmark CSV: malformed inputs") {
  const std::vector<coart_test::Malformed> cases = {
      {"empty", "", ":1: empty file"},
      {"no landmark columns", "time,a,b\n0,1,2\n", ":1: no landmark columns"},
      {"no time", "frame,x0,y0\n0,1,2\n", ":1: no 'time' or 'timestamp' column"},
      {"short row", grid_header(2) + "0,0.0,1,1,2,3\n", ":2: expected 7 fields, found 6"},
      {"text for a number", grid_header(1) + "0,0.0,1,1,abc\n",
       ":2: expected a coordinate in column 'y0', found 'abc'"},
      {"time going back", grid_header(1) + "0,0.04,1,1,2\n1,0.0,1,1,2\n",
       ":3: time 0 does not come after 0.04"},
  };
  coart_test::check_malformed(cases, "bad.csv", [](const std::string& in, const std::string& src) {
    return coart::parse_landmarks_csv(in, src);
  });
}
