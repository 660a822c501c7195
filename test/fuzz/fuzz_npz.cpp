// libFuzzer harness: an .npz (zip of .npy entries, through libzip) as motion on arbitrary bytes
// must return a track or throw coart::Error; never crash, hang or inflate without bound. Run by
// .ci/run for a bounded time.
#include <coart/io/npz.hpp>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto z =
        coart::parse_npz(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.npz");
    (void)coart::npz_motion(z).frames();
  } catch (const coart::Error&) {
  }
  return 0;
}
