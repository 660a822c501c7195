#pragma once
/// \file error.hpp
/// coart::Error and its subclasses: what coart throws for bad input.
///
/// Every message starts with `coart:` and, when the problem is in a file, names the file and the
/// place (line, or byte offset for binary files), what was expected and what was found:
///
///     coart: take1.TextGrid:12: expected 'xmax =', found 'xmin ='
///     coart: take1.c3d: byte 512: point count 4294967295 exceeds the file size
///
/// Broken preconditions (programmer errors) are not exceptions: see COART_ASSERT below.
/// Normal outcomes (an unseen n-gram, no path) are returned values, never exceptions.

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

/// COART_ASSERT(cond): checks a precondition. On when COART_ENABLE_ASSERTS is defined or NDEBUG is
/// not; define COART_ASSERT yourself before including coart to route it elsewhere.
/// With coart::precompiled (COART_PRECOMPILED) it is on exactly when COART_ENABLE_ASSERTS is
/// defined, NDEBUG or not: the library's inline functions and templates must be the same in the
/// library and in the program that links it. The CMake target passes the library's setting on to
/// its users; a program built with the other one does not link (below).
#ifndef COART_ASSERT
#if defined(COART_PRECOMPILED) ? defined(COART_ENABLE_ASSERTS) \
                               : (defined(COART_ENABLE_ASSERTS) || !defined(NDEBUG))
#define COART_ASSERT(cond) \
  ((cond) ? static_cast<void>(0) : ::coart::detail::assert_fail(#cond, __FILE__, __LINE__))
#else
#define COART_ASSERT(cond) static_cast<void>(0)
#endif
#endif

namespace coart {

namespace detail {
[[noreturn]] inline void assert_fail(const char* cond, const char* file, int line) {
  std::fprintf(stderr, "coart: assertion failed: %s (%s:%d)\n", cond, file, line);
  std::abort();
}

#ifdef COART_PRECOMPILED
// coart::precompiled defines the one of these that says how it was built (precompiled/io.cpp):
// a program whose COART_ENABLE_ASSERTS differs from the library's fails to link, with an
// undefined reference to the other.
#ifdef COART_ENABLE_ASSERTS
int precompiled_built_with_asserts();
[[maybe_unused]] static const int precompiled_asserts_agree = precompiled_built_with_asserts();
#else
int precompiled_built_without_asserts();
[[maybe_unused]] static const int precompiled_asserts_agree = precompiled_built_without_asserts();
#endif
#endif
}  // namespace detail

/// Where in an input a problem is: a file, and a 1-based line or a byte offset (or neither).
struct Location {
  std::string file;
  std::size_t line = 0;                             ///< 1-based; 0 = not a text position
  std::size_t byte = static_cast<std::size_t>(-1);  ///< byte offset; -1 = none

  static Location at_line(std::string file, std::size_t line) { return {std::move(file), line}; }
  static Location at_byte(std::string file, std::size_t byte) { return {std::move(file), 0, byte}; }
  bool has_byte() const { return byte != static_cast<std::size_t>(-1); }

  /// "file:12: ", "file: byte 40: ", "file: " or "".
  std::string prefix() const {
    if (file.empty() && line == 0 && !has_byte()) return {};
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) {
      s += ':';
      s += std::to_string(line);
    }
    s += ": ";
    if (has_byte()) {
      s += "byte ";
      s += std::to_string(byte);
      s += ": ";
    }
    return s;
  }
};

/// The longest message printable_message() keeps whole.
inline constexpr std::size_t max_message_bytes = 1000;
/// `m` as a message is shown (what every Error holds): control bytes other than tab and newline
/// (a NUL, an escape) as \xNN, and at most `max_message_bytes`, the middle elided, so a 10 MB
/// label read from a file is not repeated whole. For text from a file that goes into a message.
inline std::string printable_message(std::string_view m) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string s;
  for (char c : m) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 32 && c != '\n' && c != '\t') {
      s += "\\x";
      s += hex[u >> 4];
      s += hex[u & 15];
    } else {
      s += c;
    }
  }
  if (s.size() > max_message_bytes) {
    const std::size_t keep = max_message_bytes / 2;
    s = s.substr(0, keep) + " [... " + std::to_string(s.size() - 2 * keep) + " bytes ...] " +
        s.substr(s.size() - keep);
  }
  return s;
}

namespace detail {  // the former private names
using coart::max_message_bytes;
using coart::printable_message;
}  // namespace detail

/// The base of everything coart throws. what() starts with "coart: "; control bytes are shown
/// as \xNN and a very long message is elided in the middle (printable_message).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message)
      : std::runtime_error("coart: " + printable_message(message)) {}
};

/// Input that is not what coart expected: a file, a label, a number. Knows where.
class InputError : public Error {
 public:
  InputError(Location where, const std::string& message)
      : Error(where.prefix() + message), where_(std::move(where)) {}
  const Location& where() const noexcept { return where_; }

 private:
  Location where_;
};

/// A file that does not follow its format.
class ParseError : public InputError {
  using InputError::InputError;
};

/// A file that cannot be opened, read or written.
class IoError : public InputError {
  using InputError::InputError;
};

/// A label that the phone set does not know (and the policy says: error).
class UnknownLabelError : public InputError {
 public:
  UnknownLabelError(Location where, std::string label)
      : InputError(std::move(where), "unknown phone label '" + label + "'"),
        label_(std::move(label)) {}
  const std::string& label() const noexcept { return label_; }

 private:
  std::string label_;
};

/// Sizes that do not agree: channels, key shapes, vertex counts.
class DimensionError : public Error {
  using Error::Error;
};

/// Numbers that cannot be used: NaN or infinity where finite values are required.
class NumericError : public Error {
  using Error::Error;
};

/// An option out of its range (a degree of 9, an order of 5, a negative lambda).
class OptionError : public Error {
  using Error::Error;
};

}  // namespace coart
