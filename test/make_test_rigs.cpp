// Writes the small rigs of the rig targeting tool test (test/tool/check_rig.cmake) into DIR:
// arkit-two-mesh.glb (a head and teeth with ARKit targets as rigs spell them, and an animation
// "blink" of its own), oculus-visemes.glb (Ready Player Me's viseme targets), unnamed.glb (the
// same two meshes with no extras.targetNames) and blender.glb (those as a Blender export names
// them: objects Head and "Lower Teeth.001" showing meshes Sphere.001 and Cube.002). With a MODEL
// (degree 3, order 3, as the bundled one) also DIR/renamed-phones.coart: that model with one phone
// renamed and a valid checksum, which the tool must refuse (test/tool/check_hostile.cmake). With
// --hostile: DIR/deep-json.glb (a valid rig whose JSON nests 100,000 arrays deep in an extras),
// DIR/empty-wide.npy and DIR/empty-long.npy (shapes (0, 10^12) and (10^12, 0), no data),
// DIR/one-moving.csv (motion of one moving channel, 50 s at 60 fps), DIR/bad-phones.glb (an
// animated rig whose animation.extras.phones holds a number for a phone) and DIR/bad-accessor.glb
// (a rig whose first accessor names bufferView 99), for test/tool/check_hostile_bounds.cmake.
#include "test_rigs.hpp"

#include <coart/io/write.hpp>
#include <coart/model/model.hpp>
#include <coart/model/model_file.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>

namespace {
/// A .glb of `json` and `bin` (each padded to 4 bytes).
std::string glb_of(std::string json, std::string_view bin) {
  while (json.size() % 4) json.push_back(' ');
  std::string out("glTF", 4);
  auto u32 = [&](std::uint32_t x) { out.append(reinterpret_cast<const char*>(&x), 4); };
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(json.size()));
  out.append("JSON", 4);
  out += json;
  u32(static_cast<std::uint32_t>(bin.size()));
  out.append("BIN\0", 4);
  out.append(bin);
  return out;
}

/// A version 1.0 .npy header of `descr` and `shape` with no data.
std::string empty_npy(const std::string& shape) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': " + shape + ", }";
  while ((10 + header.size() + 1) % 64) header.push_back(' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>(header.size() >> 8));
  return out + header;
}

void write_hostile(const std::string& dir) {
  const std::string rig = coart::test::make_rig(coart::test::arkit_two_meshes());
  std::uint32_t json_len = 0;
  std::memcpy(&json_len, rig.data() + 12, 4);
  std::string json = rig.substr(20, json_len);
  const std::string_view bin = std::string_view(rig).substr(20 + json_len + 8);
  const std::size_t depth = 100000;
  json.insert(1,
              "\"extras\":{\"deep\":" + std::string(depth, '[') + std::string(depth, ']') + "},");
  coart::write_file_atomically(dir + "/deep-json.glb", glb_of(json, bin));
  coart::write_file_atomically(dir + "/empty-wide.npy", empty_npy("(0, 1000000000000)"));
  coart::write_file_atomically(dir + "/empty-long.npy", empty_npy("(1000000000000, 0)"));
  // one moving channel, a sine unrelated to the phones: the dominance fit runs to its range's end
  std::string csv = "time,jawOpen,mouthClose\n";
  for (int i = 0; i < 3000; ++i) {
    char row[64];
    std::snprintf(row, sizeof row, "%.5f,%.4f,0.5\n", i / 60.0, 0.5 + 0.5 * std::sin(i / 60.0 * 7));
    csv += row;
  }
  coart::write_file_atomically(dir + "/one-moving.csv", csv);
  // an animated rig whose phones (animation.extras.phones) are not [start, end, label]
  coart::WeightAnimation a;
  a.names = {"jawOpen"};
  a.times = {0, 1};
  a.weights = Eigen::MatrixXf::Zero(2, 1);
  a.phones = {{0, 0.5, "sil"}, {0.5, 1, "AA"}};
  coart::Glb g = coart::parse_glb(coart::add_weight_animation(rig, "rig.glb", a), "rig.glb");
  g.doc["animations"].back()["extras"]["phones"][1] = 5;
  coart::write_file_atomically(dir + "/bad-phones.glb", glb_of(g.doc.dump(), g.bin));
  // a rig with an accessor in a bufferView it does not have (the glTF validator's error)
  coart::Glb bad = coart::parse_glb(rig, "rig.glb");
  bad.doc["accessors"][0]["bufferView"] = 99;
  coart::write_file_atomically(dir + "/bad-accessor.glb", glb_of(bad.doc.dump(), bad.bin));
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: make_test_rigs DIR [MODEL|--hostile]\n");
    return 2;
  }
  try {
    const std::string dir = argv[1];
    if (argc == 3 && std::string_view(argv[2]) == "--hostile") {
      write_hostile(dir);
      return 0;
    }
    if (argc == 3) {
      using M = coart::Model<coart::Degree<3>, coart::MaxOrder<3>>;
      auto m = coart::model_from_bytes<M>(coart::detail::read_file(argv[2]), argv[2]);
      m.info.phones[12] = "XX";  // a legal name, in the wrong place
      coart::write_file_atomically(dir + "/renamed-phones.coart", coart::model_to_bytes(m));
      return 0;
    }
    auto meshes = coart::test::arkit_two_meshes();
    coart::write_file_atomically(dir + "/arkit-two-mesh.glb", coart::test::make_rig(meshes, true));
    coart::write_file_atomically(dir + "/oculus-visemes.glb",
                                 coart::test::make_rig(coart::test::oculus_viseme_mesh()));
    for (auto& m : meshes) m.named = false;
    coart::write_file_atomically(dir + "/unnamed.glb", coart::test::make_rig(meshes));
    coart::write_file_atomically(dir + "/blender.glb",
                                 coart::test::make_rig(coart::test::blender_two_objects()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
