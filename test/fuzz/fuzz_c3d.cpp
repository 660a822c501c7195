// libFuzzer harness: parse_c3d on arbitrary bytes must return a track or throw coart::Error;
// never crash, hang or allocate without bound. Run by .ci/run for a bounded time.
#include <coart/io/c3d.hpp>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto t =
        coart::parse_c3d(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.c3d");
    (void)t.frames();
  } catch (const coart::Error&) {
  }
  return 0;
}
