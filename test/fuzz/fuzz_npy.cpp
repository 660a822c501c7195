// libFuzzer harness: parse_npy and parse_npy_motion on arbitrary bytes must return an array (a
// track) or throw coart::Error; never crash, hang or allocate without bound (a shape with a
// zero and a huge dimension). Run by .ci/run for a bounded time.
#include <coart/io/npy.hpp>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)coart::parse_npy(bytes, "fuzz.npy").size();
    (void)coart::parse_npy_motion(bytes, "fuzz.npy").frames();
  } catch (const coart::Error&) {
  }
  return 0;
}
