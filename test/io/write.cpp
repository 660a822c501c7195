#include <coart/io/blendshape_csv.hpp>
#include <coart/io/write.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

namespace {
coart::MotionTrack small_track() {
  coart::MotionTrack t;
  t.times = {0.0, 1.0 / 60, 2.0 / 60};
  t.channels = {"jawOpen", "mouthClose"};
  t.values.resize(3, 2);
  t.values << 0.1, 0.2, 0.3, std::nan(""), 0.5, 0.6;
  t.rate = 60;
  return t;
}
}  // namespace

TEST_CASE("CSV out, CSV back in: the same track, missing values kept") {
  const auto t = small_track();
  const auto back = coart::parse_blendshape_csv(coart::motion_to_csv(t), "round.csv");
  CHECK(back.channels == t.channels);
  CHECK(back.times == t.times);  // shortest round-trip formatting
  CHECK(back.values(0, 0) == 0.1);
  CHECK(std::isnan(back.values(1, 1)));
  const auto j = coart::motion_to_json(t);
  CHECK(j["frames"][1][1].is_null());
  CHECK(j["channels"][0] == "jawOpen");
}

TEST_CASE("outputs are written atomically: a failure leaves no file") {
  const auto dir = std::filesystem::temp_directory_path() / "coart_write_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = (dir / "out.csv").string();
  coart::write_motion(path, small_track());
  CHECK(std::filesystem::exists(path));
  CHECK_THROWS_AS(coart::write_motion((dir / "missing" / "out.csv").string(), small_track()),
                  coart::IoError);
  CHECK_THROWS_AS(coart::write_motion((dir / "out.xyz").string(), small_track()), coart::IoError);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  CHECK(files == 1);  // no temporaries, no partial outputs
}
