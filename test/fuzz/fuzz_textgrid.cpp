// libFuzzer harness: parse_textgrid on arbitrary bytes (UTF-8 or UTF-16, long or short form)
// must return phones or throw coart::Error; never crash, hang or allocate without bound.
#include <coart/io/textgrid.hpp>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    coart::TextGridOptions options;
    options.alignment.unknown = coart::UnknownLabelPolicy::map_to(0);
    const auto seq = coart::parse_textgrid(std::string(reinterpret_cast<const char*>(data), size),
                                           "fuzz.TextGrid", options);
    (void)seq.size();
  } catch (const coart::Error&) {
  }
  return 0;
}
