#include <coart/io/json.hpp>
#include <coart/io/read.hpp>
#include <coart/io/write_alignment.hpp>

#include "malformed.hpp"

#include <doctest/doctest.h>

#include <sys/stat.h>

#include <filesystem>

TEST_CASE("read_alignment reads the JSON alignment coart align writes") {
  coart::AlignmentTiers t;
  t.phones = {{0.0, 0.2, "sil", 0}, {0.2, 0.35, "M", 0}, {0.35, 0.6, "AA1", 0}};
  t.end = 0.6;
  const auto path = (std::filesystem::temp_directory_path() / "coart_read_alignment.json").string();
  coart::write_file_atomically(path, coart::alignment_json(t).dump());
  const coart::PhoneSequence s = coart::read_alignment(path);
  REQUIRE(s.phones.size() == 3);
  CHECK(s.phones[1].id == *coart::PhoneSet::arpabet().find("M"));
  CHECK(s.phones[2].start == doctest::Approx(0.35));
  CHECK(s.phones[2].end == doctest::Approx(0.6));
  // a JSON file that is no alignment: the file and the place are named
  coart::write_file_atomically(path, R"({"phone": []})");
  CHECK_THROWS_WITH_AS(coart::read_alignment(path), doctest::Contains("no \"phones\""),
                       coart::ParseError);
  std::filesystem::remove(path);
}

TEST_CASE("read_file: only regular files; a FIFO is refused instead of blocking") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "coart_read_fifo";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string fifo = (dir / "phones.lab").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THROWS_WITH_AS(
      coart::read_alignment(fifo),
      ("coart: " + fifo + ": is not a regular file (a FIFO, a device or a socket)").c_str(),
      coart::IoError);
  CHECK_THROWS_AS(coart::read_file("/dev/zero"), coart::IoError);
  fs::remove_all(dir);
}

TEST_CASE("read_alignment: a UTF-8 byte-order mark is skipped; a line without a label is refused") {
  const auto path = (std::filesystem::temp_directory_path() / "coart_read_bom.lab").string();
  coart::write_file_atomically(path,
                               "\xEF\xBB\xBF"
                               "0 0.5 sil\n0.5 1 AA\n");
  const coart::PhoneSequence s = coart::read_alignment(path);
  REQUIRE(s.phones.size() == 2);
  CHECK(s.phones[1].id == *coart::PhoneSet::arpabet().find("AA"));
  coart::write_file_atomically(path, "0 0.5 sil\n0.5 1\n");
  CHECK_THROWS_WITH_AS(coart::read_alignment(path),
                       ("coart: " + path + ":2: expected 'start end label', found '0.5 1'").c_str(),
                       coart::ParseError);
  std::filesystem::remove(path);
}

TEST_CASE("readers refuse a channel name given twice (BEAT JSON, TRC, as the CSV reader)") {
  CHECK_THROWS_WITH_AS(coart::parse_beat_json(R"({"names": ["jawOpen", "mouthClose", "jawOpen"],
        "frames": [{"weights": [0, 1, 0], "time": 0}, {"weights": [1, 0, 1], "time": 0.1}]})",
                                              "dup.json"),
                       "coart: dup.json: channel 'jawOpen' appears twice", coart::ParseError);
}

TEST_CASE("a recording given as phones, motion or JSON is named as audio (real WAV)") {
  const std::string wav = coart_test::data_path("mocha-fsew0-001/fsew0_001.wav");
  CHECK_THROWS_WITH_AS(coart::read_alignment(wav),
                       ("coart: " + wav +
                        ": this is audio (WAV), not timed phones: animate a recording with `coart "
                        "animate`, or time its phones with `coart align`")
                           .c_str(),
                       coart::ParseError);
  CHECK_THROWS_WITH_AS(coart::read_motion(wav),
                       ("coart: " + wav + ": this is audio (WAV), not motion capture").c_str(),
                       coart::ParseError);
  // under any name: an alignment or a motion file by its extension, JSON by its parser
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "coart_read_audio";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string bytes = coart::read_file(wav);
  for (const char* name : {"speech.lab", "speech.TextGrid", "speech.json", "speech.csv"}) {
    const std::string path = (dir / name).string();
    coart::write_file_atomically(path, bytes);
    CAPTURE(name);
    const bool motion = coart::extension_of(name) == "csv";
    CHECK_THROWS_WITH_AS(
        motion ? (void)coart::read_motion(path) : (void)coart::read_alignment(path),
        doctest::Contains(": this is audio (WAV), not "), coart::ParseError);
  }
  CHECK_THROWS_WITH_AS(coart::detail::parse_json(bytes, "keys.json"),
                       "coart: keys.json: this is audio (WAV), not JSON", coart::ParseError);
  fs::remove_all(dir);
}
