#pragma once
/// \file npy.hpp
/// NumPy `.npy` arrays from bytes, and a 2-D `.npy` as a MotionTrack. No dependency.
///
/// The format (numpy.lib.format): the magic `\x93NUMPY`, a major and minor version byte (1.0, 2.0
/// or 3.0), the header length (2 bytes little-endian for 1.0, 4 bytes for 2.0 and 3.0), then a
/// Python dict literal `{'descr': '<f8', 'fortran_order': False, 'shape': (1200, 100), }` padded
/// with spaces and ended by a newline, then the data: prod(shape) items of the dtype, in C order
/// (last index fastest) or Fortran order (first index fastest).
///
/// Handled dtypes, little-endian (`<`), big-endian (`>`), native (`=`) or byte-order-free (`|`):
/// `b1` (bool), `i1 i2 i4 i8`, `u1 u2 u4 u8`, `f2 f4 f8`, and the strings `U<n>` (UTF-32,
/// returned as UTF-8) and `S<n>` (bytes). Structured, complex and object (pickled) arrays are
/// refused. A shape whose data does not fit the bytes given is an error before any allocation;
/// so is, in an array of no items (a zero in its shape), a dimension above
/// npy_max_empty_dimension (2^20), which nothing would bound otherwise.
///
///     NpyArray::values: prod(shape) numbers in C order (int64 beyond 2^53 loses precision);
///     NpyArray::strings: prod(shape) strings for U and S dtypes; shape {} = 0-d (one item)
///
/// Example:
///     auto a = coart::read_npy("expressions.npy");   // a.shape == {1200, 100}, a.at(0, 5)
///     auto m = coart::read_npy_motion("take.npy", 30);  // channels c00, c01, ... at 30 fps

#include <coart/core/motion_track.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace coart {

/// One array of a `.npy` file.
struct NpyArray {
  std::string descr;                 ///< the dtype as written, e.g. "<f8", ">i4", "<U9"
  char kind = 'f';                   ///< b, i, u, f (numbers) or U, S (strings)
  std::size_t item_size = 8;         ///< bytes per item
  bool fortran_order = false;        ///< the file's order; values are always C order
  std::vector<std::size_t> shape;    ///< empty = 0-d
  std::vector<double> values;        ///< numbers, C order
  std::vector<std::string> strings;  ///< U and S items, C order

  bool is_string() const { return kind == 'U' || kind == 'S'; }
  /// Items: the product of the shape (1 for 0-d).
  std::size_t size() const {
    std::size_t n = 1;
    for (auto d : shape) n *= d;
    return n;
  }
  /// Item (i, j) of a 2-D numeric array.
  double at(std::size_t i, std::size_t j) const {
    COART_ASSERT(shape.size() == 2 && i < shape[0] && j < shape[1]);
    return values[i * shape[1] + j];
  }
  /// "(1200, 100) <f8", as numpy prints a shape.
  std::string describe() const {
    std::string s = "(";
    for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
    if (shape.size() == 1) s += ",";
    return s + ") " + descr;
  }
};

/// The largest dimension parse_npy() accepts in an array of no items (shape (0, 10^12)).
inline constexpr std::size_t npy_max_empty_dimension = std::size_t(1) << 20;

