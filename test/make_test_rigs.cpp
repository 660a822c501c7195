// Writes the small rigs of the rig targeting tool test (test/tool/check_rig.cmake) into DIR:
// arkit-two-mesh.glb (a head and teeth with ARKit targets as rigs spell them, and an animation
// "blink" of its own), oculus-visemes.glb (Ready Player Me's viseme targets) and unnamed.glb (the
// same two meshes with no extras.targetNames).
#include "test_rigs.hpp"

#include <coart/io/write.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_test_rigs DIR\n");
    return 2;
  }
  try {
    const std::string dir = argv[1];
    auto meshes = coart::test::arkit_two_meshes();
    coart::write_file_atomically(dir + "/arkit-two-mesh.glb", coart::test::make_rig(meshes, true));
    coart::write_file_atomically(dir + "/oculus-visemes.glb",
                                 coart::test::make_rig(coart::test::oculus_viseme_mesh()));
    for (auto& m : meshes) m.named = false;
    coart::write_file_atomically(dir + "/unnamed.glb", coart::test::make_rig(meshes));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
