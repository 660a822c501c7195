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

TEST_CASE("outputs written together: all or none, short temporaries, never an input") {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / "coart_output_set_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto count = [&] {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
  };
  const auto a = (dir / "a.csv").string(), b = (dir / "b.csv").string();
  {
    coart::OutputSet out;
    out.add(a, "a");
    CHECK_THROWS_AS(out.add((dir / "missing" / "c.csv").string(), "c"), coart::IoError);
  }  // not committed: nothing stays
  CHECK(count() == 0);
  {
    coart::OutputSet out;
    out.add(a, "a");
    out.add(b, "b");
    CHECK_THROWS_WITH_AS(out.add(a, "again"), doctest::Contains("is given as two outputs"),
                         coart::IoError);
    out.commit();
  }
  CHECK(count() == 2);
  CHECK(coart::detail::read_file(b) == "b");
  // a name as long as the file system allows still works: the temporary's name is short
  const auto long_name = (dir / (std::string(250, 'n') + ".csv")).string();
  coart::write_file_atomically(long_name, "x");
  CHECK(fs::exists(long_name));
  // signal cleanup: every pending temporary is removed
  {
    coart::OutputSet out;
    out.add((dir / "pending.csv").string(), "p");
    CHECK(count() == 4);
    coart::remove_output_temporaries();
    CHECK(count() == 3);
  }
  // an output that is an input, by name, by another path or through a link; or two outputs
  fs::create_symlink(a, dir / "link.csv");
  const auto link = (dir / "link.csv").string(), dotted = (dir / "." / "a.csv").string();
  CHECK_THROWS_WITH_AS(coart::check_outputs_distinct({b, a}, {link}),
                       doctest::Contains("the output is the input"), coart::IoError);
  CHECK_THROWS_AS(coart::check_outputs_distinct({a}, {dotted}), coart::IoError);
  const auto n1 = (dir / "new.csv").string(), n2 = (dir / "." / "new.csv").string();
  CHECK_THROWS_WITH_AS(coart::check_outputs_distinct({a}, {n1, n2}),
                       doctest::Contains("is also the output"), coart::IoError);
  coart::check_outputs_distinct({a, ""}, {b, "", n1});
  CHECK_THROWS_WITH_AS(coart::write_file_atomically(dir.string(), "x"),
                       doctest::Contains("is a directory"), coart::IoError);
}

TEST_CASE("register_output_temporary: a scratch folder and its files are removed on a signal") {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / "coart_registered_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int folder = coart::register_output_temporary(dir.string());
  const int file = coart::register_output_temporary((dir / "scratch.txt").string());
  REQUIRE(folder >= 0);
  REQUIRE(file > folder);
  coart::write_file_atomically((dir / "scratch.txt").string(), "x");
  coart::remove_output_temporaries();  // what the signal handler calls: the file, then the folder
  CHECK_FALSE(fs::exists(dir));
  // a released path is left alone
  fs::create_directories(dir);
  const int kept = coart::register_output_temporary(dir.string());
  coart::release_output_temporary(kept);
  coart::release_output_temporary(-1);  // ignored
  coart::remove_output_temporaries();
  CHECK(fs::exists(dir));
  CHECK(coart::register_output_temporary(std::string(5000, 'p')) == -1);  // too long
  fs::remove_all(dir);
}
