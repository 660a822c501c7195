#pragma once
/// \file version.hpp
/// The coart version: the only place it is written. CMake parses these three lines.

#define COART_VERSION_MAJOR 0
#define COART_VERSION_MINOR 1
#define COART_VERSION_PATCH 0

#define COART_DETAIL_STR2(x) #x
#define COART_DETAIL_STR(x) COART_DETAIL_STR2(x)
/// "MAJOR.MINOR.PATCH"
#define COART_VERSION_STRING            \
  COART_DETAIL_STR(COART_VERSION_MAJOR) \
  "." COART_DETAIL_STR(COART_VERSION_MINOR) "." COART_DETAIL_STR(COART_VERSION_PATCH)

namespace coart {
/// The library version as one number: major * 10000 + minor * 100 + patch.
inline constexpr int version =
    COART_VERSION_MAJOR * 10000 + COART_VERSION_MINOR * 100 + COART_VERSION_PATCH;
inline constexpr const char* version_string = COART_VERSION_STRING;
}  // namespace coart
