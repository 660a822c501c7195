// libFuzzer harness: parse_beat_json on arbitrary bytes must return a track or throw
// coart::Error; never crash, hang or allocate without bound. Run by .ci/run for a bounded time.
#include <coart/io/beat_json.hpp>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto t = coart::parse_beat_json(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    (void)t.values.sum();  // every value is read
  } catch (const coart::Error&) {
  }
  return 0;
}