namespace detail {

/// prefix + index, zero-padded to two digits or more as `count` needs: c00..c99, c000..c100.
inline std::vector<std::string> numbered_names(const std::string& prefix, std::size_t count) {
  std::size_t width = 2;
  for (std::size_t m = 100; m < count; m *= 10) ++width;
  std::vector<std::string> names;
  for (std::size_t j = 0; j < count; ++j) {
    const std::string num = std::to_string(j);
    names.push_back(prefix + std::string(width - std::min(width, num.size()), '0') + num);
  }
  return names;
}

/// A cursor over the header dict literal; errors name the byte offset in the file.
class NpyHeader {
 public:
  NpyHeader(std::string_view text, std::size_t offset, const std::string& source)
      : t_(text), base_(offset), src_(source) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw ParseError(Location::at_byte(src_, base_ + p_), "NPY header: " + message);
  }
  void skip_ws() {
    while (p_ < t_.size() && (t_[p_] == ' ' || t_[p_] == '\t' || t_[p_] == '\n' || t_[p_] == '\r'))
      ++p_;
  }
  bool peek(char c) {
    skip_ws();
    return p_ < t_.size() && t_[p_] == c;
  }
  bool eat(char c) { return peek(c) ? (++p_, true) : false; }
  void expect(char c, const char* what) {
    if (!eat(c)) fail(std::string("expected ") + what + ", found " + found());
  }
  std::string found() const {
    if (p_ >= t_.size()) return "the end of the header";
    return quoted(t_.substr(p_, 20));
  }
  std::string string_literal() {
    skip_ws();
    if (p_ >= t_.size() || (t_[p_] != '\'' && t_[p_] != '"'))
      fail("expected a quoted string, found " + found());
    const char q = t_[p_++];
    const auto e = t_.find(q, p_);
    if (e == std::string_view::npos) fail("unterminated string");
    std::string s(t_.substr(p_, e - p_));
    p_ = e + 1;
    return s;
  }
  bool boolean() {
    skip_ws();
    if (t_.substr(p_, 4) == "True") return p_ += 4, true;
    if (t_.substr(p_, 5) == "False") return p_ += 5, false;
    fail("expected True or False, found " + found());
  }
  std::vector<std::size_t> shape() {
    expect('(', "'(' (a shape tuple)");
    std::vector<std::size_t> s;
    while (!eat(')')) {
      skip_ws();
      std::size_t v = 0, digits = 0;
      while (p_ < t_.size() && t_[p_] >= '0' && t_[p_] <= '9') {
        if (v > (std::numeric_limits<std::size_t>::max() - 9) / 10) fail("dimension too large");
        v = v * 10 + static_cast<std::size_t>(t_[p_++] - '0');
        ++digits;
      }
      if (p_ < t_.size() && t_[p_] == 'L') ++p_;  // Python 2 long
      if (digits == 0) fail("expected a dimension (a whole number), found " + found());
      if (s.size() == 32) fail("more than 32 dimensions");
      s.push_back(v);
      if (!eat(',')) {
        expect(')', "',' or ')' in the shape");
        break;
      }
    }
    return s;
  }
  bool at_end() {
    skip_ws();
    return p_ >= t_.size();
  }
  std::size_t pos() const { return p_; }

 private:
  std::string_view t_;
  std::size_t p_ = 0, base_;
  const std::string& src_;
};

inline std::uint64_t npy_load_uint(const unsigned char* b, std::size_t n, bool big) {
  std::uint64_t v = 0;
  for (std::size_t k = 0; k < n; ++k) v |= std::uint64_t{b[big ? n - 1 - k : k]} << (8 * k);
  return v;
}

inline double npy_half(std::uint16_t h) {
  const int e = (h >> 10) & 0x1f, m = h & 0x3ff;
  const double sign = (h & 0x8000) ? -1.0 : 1.0;
  if (e == 0) return sign * std::ldexp(m, -24);
  if (e == 31) return m ? std::nan("") : sign * std::numeric_limits<double>::infinity();
  return sign * std::ldexp(m + 1024, e - 25);
}

inline double npy_number(const unsigned char* b, char kind, std::size_t size, bool big) {
  const std::uint64_t u = npy_load_uint(b, size, big);
  switch (kind) {
    case 'b':
    case 'u': return static_cast<double>(u);
    case 'i': {
      const unsigned shift = static_cast<unsigned>(64 - 8 * size);
      return static_cast<double>(static_cast<std::int64_t>(u << shift) >> shift);
    }
    default:
      if (size == 2) return npy_half(static_cast<std::uint16_t>(u));
      if (size == 4)
        return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(u)));
      return std::bit_cast<double>(u);
  }
}

inline std::string npy_string(const unsigned char* b, char kind, std::size_t size, bool big) {
  std::string s;
  if (kind == 'S') {
    s.assign(reinterpret_cast<const char*>(b), size);
  } else {
    for (std::size_t k = 0; k + 4 <= size; k += 4) {
      auto cp = static_cast<std::uint32_t>(npy_load_uint(b + k, 4, big));
      if (cp == 0) break;
      if (cp > 0x10FFFF || (cp >= 0xD800 && cp < 0xE000)) cp = 0xFFFD;
      append_utf8(s, cp);
    }
  }
  const auto nul = s.find('\0');  // numpy pads with NULs
  if (nul != std::string::npos) s.resize(nul);
  return s;
}

