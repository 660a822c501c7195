#include <coart/io/npy.hpp>
#include <coart/io/read.hpp>

#include "malformed.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

namespace {

// An NPY file as numpy writes it: magic, version, header length, the dict padded with spaces to
// a multiple of 64 bytes and ended by a newline, then the data.
std::string npy(const std::string& descr, bool fortran, const std::string& shape,
                const std::string& data, int major = 1) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
                     ", 'shape': " + shape + ", }";
  const std::size_t prefix = major == 1 ? 10 : 12;
  while ((prefix + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(major);
  out += '\0';
  const std::size_t n = dict.size();
  out += static_cast<char>(n & 0xff);
  out += static_cast<char>((n >> 8) & 0xff);
  if (major != 1) out += std::string(2, '\0');
  return out + dict + data;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  return s.replace(s.find(from), from.size(), to);
}

template <class T>
std::string bytes_of(std::initializer_list<T> values, bool big_endian = false) {
  std::string out;
  for (T v : values) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_endian) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
  }
  return out;
}

}  // namespace

TEST_CASE("npy: float64 2-D, C order, version 1.0") {
  const auto a = coart::parse_npy(
      npy("<f8", false, "(2, 3)", bytes_of<double>({1.5, -2, 3, 4, 5.25, 6})), "a.npy");
  CHECK(a.descr == "<f8");
  CHECK(a.shape == std::vector<std::size_t>{2, 3});
  CHECK(a.size() == 6);
  CHECK(a.at(0, 0) == 1.5);
  CHECK(a.at(0, 1) == -2);
  CHECK(a.at(1, 2) == 6);
  CHECK(a.describe() == "(2, 3) <f8");
}

TEST_CASE("npy: Fortran order is returned in C order") {
  // numpy.asfortranarray([[1, 2, 3], [4, 5, 6]]) stores 1 4 2 5 3 6
  const auto a = coart::parse_npy(
      npy("<i4", true, "(2, 3)", bytes_of<std::int32_t>({1, 4, 2, 5, 3, 6})), "f.npy");
  CHECK(a.fortran_order);
  CHECK(a.values == std::vector<double>{1, 2, 3, 4, 5, 6});
  // 3-D: shape (2, 2, 2), Fortran index (i, j, k) at i + 2j + 4k
  const auto b = coart::parse_npy(
      npy("<u1", true, "(2, 2, 2)", std::string("\x00\x04\x02\x06\x01\x05\x03\x07", 8)), "g.npy");
  CHECK(b.values == std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7});
}

TEST_CASE("npy: each numeric dtype, little and big endian") {
  using V = std::vector<double>;
  auto values = [](const std::string& descr, const std::string& data, std::size_t n) {
    return coart::parse_npy(npy(descr, false, "(" + std::to_string(n) + ",)", data), "d.npy")
        .values;
  };
  CHECK(values("<f4", bytes_of<float>({0.25f, -8.5f}), 2) == V{0.25, -8.5});
  CHECK(values(">f4", bytes_of<float>({0.25f, -8.5f}, true), 2) == V{0.25, -8.5});
  CHECK(values(">f8", bytes_of<double>({1e300, -0.125}, true), 2) == V{1e300, -0.125});
  CHECK(values("<i8", bytes_of<std::int64_t>({-5, 1LL << 40}), 2) == V{-5, 1099511627776.0});
  CHECK(values(">i2", bytes_of<std::int16_t>({-300, 7}, true), 2) == V{-300, 7});
  CHECK(values("|i1", std::string("\xff\x7f", 2), 2) == V{-1, 127});
  CHECK(values("|u1", std::string("\xff\x00", 2), 2) == V{255, 0});
  CHECK(values("<u2", bytes_of<std::uint16_t>({65535, 1}), 2) == V{65535, 1});
  CHECK(values(">u4", bytes_of<std::uint32_t>({4000000000u, 2}, true), 2) == V{4e9, 2});
  CHECK(values("<u8", bytes_of<std::uint64_t>({12345678901ULL}), 1) == V{12345678901.0});
  CHECK(values("|b1", std::string("\x01\x00", 2), 2) == V{1, 0});
  // float16: 1.0 = 0x3c00, -2.5 = 0xc100, 2^-24 (smallest subnormal) = 0x0001
  CHECK(values("<f2", bytes_of<std::uint16_t>({0x3c00, 0xc100, 0x0001}), 3) ==
        V{1.0, -2.5, std::ldexp(1.0, -24)});
  const auto nan = values("<f4", bytes_of<float>({std::nanf("")}), 1);
  CHECK(std::isnan(nan[0]));
}

TEST_CASE("npy: versions 2.0 and 3.0, 0-d arrays and strings") {
  const auto v2 = coart::parse_npy(npy("<f8", false, "(1,)", bytes_of<double>({7.0}), 2), "v2");
  CHECK(v2.values == std::vector<double>{7.0});
  const auto v3 = coart::parse_npy(npy("<i4", false, "()", bytes_of<std::int32_t>({30}), 3), "v3");
  CHECK(v3.shape.empty());
  CHECK(v3.size() == 1);
  CHECK(v3.values == std::vector<double>{30});
  CHECK(v3.describe() == "() <i4");
  // np.array('smplx2020'): <U9, UTF-32 little-endian; and b'ab' as |S3 with a NUL pad
  std::string u;
  for (char c : std::string("smplx2020")) u += std::string(1, c) + std::string(3, '\0');
  const auto s = coart::parse_npy(npy("<U9", false, "()", u), "u.npy");
  REQUIRE(s.is_string());
  CHECK(s.strings == std::vector<std::string>{"smplx2020"});
  const auto b = coart::parse_npy(npy("|S3", false, "(2,)", std::string("ab\0xyz", 6)), "s.npy");
  CHECK(b.strings == std::vector<std::string>{"ab", "xyz"});
  // an empty array
  const auto e = coart::parse_npy(npy("<f8", false, "(0, 4)", ""), "e.npy");
  CHECK(e.size() == 0);
}

