#include <coart/io/est.hpp>

#include "malformed.hpp"

#include <doctest/doctest.h>

#include <cstring>

namespace {
const std::string ema_path = coart_test::data_path("mocha-fsew0-001/fsew0_001.ema");
const char* est_channel_names[] = {"ui_x", "li_x", "ul_x", "ll_x", "tt_x", "ui_y", "li_y",
                                   "ul_y", "ll_y", "tt_y", "tb_x", "td_x", "v_x",  "****",
                                   "bn_x", "tb_y", "td_y", "v_y",  "****", "bn_y"};

std::string header(const char* type, std::size_t frames, const char* order = "01") {
  std::string h = std::string("EST_File Track\nDataType ") + type + "\nNumFrames " +
                  std::to_string(frames) + "\nByteOrder " + order +
                  "\nNumChannels 20\nEqualSpace 1\nBreaksPresent true\nCommentChar ;\n";
  for (int k = 0; k < 20; ++k)
    h += "Channel_" + std::to_string(k) + " " + est_channel_names[k] + "\n";
  return h + "EST_Header_End\n";
}

// The real utterance as an EST binary file: records of 22 float32 (time, presence, 20 channels).
std::string as_binary(bool big_endian) {
  const std::string ascii = coart::detail::read_file(ema_path);
  std::vector<float> v;
  coart::detail::LineCursor lines(ascii);
  std::string_view line;
  std::size_t frames = 0;
  while (lines.next(line)) {
    const auto f = coart::detail::split_ws(line);
    if (f.empty()) continue;
    ++frames;
    for (auto x : f) v.push_back(static_cast<float>(std::stod(std::string(x))));
  }
  std::string out = header("binary", frames, big_endian ? "10" : "01");
  for (float x : v) {
    unsigned char b[4];
    std::memcpy(b, &x, 4);
    if (big_endian) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
    out.append(reinterpret_cast<const char*>(b), 4);
  }
  return out;
}
}  // namespace

TEST_CASE("MOCHA EMA, headerless ASCII: the bundled utterance") {
  const auto t = coart::read_est(ema_path);
  CHECK(t.frames() == 966);
  CHECK(t.rate == 500);
  CHECK(t.channel_count() == 18);  // the two unused '****' channels dropped
  CHECK(t.channels[2] == "ul.x");
  CHECK(t.channels.back() == "bn.y");
  CHECK(t.values(0, 0) == doctest::Approx(6.324606));
  CHECK(t.duration() == doctest::Approx(1.93));
}

TEST_CASE("EST binary, little- and big-endian, and EST ASCII read the same numbers") {
  const auto ascii = coart::read_est(ema_path);
  for (bool big : {false, true}) {
    CAPTURE(big);
    const auto b = coart::parse_est(as_binary(big), "u.est");
    CHECK(b.format == std::string("MOCHA EST (binary, ") + (big ? "big" : "little") + "-endian)");
    CHECK(b.frames() == 966);
    CHECK(b.channels == ascii.channels);
    CHECK(((b.values - ascii.values).cwiseAbs().array() <=
           1e-3 * (1 + ascii.values.cwiseAbs().array()))
              .all());
  }
  const auto e = coart::parse_est(header("ascii", 2) + "0 1 " + std::string(40, ' ') +
                                      "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20\n0.002 0 "
                                      "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20\n",
                                  "a.est");
  CHECK(e.frames() == 2);
  CHECK(e.values(0, 0) == 1);
  CHECK(std::isnan(e.values(1, 0)));  // presence 0 = missing frame
}

TEST_CASE("EST: malformed inputs") {
  const std::string bin = as_binary(false);
  std::string huge = bin;
  huge.replace(huge.find("NumFrames 966"), 13, "NumFrames 999999999");
  std::string wrong_order = bin;
  wrong_order.replace(wrong_order.find("ByteOrder 01"), 12, "ByteOrder 33");
  std::string nan_bin = bin;
  const float nan = std::nanf("");
  std::memcpy(nan_bin.data() + nan_bin.size() - 4, &nan, 4);
  const std::vector<coart_test::Malformed> cases = {
      {"empty", "", "empty file"},
      {"wrong column count", "0.0 1 2 3\n", ":1: expected 22 columns"},
      {"text for a number",
       "0.0 1 " + std::string("x ") + "2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20\n",
       ":1: expected a coordinate, found 'x'"},
      {"truncated binary", bin.substr(0, bin.size() - 10),
       "NumFrames 966 x 22 float32 needs 85008 bytes"},
      {"header claims a billion frames", huge, "NumFrames 999999999"},
      {"bad byte order", wrong_order, "ByteOrder must be 01"},
      {"NaN in binary", nan_bin, "not a finite number"},
      {"no header end", header("binary", 1).substr(0, 60), "file ends before EST_Header_End"},
      {"not a track", "EST_File Wave\n", ":1: expected 'EST_File Track'"},
      {"ascii count off",
       header("ascii", 3) + "0 1 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20\n",
       "NumFrames says 3, the file has 1"},
  };
  coart_test::check_malformed(cases, "bad.est", [](const std::string& in, const std::string& src) {
    coart::parse_est(in, src);
  });
}
