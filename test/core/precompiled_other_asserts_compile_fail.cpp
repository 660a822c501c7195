// Must not link: a program on coart::precompiled built without COART_ENABLE_ASSERTS (the library
// has them on), whose inline functions would differ from the library's (core/error.hpp).
#include <coart/io/textgrid.hpp>

int main() {
  const auto p = coart::parse_textgrid("", "empty.TextGrid");
  return static_cast<int>(p.phones.size());
}
