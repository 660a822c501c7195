// libFuzzer harness: model_from_bytes on arbitrary bytes must return a model or throw
// coart::Error. The harness writes a valid checksum over the mutated bytes (and sets degree 3,
// order 3, the type it loads into), so mutations reach the field parser and its validation
// instead of stopping at the checksum. Run by .ci/run for a bounded time.
#include <coart/model/model_file.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 14) bytes[12] = 3, bytes[13] = 3;
  if (bytes.size() >= 20) {
    const std::uint32_t crc = coart::detail::crc32(std::string_view(bytes).substr(0, size - 4));
    std::memcpy(bytes.data() + size - 4, &crc, 4);
  }
  try {
    const auto m = coart::model_from_bytes<coart::TriphoneModel>(bytes, "fuzz.coart");
    (void)coart::model_to_bytes(m);
  } catch (const coart::Error&) {
  }
  return 0;
}
