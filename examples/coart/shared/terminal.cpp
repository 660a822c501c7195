// Text for the terminal and for HTML, and progress on stderr.
#include "tool.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>
#include <string_view>

namespace coart::tool {

std::string terminal_text(std::string_view s) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string o;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 32 && c != '\n' && c != '\t') || u == 127) {
      o += "\\x";
      o += hex[u >> 4];
      o += hex[u & 15];
    } else {
      o += c;
    }
  }
  return o;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

namespace {
bool stderr_is_terminal() {
  static const bool tty = isatty(2) != 0;
  return tty;
}
}  // namespace

void progress(const std::string& message) {
  if (stderr_is_terminal()) std::fprintf(stderr, "\r\033[Kcoart: %s", message.c_str());
}
void progress_done() {
  if (stderr_is_terminal()) std::fprintf(stderr, "\r\033[K");
}

}  // namespace coart::tool
