// io/output_set.hpp (atomic writes, distinct outputs), io/write_alignment.hpp (TextGrid, label
// file and JSON writers, read back by the readers) and io/target_key.hpp (name matching).
#include <coart/io/label_file.hpp>
#include <coart/io/output_set.hpp>
#include <coart/io/target_key.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/io/write_alignment.hpp>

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
// sil 0-0.1, AA 0.1-0.3, (gap) B 0.35-0.5
coart::AlignmentTiers tiers() {
  coart::AlignmentTiers t;
  t.phones = {{0, 0.1, "sil", 0}, {0.1, 0.3, "AA", 0}, {0.35, 0.5, "B", 0}};
  t.words = {{0.1, 0.5, "ab", 0}};
  t.end = 0.6;
  return t;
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

TEST_CASE("textgrid_text: gaps become empty intervals, and read_textgrid reads the phones back") {
  const std::string text = coart::textgrid_text(tiers());
  CHECK(text.find("name = \"words\"") < text.find("name = \"phones\""));
  CHECK(text.find("xmax = 0.6") != std::string::npos);
  // phones tier: sil (written empty), AA, the gap 0.3-0.35, B, the tail 0.5-0.6
  CHECK(text.find("intervals: size = 5") != std::string::npos);
  const coart::PhoneSequence back = coart::parse_textgrid(text, "written.TextGrid");
  std::vector<coart::TimedPhone> speech;
  for (const auto& p : back.phones)
    if (p.id != 0) speech.push_back(p);
  REQUIRE(speech.size() == 2);
  CHECK(speech[0].start == doctest::Approx(0.1));
  CHECK(speech[0].end == doctest::Approx(0.3));
  CHECK(speech[1].start == doctest::Approx(0.35));
  CHECK(speech[1].end == doctest::Approx(0.5));
  // the same ids as the label-file round trip
  const coart::PhoneSequence lab =
      coart::parse_label_file(coart::label_file_text(tiers().phones), "written.lab");
  REQUIRE(lab.phones.size() == 3);
  CHECK(lab.phones[1].id == speech[0].id);
  CHECK(lab.phones[2].id == speech[1].id);
  CHECK(lab.phones[0].id == 0);
}

TEST_CASE("textgrid_text: a note is a point tier; quotes are doubled") {
  coart::AlignmentTiers t = tiers();
  t.words.clear();
  t.note = "say \"hi\"";
  const std::string text = coart::textgrid_text(t);
  CHECK(text.find("size = 2\n") != std::string::npos);  // phones + note
  CHECK(text.find("mark = \"say \"\"hi\"\"\"") != std::string::npos);
  CHECK(coart::parse_textgrid(text, "noted.TextGrid").phones.size() >= 3);
}

TEST_CASE("label_file_text and alignment_json: one line / one object per interval") {
  CHECK(coart::label_file_text({{0, 0.25, "AA", 0}, {0.25, 1, "B", 0}}) == "0 0.25 AA\n0.25 1 B\n");
  const auto j = coart::alignment_json(tiers());
  CHECK(j["end"] == 0.6);
  REQUIRE(j["phones"].size() == 3);
  CHECK(j["phones"][1]["label"] == "AA");
  CHECK(j["phones"][2]["start"] == 0.35);
  CHECK(j["words"][0]["label"] == "ab");
  CHECK_FALSE(j.contains("note"));
  coart::PhoneSequence s;
  s.phones.push_back({});
  s.phones[0].start = 1, s.phones[0].end = 2, s.phones[0].label = "M";
  const auto iv = coart::phones_as_intervals(s);
  REQUIRE(iv.size() == 1);
  CHECK(iv[0].label == "M");
  CHECK(iv[0].end == 2);
}

TEST_CASE("target_key: rig spellings of one ARKit name compare equal, others do not") {
  const std::string k = coart::target_key("mouthSmileLeft");
  CHECK(k == "mouthsmileleft");
  for (const char* n : {"mouthSmile_L", "MouthSmileLeft", "mouth_smile_left",
                        "blendShape1.mouthSmileLeft", "mouth-smile-L", "mouthSmile.L"})
    CHECK_MESSAGE(coart::target_key(n) == k, n);
  CHECK(coart::target_key("mouthSmile_R") == "mouthsmileright");
  CHECK(coart::target_key("mouthSmile_R") != k);
  CHECK(coart::target_key("jawOpen") == "jawopen");
  CHECK(coart::target_key("viseme_ih") == coart::target_key("viseme_I"));
  CHECK(coart::target_key("viseme_ou") == "visemeu");
  CHECK(coart::target_key("L") == "l");  // too short to be a side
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
