// libFuzzer harness: a .glb rig animated as `synth --rig` does (parse_glb, the targeting plan, the
// animation added and the JSON written back) on arbitrary bytes must return a .glb or throw
// coart::Error; never crash (a JSON nested past any stack), hang or allocate without bound. Run by
// .ci/run for a bounded time.
#include <coart/io/gltf.hpp>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const coart::WeightAnimation a = [] {
    coart::WeightAnimation w;
    w.times = {0.0f, 0.5f};
    w.names = {"jawOpen", "mouthClose", "viseme_aa"};
    w.weights = Eigen::MatrixXf::Constant(2, 3, 0.5f);
    w.secondary_from = 2;
    w.phones = {{0, 0.5, "AA"}};
    return w;
  }();
  try {
    const auto r = coart::animate_rig(std::string_view(reinterpret_cast<const char*>(data), size),
                                      "fuzz.glb", a);
    (void)r.glb.size();
  } catch (const coart::Error&) {
  }
  return 0;
}
