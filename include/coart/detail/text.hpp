#pragma once
// Private: walking lines with their numbers, parsing numbers with the place named in the error,
// and UTF-16 to UTF-8. Used by the readers in coart/io. The helpers that are public live in
// coart/core/text.hpp.
#ifndef COART_DETAIL_INSIDE
#error "coart/detail/text.hpp is private: include a public coart header instead"
#endif

#include <coart/core/error.hpp>
#include <coart/core/text.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace coart::detail {

// The public text helpers (coart/core/text.hpp) under their former private names.
using coart::equals_ci;
using coart::extension_of;
using coart::format_number;
using coart::read_file;
using coart::split;
using coart::split_ws;
using coart::starts_with_ci;
using coart::trim;
using coart::try_parse_double;
/// split_sentences() under its former name.
inline std::vector<std::string> sentences(std::string_view text, std::size_t max_words = 40) {
  return split_sentences(text, max_words);
}

/// Lines of a text with 1-based numbers; handles \n, \r\n and \r.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const auto end = text_.find_first_of("\r\n", pos_);
    if (end == std::string_view::npos) {
      line = text_.substr(pos_);
      pos_ = text_.size();
    } else {
      line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      if (text_[end] == '\r' && pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
    }
    ++line_;
    return true;
  }
  std::size_t line() const { return line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0, line_ = 0;
};

inline std::string quoted(std::string_view s) {
  std::string r = "'";
  r.append(s.substr(0, 60));
  if (s.size() > 60) r += "...";
  r += "'";
  return r;
}

/// A finite double; ParseError at `where` naming what was expected and what was found.
inline double parse_double(std::string_view tok, const Location& where,
                           std::string_view what = "a number") {
  double v;
  if (!try_parse_double(tok, v))
    throw ParseError(where,
                     "expected " + std::string(what) + ", found " + detail::quoted(trim(tok)));
  return v;
}

/// A non-negative integer no larger than `max`.
inline std::uint64_t parse_count(std::string_view tok, const Location& where, std::string_view what,
                                 std::uint64_t max) {
  tok = trim(tok);
  std::uint64_t v = 0;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (r.ec != std::errc() || r.ptr != tok.data() + tok.size() || tok.empty())
    throw ParseError(
        where, "expected " + std::string(what) + " (a whole number), found " + detail::quoted(tok));
  if (v > max)
    throw ParseError(where, std::string(what) + " " + std::to_string(v) +
                                " is more than the input can hold (" + std::to_string(max) + ")");
  return v;
}

inline void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

/// Text as UTF-8: a UTF-8 BOM is dropped; UTF-16 (with a BOM, or detected by its zero bytes) is
/// converted. Unpaired surrogates become U+FFFD; an odd byte count is an error.
inline std::string to_utf8(std::string data, const std::string& source) {
  if (data.size() >= 3 && static_cast<unsigned char>(data[0]) == 0xEF &&
      static_cast<unsigned char>(data[1]) == 0xBB && static_cast<unsigned char>(data[2]) == 0xBF)
    return data.substr(3);
  bool le = false, be = false;
  std::size_t start = 0;
  if (data.size() >= 2) {
    const auto b0 = static_cast<unsigned char>(data[0]), b1 = static_cast<unsigned char>(data[1]);
    if (b0 == 0xFF && b1 == 0xFE)
      le = true, start = 2;
    else if (b0 == 0xFE && b1 == 0xFF)
      be = true, start = 2;
    else if (b0 != 0 && b1 == 0)
      le = true;
    else if (b0 == 0 && b1 != 0)
      be = true;
  }
  if (!le && !be) return data;
  if ((data.size() - start) % 2 != 0)
    throw ParseError(Location::at_byte(source, data.size() - 1),
                     "UTF-16 text with an odd number of bytes");
  std::string out;
  out.reserve((data.size() - start) / 2);
  auto unit = [&](std::size_t i) -> std::uint32_t {
    const auto a = static_cast<unsigned char>(data[i]), b = static_cast<unsigned char>(data[i + 1]);
    return le ? (a | (b << 8)) : ((a << 8) | b);
  };
  for (std::size_t i = start; i + 1 < data.size(); i += 2) {
    std::uint32_t u = unit(i);
    if (u >= 0xD800 && u < 0xDC00 && i + 3 < data.size()) {
      const std::uint32_t v = unit(i + 2);
      if (v >= 0xDC00 && v < 0xE000) {
        append_utf8(out, 0x10000 + ((u - 0xD800) << 10) + (v - 0xDC00));
        i += 2;
        continue;
      }
    }
    if (u >= 0xD800 && u < 0xE000) u = 0xFFFD;
    append_utf8(out, u);
  }
  return out;
}

}  // namespace coart::detail