// the magic, the version and the header length: where the header starts, and its length
inline std::pair<std::size_t, std::size_t> npy_header_span(std::string_view data,
                                                           const std::string& source) {
  const auto* u = reinterpret_cast<const unsigned char*>(data.data());
  if (data.size() < 10 || data.substr(0, 6) != std::string_view("\x93NUMPY", 6))
    throw ParseError(Location::at_byte(source, 0),
                     data.size() < 10
                         ? "too short for an NPY file (" + std::to_string(data.size()) + " bytes)"
                         : "not an NPY file (no \\x93NUMPY magic)");
  const unsigned major = u[6], minor = u[7];
  if (major < 1 || major > 3 || minor != 0)
    throw ParseError(Location::at_byte(source, 6), "NPY version " + std::to_string(major) + "." +
                                                       std::to_string(minor) +
                                                       " is not supported (1.0, 2.0, 3.0)");
  const std::size_t len_bytes = major == 1 ? 2 : 4, start = 8 + len_bytes;
  if (data.size() < start)
    throw ParseError(Location::at_byte(source, 8), "file ends inside the header length");
  const auto header_len = static_cast<std::size_t>(npy_load_uint(u + 8, len_bytes, false));
  if (header_len > data.size() - start)
    throw ParseError(Location::at_byte(source, 8),
                     "header length " + std::to_string(header_len) + " exceeds the file (" +
                         std::to_string(data.size() - start) + " bytes after it)");
  return {start, header_len};
}

// the header's dict: descr, fortran_order and shape into a
inline void npy_read_dict(std::string_view header, std::size_t start, const std::string& source,
                          NpyArray& a) {
  NpyHeader h(header, start, source);
  bool have_descr = false, have_order = false, have_shape = false;
  h.expect('{', "'{'");
  while (!h.eat('}')) {
    const std::string key = h.string_literal();
    h.expect(':', "':'");
    if (key == "descr") {
      if (h.peek('[')) h.fail("structured dtypes (a field list) are not supported");
      a.descr = h.string_literal();
      have_descr = true;
    } else if (key == "fortran_order") {
      a.fortran_order = h.boolean();
      have_order = true;
    } else if (key == "shape") {
      a.shape = h.shape();
      have_shape = true;
    } else {
      h.fail("unknown key '" + key + "'");
    }
    if (!h.eat(',')) {
      h.expect('}', "',' or '}'");
      break;
    }
  }
  if (!h.at_end()) h.fail("text after the dict: " + h.found());
  if (!have_descr || !have_order || !have_shape)
    throw ParseError(Location::at_byte(source, start),
                     "NPY header lacks 'descr', 'fortran_order' or 'shape'");
}

// dtype: byte order, kind, item size into a; whether the items are big-endian
inline bool npy_dtype(const Location& at_descr, NpyArray& a) {
  const std::string& d = a.descr;
  std::size_t size = 0;
  bool digits_ok = d.size() >= 3;
  for (std::size_t k = 2; k < d.size() && digits_ok; ++k) {
    digits_ok = d[k] >= '0' && d[k] <= '9' && size < 1'000'000;
    size = size * 10 + static_cast<std::size_t>(d[k] - '0');
  }
  const char order = d.empty() ? '?' : d[0];
  a.kind = d.size() > 1 ? d[1] : '?';
  a.item_size = size;
  const bool numeric_size =
      (a.kind == 'b' && size == 1) ||
      ((a.kind == 'i' || a.kind == 'u') && (size == 1 || size == 2 || size == 4 || size == 8)) ||
      (a.kind == 'f' && (size == 2 || size == 4 || size == 8));
  const bool string_size = (a.kind == 'S' && size > 0) || (a.kind == 'U' && size > 0);
  if (!digits_ok || (order != '<' && order != '>' && order != '=' && order != '|') ||
      !(numeric_size || string_size))
    throw ParseError(at_descr, "unsupported dtype '" + d +
                                   "' (expected b1, i1-i8, u1-u8, f2, f4, f8, U<n> or S<n>, with "
                                   "byte order <, >, = or |)");
  if (a.kind == 'U') a.item_size = size * 4;
  return order == '>' || (order == '=' && std::endian::native == std::endian::big);
}

// prod(shape), checked for overflow and against the `have` bytes of data at `offset`
inline std::size_t npy_item_count(const NpyArray& a, const Location& at_descr,
                                  const std::string& source, std::size_t offset, std::size_t have) {
  std::size_t count = 1;
  constexpr auto max = std::numeric_limits<std::size_t>::max();
  for (auto dim : a.shape) {
    if (dim != 0 && count > max / dim)
      throw ParseError(at_descr, "shape " + a.describe() + " overflows");
    count *= dim;
  }
  if (count > max / a.item_size) throw ParseError(at_descr, "shape " + a.describe() + " overflows");
  if (count == 0)
    for (auto dim : a.shape)
      if (dim > npy_max_empty_dimension)
        throw ParseError(at_descr, "shape " + a.describe() + ": an empty array with a dimension " +
                                       "above " + std::to_string(npy_max_empty_dimension));
  if (count * a.item_size != have)
    throw ParseError(Location::at_byte(source, offset),
                     "shape " + a.describe() + " needs " + std::to_string(count * a.item_size) +
                         " bytes of data, the file has " + std::to_string(have));
  return count;
}