TEST_CASE("npy: malformed input names the file and the place") {
  const std::string good = npy("<f8", false, "(2, 2)", bytes_of<double>({1, 2, 3, 4}));
  std::string huge_len = good;
  huge_len[8] = '\xff', huge_len[9] = '\xff';
  coart_test::check_malformed(
      {
          {"empty", "", "too short for an NPY file"},
          {"bad magic", "\x89PNG\r\n\x1a\n0000000000", "byte 0: not an NPY file"},
          {"version 4", "\x93NUMPY\x04" + good.substr(7), "byte 6: NPY version 4.0"},
          {"truncated header length", std::string("\x93NUMPY\x02\x00\x10", 9) + "x",
           "header length"},
          {"header beyond the file", huge_len, "byte 8: header length 65535 exceeds the file"},
          {"truncated data", good.substr(0, good.size() - 1),
           "byte 128: shape (2, 2) <f8 needs 32 bytes of data, the file has 31"},
          {"extra data", good + "x", "needs 32 bytes of data, the file has 33"},
          {"declared shape beyond the data",
           npy("<f8", false, "(100000000000, 100000)", bytes_of<double>({1})),
           "needs 80000000000000000 bytes of data, the file has 8"},
          {"overflowing shape", npy("<f8", false, "(4294967296, 4294967296, 4294967296)", ""),
           "overflows"},
          {"object dtype", npy("|O", false, "(1,)", "12345678"), "unsupported dtype '|O'"},
          {"complex dtype", npy("<c16", false, "(1,)", std::string(16, '\0')),
           "unsupported dtype '<c16'"},
          {"odd integer size", npy("<i3", false, "(1,)", "abc"), "unsupported dtype '<i3'"},
          {"structured dtype", replaced(npy("<f8", false, "(1,)", ""), "'<f8'", "[('a'"),
           "byte 20: NPY header: structured dtypes"},
          {"unknown key", replaced(npy("<f8", false, "(1,)", ""), "'shape'", "'shapx'"),
           "unknown key 'shapx'"},
          {"no shape",
           replaced(npy("<f8", false, "(1,)", ""), "'shape': (1,), ", std::string(15, ' ')),
           "lacks 'descr', 'fortran_order' or 'shape'"},
          {"bad shape", npy("<f8", false, "(2, x)", ""), "expected a dimension"},
          {"bad bool", replaced(npy("<f8", false, "(1,)", ""), "False", "Nope,"), "True or False"},
          {"no dict", replaced(npy("<f8", false, "(1,)", ""), "{", " "), "expected '{'"},
      },
      "bad.npy", [](const std::string& in, const std::string& src) { coart::parse_npy(in, src); });
}

TEST_CASE("npy: a 2-D array as motion, channels c00.., 30 fps by default") {
  const std::string path = "npy_motion_test.npy";
  {
    std::ofstream f(path, std::ios::binary);
    f << npy("<f4", false, "(3, 2)", bytes_of<float>({0, 1, 2, 3, 4, 5}));
  }
  const auto t = coart::read_npy_motion(path);
  CHECK(t.frames() == 3);
  CHECK(t.channels == std::vector<std::string>{"c00", "c01"});
  CHECK(t.rate == 30);
  CHECK(t.times[2] == doctest::Approx(2.0 / 30));
  CHECK(t.values(2, 1) == 5);
  CHECK(t.format == "NumPy .npy (frames x channels)");
  CHECK(coart::read_npy_motion(path, 60).times[1] == doctest::Approx(1.0 / 60));
  // read_motion dispatches .npy here
  CHECK(coart::read_motion(path).channels == t.channels);
  CHECK(coart::file_kind(path) == coart::FileKind::motion);
  // a 1-D array is not motion; a 101-column one gets three-digit names
  CHECK_THROWS_WITH_AS(
      coart::parse_npy_motion(npy("<f8", false, "(2,)", bytes_of<double>({1, 2})), "one.npy"),
      doctest::Contains("expected a 2-D numeric array"), coart::ParseError);
  const auto wide =
      coart::parse_npy_motion(npy("|u1", false, "(1, 101)", std::string(101, '\x01')), "wide.npy");
  CHECK(wide.channels.front() == "c000");
  CHECK(wide.channels.back() == "c100");
}

TEST_CASE("npy: an empty array's dimensions are bounded; motion needs frames and channels") {
  const auto wide = npy("<f8", false, "(0, 1000000000000)", "");
  const auto long_ = npy("<f8", false, "(1000000000000, 0)", "");
  CHECK_THROWS_WITH_AS(coart::parse_npy(wide, "wide.npy"),
                       "coart: wide.npy: byte 10: shape (0, 1000000000000) <f8: an empty array "
                       "with a dimension above 1048576",
                       coart::ParseError);
  CHECK_THROWS_AS(coart::parse_npy(long_, "long.npy"), coart::ParseError);
  CHECK(coart::parse_npy(npy("<f8", false, "(0, 5)", ""), "e.npy").values.empty());
  CHECK_THROWS_WITH_AS(coart::parse_npy_motion(npy("<f8", false, "(0, 5)", ""), "e.npy"),
                       "coart: e.npy: no motion: (0, 5) <f8 has no frames", coart::ParseError);
  CHECK_THROWS_WITH_AS(coart::parse_npy_motion(npy("<f8", false, "(7, 0)", ""), "e.npy"),
                       "coart: e.npy: no motion: (7, 0) <f8 has no channels", coart::ParseError);
}
