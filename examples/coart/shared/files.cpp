// Files the tool's commands share: motion files (with .npz through libzip), the bundled
// default assets, model files read once, and private scratch folders.
#include "tool.hpp"

#include <coart/core/text.hpp>
#include <coart/io/head_rotations.hpp>
#include <coart/io/read.hpp>
#include <coart/io/write.hpp>
#include <coart/prep/landmark_normalize.hpp>
#ifdef COART_HAVE_NPZ
#include <coart/io/npz.hpp>
#endif

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <stdlib.h>

namespace coart::tool {

volatile std::sig_atomic_t child_process = 0;

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string default_asset(const std::string& name) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("COART_DATA_DIR"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path().parent_path() / "share" / "coart");  // installed: bin/..
    // run from its build tree: the source tree's assets
    if (fs::equivalent(exe.parent_path(), fs::path(COART_BUILD_BIN_DIR), ec))
      dirs.emplace_back(COART_ASSET_DIR);
  }
  std::string looked;
  for (const auto& d : dirs) {
    if (fs::exists(d / name, ec)) return (d / name).string();
    looked += (looked.empty() ? "" : ", ") + d.string();
  }
  throw OptionError("no default " + name + " (looked in " + (looked.empty() ? "nothing" : looked) +
                    "): give the file, or set COART_DATA_DIR to the folder that holds it");
}

void ModelJob::load_model(const std::string& path) {
  model_path = path.empty() ? default_asset("default.coart") : path;
  model_bytes = read_file(model_path);
  const auto h = peek_model_file(model_bytes, model_path);
  degree = h.degree;
  max_order = h.max_order;
}

MotionTrack read_motion_file(const std::string& path, bool raw_landmarks,
                             LandmarkNormalizeResult* head) {
  const auto ext = extension_of(path);
#ifdef COART_HAVE_NPZ
  if (equals_ci(ext, "npz") || equals_ci(ext, "npy")) return read_npz_motion(path);
#endif
  MotionTrack t = read_motion(path);
  if (raw_landmarks || !is_landmark_track(t)) return t;
  LandmarkNormalizeResult r = normalize_landmarks(t);
  t = std::move(r.track);
  if (head) *head = std::move(r);
  return t;
}

MotionTrack read_head_motion(const std::string& path) {
#ifdef COART_HAVE_NPZ
  if (equals_ci(extension_of(path), "npz")) {
    const NpzArchive z = read_npz(path);
    const NpyArray* poses = z.find("poses");
    if (!poses)
      throw ParseError(Location{path}, "no SMPL-X 'poses' array, so no head rotations (found " +
                                           z.describe() + ")");
    double fps = 30;
    if (const NpyArray* r = z.find("mocap_frame_rate");
        r && !r->is_string() && r->size() == 1 && std::isfinite(r->values[0]) && r->values[0] > 0)
      fps = r->values[0];
    return smplx_head_rotations(*poses, fps, path + "/poses.npy");
  }
#endif
  return read_motion_file(path, true);
}

ScratchFolder::ScratchFolder(std::vector<std::string> files) {
  std::string path = (std::filesystem::temp_directory_path() / "coart-XXXXXX").string();
  if (!::mkdtemp(path.data()))
    throw IoError(Location{path},
                  std::string("cannot make a temporary folder: ") + std::strerror(errno));
  dir_ = path;
  slots_.push_back(register_output_temporary(dir_));
  for (const auto& f : files) slots_.push_back(register_output_temporary(*this / f));
}

ScratchFolder::~ScratchFolder() {
  for (int s : slots_) release_output_temporary(s);
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

}  // namespace coart::tool