// file order -> C order: walk the file's items with a multi-index (first index fastest when
// Fortran), placing each at its C offset
inline void npy_read_items(const unsigned char* p, std::size_t count, bool big, NpyArray& a) {
  const std::size_t nd = a.shape.size();
  std::vector<std::size_t> c_stride(nd, 1), idx(nd, 0);
  for (std::size_t k = nd; k-- > 1;) c_stride[k - 1] = c_stride[k] * a.shape[k];
  auto c_offset = [&] {
    std::size_t o = 0;
    for (std::size_t k = 0; k < nd; ++k) o += idx[k] * c_stride[k];
    return o;
  };
  auto advance = [&] {
    if (a.fortran_order) {
      for (std::size_t k = 0; k < nd && ++idx[k] == a.shape[k]; ++k) idx[k] = 0;
    } else {
      for (std::size_t k = nd; k-- > 0 && ++idx[k] == a.shape[k];) idx[k] = 0;
    }
  };
  const bool reorder = a.fortran_order && nd > 1;
  if (a.is_string()) {
    a.strings.resize(count);
    for (std::size_t i = 0; i < count; ++i, p += a.item_size, advance())
      a.strings[reorder ? c_offset() : i] = npy_string(p, a.kind, a.item_size, big);
  } else {
    a.values.resize(count);
    for (std::size_t i = 0; i < count; ++i, p += a.item_size, advance())
      a.values[reorder ? c_offset() : i] = npy_number(p, a.kind, a.item_size, big);
  }
}

}  // namespace detail

/// Parse a whole `.npy` file. `source` names it in errors ("take.npz/poses.npy").
inline NpyArray parse_npy(std::string_view data, const std::string& source) {
  const auto [start, header_len] = detail::npy_header_span(data, source);
  NpyArray a;
  detail::npy_read_dict(data.substr(start, header_len), start, source, a);
  const Location at_descr = Location::at_byte(source, start);
  const bool big = detail::npy_dtype(at_descr, a);
  // the data: exactly prod(shape) items, checked before allocating
  const std::size_t offset = start + header_len;
  const std::size_t count =
      detail::npy_item_count(a, at_descr, source, offset, data.size() - offset);
  detail::npy_read_items(reinterpret_cast<const unsigned char*>(data.data()) + offset, count, big,
                         a);
  return a;
}

inline NpyArray read_npy(const std::string& path) {
  return parse_npy(detail::read_file(path), path);
}

/// A 2-D numeric array (frames x channels) as motion: channels `<prefix>00`, `<prefix>01`, ...
/// (more digits past 100 channels), times k / fps from 0. Infinite values are an error; NaN is
/// missing.
inline MotionTrack npy_motion(const NpyArray& a, double fps, const std::string& source,
                              const std::string& prefix = "c") {
  if (a.is_string() || a.shape.size() != 2)
    throw ParseError(Location{source},
                     "expected a 2-D numeric array (frames, channels), found " + a.describe());
  if (!(fps > 0) || !std::isfinite(fps))
    throw OptionError("NPY motion: the frame rate must be positive, not " + std::to_string(fps));
  const std::size_t n = a.shape[0], c = a.shape[1];
  if (n == 0 || c == 0)
    throw ParseError(Location{source},
                     "no motion: " + a.describe() + " has no " + (n == 0 ? "frames" : "channels"));
  MotionTrack t;
  t.source = source;
  t.rate = fps;
  t.channels = detail::numbered_names(prefix, c);
  t.values.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(c));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < c; ++j) {
      const double v = a.values[i * c + j];
      if (std::isinf(v))
        throw ParseError(Location{source},
                         "item (" + std::to_string(i) + ", " + std::to_string(j) + ") is infinite");
      t.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v;
    }
  t.times.resize(n);
  for (std::size_t i = 0; i < n; ++i) t.times[i] = static_cast<double>(i) / fps;
  t.validate();
  return t;
}

/// `.npy` bytes of shape (frames, channels) as motion at `fps` frames per second.
inline MotionTrack parse_npy_motion(std::string_view data, const std::string& source,
                                    double fps = 30) {
  MotionTrack t = npy_motion(parse_npy(data, source), fps, source);
  t.format = "NumPy .npy (frames x channels)";
  return t;
}

inline MotionTrack read_npy_motion(const std::string& path, double fps = 30) {
  return parse_npy_motion(detail::read_file(path), path, fps);
}

}  // namespace coart
