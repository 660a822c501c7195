// coart rig import: an OBJ blendshape set -> a compact glTF 2.0 rig (.glb).
#include "tool.hpp"

#include <CLI/CLI.hpp>

#include <coart/core/text.hpp>
#include <coart/io/obj_blendshapes.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace coart::tool {

Action add_rig(CLI::App& app) {
  auto* rig = app.add_subcommand("rig", "Face rigs: import an OBJ blendshape set as glTF");
  rig->require_subcommand(1);
  auto* cmd = rig->add_subcommand(
      "import",
      "Neutral OBJ + shape OBJs (same topology) -> .glb with one morph target per shape, one "
      "primitive per material of the neutral (its usemtl groups: the MTL's colours, else a look by "
      "name: skin, eyes with an iris, teeth, gums; eye covers and lash cards left out)");
  auto neutral = std::make_shared<std::string>();
  auto shapes = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto crop = std::make_shared<float>(0.0f);
  cmd->add_option("--neutral", *neutral, "The neutral mesh (.obj)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--shapes", *shapes,
                  "Shape meshes (.obj); the file name is the shape's name, mapped to ARKit "
                  "spelling (mouthSmile_L -> mouthSmileLeft)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--crop", *crop,
                  "Keep only the parts of the mesh (its connected pieces: a face, a tooth) in "
                  "which some shape moves a vertex by more than this, whole, and the parts no "
                  "shape moves that lie inside them (teeth, eyes); store smaller offsets as zero "
                  "(mesh units; 0 = keep the whole mesh)")
      ->check(finite_non_negative())
      ->capture_default_str();
  cmd->add_option("-o,--output", *out, "The .glb to write")->required();
  return [=]() {
    if (!cmd->parsed()) return -1;
    if (std::filesystem::path(*out).extension() != ".glb")
      throw OptionError("-o " + *out + ": the rig is written as .glb");
    std::vector<std::string> inputs = *shapes;
    inputs.push_back(*neutral);
    check_outputs_distinct(inputs, {*out});
    std::vector<std::string> paths;
    for (std::size_t i = 0; i < shapes->size(); ++i) {
      progress("reading shape " + std::to_string(i + 1) + "/" + std::to_string(shapes->size()));
      paths.push_back((*shapes)[i]);
    }
    const BlendshapeSet set = read_obj_blendshapes(*neutral, paths);
    progress_done();
    Rig r = rig_from_blendshapes(set);
    const auto before = set.neutral.positions.rows();
    std::string left_out;  // the eye covers rig_from_blendshapes left out
    for (const auto& m : set.neutral.materials)
      if (material_surface(m.name) == Surface::eye_cover)
        left_out += (left_out.empty() ? "" : ", ") + m.name;
    if (*crop > 0 && crop_to_moving(r, *crop) == 0)
      throw OptionError("--crop " + format_number(*crop) + ": no shape moves a vertex of " +
                        *neutral + " by more than that");
    const std::string bytes = rig_to_glb(r, nullptr, *crop);
    write_file_atomically(*out, bytes);
    std::printf(
        "wrote %s: %zu bytes, %lld of %lld vertices, %lld triangles, %zu morph targets, %zu "
        "materials%s\n",
        out->c_str(), bytes.size(), static_cast<long long>(r.neutral.rows()),
        static_cast<long long>(before), static_cast<long long>(r.triangles.rows()), r.shapes.size(),
        std::max<std::size_t>(r.materials.size(), 1),
        left_out.empty() ? "" : ("; left out the eye covers " + left_out).c_str());
    return 0;
  };
}

}  // namespace coart::tool
