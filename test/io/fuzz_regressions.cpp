// Every input a fuzzer ever crashed on is kept in test/fuzz/crashes/<reader>-<name> and replayed
// here: each must now parse or throw coart::Error, nothing else.
#include <coart/io/beat_json.hpp>
#include <coart/io/c3d.hpp>
#include <coart/io/est.hpp>
#include <coart/io/gltf.hpp>
#include <coart/io/npy.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/model/model_file.hpp>

#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>

namespace {
std::string with_valid_checksum(std::string bytes) {
  if (bytes.size() >= 14) bytes[12] = 3, bytes[13] = 3;
  if (bytes.size() >= 20) {
    const std::uint32_t crc =
        coart::detail::crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  }
  return bytes;
}
}  // namespace

TEST_CASE("fuzzer crash inputs stay fixed") {
  const auto dir = std::filesystem::path(COART_TEST_DATA) / ".." / "fuzz" / "crashes";
  REQUIRE(std::filesystem::is_directory(dir));
  int replayed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.front() == '.') continue;
    const std::string bytes = coart::detail::read_file(entry.path().string());
    CAPTURE(name);
    try {
      if (name.rfind("c3d-", 0) == 0)
        coart::parse_c3d(bytes, name);
      else if (name.rfind("est-", 0) == 0)
        coart::parse_est(bytes, name);
      else if (name.rfind("textgrid-", 0) == 0)
        coart::parse_textgrid(bytes, name);
      else if (name.rfind("beat_json-", 0) == 0)
        coart::parse_beat_json(bytes, name);
      else if (name.rfind("model-", 0) == 0)  // as fuzz_model.cpp: checksum made valid
        coart::model_from_bytes<coart::TriphoneModel>(with_valid_checksum(bytes), name);
      else if (name.rfind("npy-", 0) == 0)
        coart::parse_npy_motion(bytes, name);
      else if (name.rfind("gltf-", 0) == 0) {  // as fuzz_gltf.cpp
        coart::WeightAnimation a;
        a.times = {0.0f, 0.5f};
        a.names = {"jawOpen", "mouthClose", "viseme_aa"};
        a.weights = Eigen::MatrixXf::Constant(2, 3, 0.5f);
        a.secondary_from = 2;
        coart::animate_rig(bytes, name, a);
      } else
        FAIL(
            "crash file without a reader prefix (c3d-, est-, textgrid-, beat_json-, model-, "
            "npy-, gltf-)");
    } catch (const coart::Error&) {
    }
    ++replayed;
  }
  MESSAGE("replayed " << replayed << " fuzzer crash inputs");
}
