// The doctest runner shared by every unit-test file (test/<path>.cpp mirrors
// include/coart/<path>.hpp).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
