#pragma once
// Private: reading whole files, walking lines with their numbers, parsing numbers with the place
// named in the error, and UTF-16 to UTF-8. Used by the readers in coart/io.
#ifndef COART_DETAIL_INSIDE
#error "coart/detail/text.hpp is private: include a public coart header instead"
#endif

#include <coart/core/error.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace coart::detail {

/// The whole file as bytes. IoError names the file when it cannot be read.
inline std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw IoError(Location{path}, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(Location{path}, "cannot open for reading");
  std::string data;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) throw IoError(Location{path}, "cannot read");
  data.resize(static_cast<std::size_t>(size));
  in.seekg(0);
  if (!data.empty() && !in.read(data.data(), static_cast<std::streamsize>(data.size())))
    throw IoError(Location{path}, "read failed");
  return data;
}

/// A number for a message: 6 significant digits ("1.79769e+308", not 309 digits), "nan", "inf".
inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

inline std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n\f\v");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n\f\v");
  return s.substr(b, e - b + 1);
}

inline bool starts_with_ci(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[i])) !=
        std::tolower(static_cast<unsigned char>(prefix[i])))
      return false;
  return true;
}

inline bool equals_ci(std::string_view a, std::string_view b) {
  return a.size() == b.size() && starts_with_ci(a, b);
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

/// Split on any of `seps`; keep_empty keeps empty fields (CSV, TRC tabs).
inline std::vector<std::string_view> split(std::string_view s, std::string_view seps,
                                           bool keep_empty) {
  std::vector<std::string_view> out;
  std::size_t b = 0;
  for (;;) {
    const auto e = s.find_first_of(seps, b);
    const auto field = s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b);
    if (keep_empty || !field.empty()) out.push_back(field);
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
  return out;
}

inline std::vector<std::string_view> split_ws(std::string_view s) {
  return split(s, " \t\r\n", false);
}

inline std::string quoted(std::string_view s) {
  std::string r = "'";
  r.append(s.substr(0, 60));
  if (s.size() > 60) r += "...";
  r += "'";
  return r;
}

/// A finite double, or nothing.
inline bool try_parse_double(std::string_view tok, double& out) {
  tok = trim(tok);
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size() && std::isfinite(out);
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

/// The file name part of a path, for messages and format detection.
inline std::string_view extension_of(std::string_view path) {
  const auto slash = path.find_last_of("/\\");
  const auto dot = path.find_last_of('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

/// Text to speak cut into sentences, so a speech engine synthesizes one utterance at a time:
/// a sentence ends at '.', '!', '?' or ';' followed by white space (not after a common title or
/// abbreviation such as "Dr." or "e.g.", nor after a single capital as in "J. Smith"), and at a
/// blank line. A sentence of more than `max_words` words is cut after its last comma before the
/// limit, or at the limit. White space is collapsed; nothing but white space is lost.
inline std::vector<std::string> sentences(std::string_view text, std::size_t max_words = 40) {
  static constexpr std::string_view keep[] = {"mr.",  "mrs.", "ms.", "dr.",  "st.", "prof.",
                                              "e.g.", "i.e.", "vs.", "etc.", "jr.", "sr."};
  auto lower = [](std::string_view w) {
    std::string l(w);
    for (auto& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return l;
  };
  auto ends_sentence = [&](std::string_view w) {
    const char last = w.back();
    if (last != '.' && last != '!' && last != '?' && last != ';') return false;
    if (last != '.') return true;
    if (w.size() == 2 && std::isupper(static_cast<unsigned char>(w[0]))) return false;  // "J."
    for (auto k : keep)
      if (lower(w) == k) return false;
    return true;
  };
  std::vector<std::string> out;
  std::vector<std::string_view> words;
  auto flush = [&](std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) s += (i ? " " : "") + std::string(words[i]);
    if (!s.empty()) out.push_back(std::move(s));
    words.erase(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(n));
  };
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto b = text.find_first_not_of(" \t\r\n", pos);
    if (b == std::string_view::npos) break;
    // a blank line between the previous word and this one ends a sentence
    std::size_t newlines = 0;
    for (auto i = pos; i < b; ++i) newlines += text[i] == '\n';
    if (newlines >= 2) flush(words.size());
    auto e = text.find_first_of(" \t\r\n", b);
    if (e == std::string_view::npos) e = text.size();
    const auto w = text.substr(b, e - b);
    words.push_back(w);
    pos = e;
    if (ends_sentence(w)) {
      flush(words.size());
    } else if (words.size() > max_words) {
      std::size_t cut = words.size() - 1;  // after the last comma before the limit, else here
      for (std::size_t i = words.size() - 1; i-- > words.size() / 2;)
        if (words[i].back() == ',') {
          cut = i + 1;
          break;
        }
      flush(cut);
    }
  }
  flush(words.size());
  return out;
}

}  // namespace coart::detail
