#pragma once
/// \file text.hpp
/// Text and file helpers that readers, writers and tools share: the whole file as bytes
/// (read_file), numbers parsed and printed for messages (try_parse_double, format_number), fields
/// and words (split, split_ws, trim), comparisons without case (equals_ci, starts_with_ci), the
/// extension of a path (extension_of), text to speak cut into sentences (split_sentences), and
/// a sound file given where text is expected recognised by its signature (sound_file_format).
///
/// Example:
///     for (auto field : coart::split("0.5, 1.25,,2", ",", false)) {
///       double v;
///       if (coart::try_parse_double(field, v)) use(v);   // 0.5, 1.25, 2
///     }
///     if (coart::equals_ci(coart::extension_of("take.CSV"), "csv")) ...

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace coart {

/// The most read_file() reads from a pipe (`/dev/stdin`, `/dev/fd/N`): 1 GiB.
inline constexpr std::size_t max_stream_bytes = std::size_t(1) << 30;

/// The whole file at `path` as bytes. IoError naming the file when it cannot be read (missing,
/// a directory, a read error). Only regular files are read, and the standard input or an
/// inherited descriptor named `/dev/stdin` or `/dev/fd/N` (a pipe: read up to max_stream_bytes);
/// a FIFO, a device or a socket found under another name is refused, so it cannot block.
COART_FUNCTION std::string read_file(const std::string& path);

/// `v` for a message: 6 significant digits ("1.79769e+308", not 309 digits), "nan", "inf".
inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// `s` without the white space (" \t\r\n\f\v") at its ends.
inline std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n\f\v");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n\f\v");
  return s.substr(b, e - b + 1);
}

/// Whether `s` starts with `prefix`, ASCII letters compared without case ("JawOpen", "jaw").
inline bool starts_with_ci(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[i])) !=
        std::tolower(static_cast<unsigned char>(prefix[i])))
      return false;
  return true;
}

/// Whether `a` and `b` are equal, ASCII letters compared without case ("CSV", "csv").
inline bool equals_ci(std::string_view a, std::string_view b) {
  return a.size() == b.size() && starts_with_ci(a, b);
}

/// The fields of `s` between any of the characters `seps` (views into `s`); `keep_empty` keeps
/// the empty fields (CSV cells, TRC tabs), else they are dropped: split("a,,b", ",", true) is
/// {"a", "", "b"}, split("a,,b", ",", false) is {"a", "b"}.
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

/// The words of `s` between spaces, tabs and line ends (no empty ones).
inline std::vector<std::string_view> split_ws(std::string_view s) {
  return split(s, " \t\r\n", false);
}

/// Parse `tok` (white space around it and a leading '+' allowed) as a finite number into
/// `out`; false, for anything else ("1e999", "nan", "3 m", ""), with `out` unspecified.
inline bool try_parse_double(std::string_view tok, double& out) {
  tok = trim(tok);
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size() && std::isfinite(out);
}

/// The extension of the file name in `path`, without its dot and as written ("take.TextGrid":
/// "TextGrid"); empty when the name has none (a dot in a folder name does not count).
inline std::string_view extension_of(std::string_view path) {
  const auto slash = path.find_last_of("/\\");
  const auto dot = path.find_last_of('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

/// The sound file format whose signature `bytes` (a file's first bytes) start with: "WAV"
/// (RIFF or RF64 WAVE), "FLAC", "Ogg", "MP3" (an ID3 tag), "AIFF"; empty for none. Readers of
/// text name it when a recording is given where text is expected.
inline std::string_view sound_file_format(std::string_view bytes) {
  if ((bytes.rfind("RIFF", 0) == 0 || bytes.rfind("RF64", 0) == 0) && bytes.size() >= 12 &&
      bytes.substr(8, 4) == "WAVE")
    return "WAV";
  if (bytes.rfind("fLaC", 0) == 0) return "FLAC";
  if (bytes.rfind("OggS", 0) == 0) return "Ogg";
  if (bytes.rfind("ID3", 0) == 0) return "MP3";
  if (bytes.rfind("FORM", 0) == 0 && bytes.size() >= 12 &&
      (bytes.substr(8, 4) == "AIFF" || bytes.substr(8, 4) == "AIFC"))
    return "AIFF";
  return {};
}

/// ParseError naming `source` when `bytes` are a sound file (sound_file_format()): "this is
/// audio (WAV), not `expected`", and `hint` after it when given.
inline void refuse_sound_file(std::string_view bytes, const std::string& source,
                              std::string_view expected, std::string_view hint = {}) {
  const std::string_view f = sound_file_format(bytes);
  if (f.empty()) return;
  throw ParseError(Location{source}, "this is audio (" + std::string(f) + "), not " +
                                         std::string(expected) +
                                         (hint.empty() ? "" : ": " + std::string(hint)));
}

/// Text to speak cut into sentences, so a speech engine synthesizes one utterance at a time:
/// a sentence ends at '.', '!', '?' or ';' followed by white space (not after a common title or
/// abbreviation such as "Dr." or "e.g.", nor after a single capital as in "J. Smith"), and at a
/// blank line. A sentence of more than `max_words` words is cut after its last comma before the
/// limit, or at the limit. White space is collapsed; nothing but white space is lost.
inline std::vector<std::string> split_sentences(std::string_view text, std::size_t max_words = 40) {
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

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/core/text.cpp>
#endif
