// core/output_set.hpp: atomic writes through a temporary and a rename, distinct outputs.
#include <coart/core/output_set.hpp>

#include <doctest/doctest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("coart-test-outputs-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
std::size_t temporaries_in(const fs::path& d) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(d))
    n += e.path().filename().string().rfind(".coart-", 0) == 0;
  return n;
}
}  // namespace

TEST_CASE("OutputSet: nothing appears before commit; commit renames every output") {
  const fs::path d = fresh_dir("commit");
  const std::string a = (d / "a.txt").string(), b = (d / "b.txt").string();
  {
    coart::OutputSet out;
    out.add(a, "alpha");
    out.add_written(b, [](std::FILE* f) { return std::fputs("beta", f) >= 0; });
    CHECK_FALSE(fs::exists(a));
    CHECK_FALSE(fs::exists(b));
    CHECK(temporaries_in(d) == 2);
    out.commit();
  }
  CHECK(slurp(a) == "alpha");
  CHECK(slurp(b) == "beta");
  CHECK(temporaries_in(d) == 0);
}

TEST_CASE("OutputSet: a failed or abandoned set leaves the old file and no temporary") {
  const fs::path d = fresh_dir("abandon");
  const std::string a = (d / "a.txt").string();
  coart::write_file_atomically(a, "old");
  {
    coart::OutputSet out;
    out.add(a, "new");
    // a writer that fails: IoError naming the output
    CHECK_THROWS_WITH_AS(out.add_written((d / "b.txt").string(), [](std::FILE*) { return false; }),
                         doctest::Contains("b.txt"), coart::IoError);
  }  // not committed
  CHECK(slurp(a) == "old");
  CHECK(temporaries_in(d) == 0);
  coart::OutputSet twice;
  twice.add(a, "x");
  CHECK_THROWS_WITH_AS(twice.add(a, "y"), doctest::Contains("two outputs"), coart::IoError);
  coart::OutputSet dir;
  CHECK_THROWS_WITH_AS(dir.add(d.string(), "x"), doctest::Contains("is a directory"),
                       coart::IoError);
}

TEST_CASE("remove_output_temporaries: what a signal handler calls removes the temporaries") {
  const fs::path d = fresh_dir("signal");
  coart::OutputSet out;
  out.add((d / "a.txt").string(), "alpha");
  REQUIRE(temporaries_in(d) == 1);
  coart::remove_output_temporaries();
  CHECK(temporaries_in(d) == 0);
}

TEST_CASE("check_outputs_distinct: an output that is an input, or another output, is refused") {
  const fs::path d = fresh_dir("distinct");
  const std::string in = (d / "in.txt").string();
  coart::write_file_atomically(in, "x");
  CHECK_NOTHROW(coart::check_outputs_distinct({in}, {(d / "out.txt").string(), ""}));
  CHECK_THROWS_WITH_AS(coart::check_outputs_distinct({in}, {(d / "." / "in.txt").string()}),
                       doctest::Contains("refusing to overwrite"), coart::IoError);
  CHECK_THROWS_WITH_AS(
      coart::check_outputs_distinct({}, {(d / "o.txt").string(), (d / "o.txt").string()}),
      doctest::Contains("is also the output"), coart::IoError);
}

TEST_CASE(
    "OutputSet: a FIFO, a directory or a read-only file is refused; a link's target written") {
  const fs::path d = fresh_dir("special");
  const std::string fifo = (d / "f.csv").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THROWS_WITH_AS(
      coart::write_file_atomically(fifo, "x"),
      ("coart: " + fifo +
       ": is not a regular file (a device, FIFO or socket): refusing to replace it")
          .c_str(),
      coart::IoError);
  CHECK(fs::is_fifo(fifo));
  fs::create_directory(d / "dir.csv");
  CHECK_THROWS_WITH_AS(coart::write_file_atomically((d / "dir.csv").string(), "x"),
                       doctest::Contains("is a directory"), coart::IoError);
  const fs::path ro = d / "ro.csv";
  coart::write_file_atomically(ro.string(), "old");
  fs::permissions(ro, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  CHECK_THROWS_WITH_AS(coart::write_file_atomically(ro.string(), "new"),
                       doctest::Contains("is read-only: refusing to replace it"), coart::IoError);
  CHECK(slurp(ro) == "old");
  coart::write_file_atomically((d / "real.csv").string(), "old");
  fs::create_symlink(d / "real.csv", d / "link.csv");
  coart::write_file_atomically((d / "link.csv").string(), "new");
  CHECK(fs::is_symlink(d / "link.csv"));
  CHECK(slurp(d / "real.csv") == "new");
  fs::create_symlink(d / "missing.csv", d / "dangling.csv");
  CHECK_THROWS_WITH_AS(coart::write_file_atomically((d / "dangling.csv").string(), "x"),
                       doctest::Contains("a symbolic link to a missing file"), coart::IoError);
  CHECK(temporaries_in(d) == 0);
  fs::remove_all(d);
}
