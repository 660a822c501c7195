// Test helper: the table-driven malformed-input checks. Each case must throw a coart::Error whose
// message starts with "coart: <source>" and contains a fragment that names the place.
#pragma once

#include <coart/core/error.hpp>

#include <doctest/doctest.h>

#include <functional>
#include <string>
#include <vector>

namespace coart_test {

struct Malformed {
  const char* what;    // the defect
  std::string input;   // the bytes
  const char* expect;  // a fragment of the message (a line ":12:" or "byte", and the cause)
};

template <class Parse>
void check_malformed(const std::vector<Malformed>& cases, const std::string& source, Parse parse) {
  for (const auto& c : cases) {
    CAPTURE(c.what);
    std::string message = "no error";
    try {
      parse(c.input, source);
    } catch (const coart::Error& e) {
      message = e.what();
    }
    CAPTURE(message);
    CHECK(message.rfind("coart: " + source, 0) == 0);
    CHECK(message.find(c.expect) != std::string::npos);
  }
}

inline std::string data_path(const std::string& rel) {
  return std::string(COART_TEST_DATA) + "/" + rel;
}

}  // namespace coart_test
