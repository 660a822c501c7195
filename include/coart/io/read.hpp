#pragma once
/// \file read.hpp
/// read_motion(path) and read_alignment(path): pick the reader by extension, then by content.
/// Alignments: TextGrid, label files (seconds, HTK, ESPS), Festival segments, JSON.
///
/// | kind      | format                               | extensions            |
/// |-----------|--------------------------------------|-----------------------|
/// | motion    | BEAT JSON                            | .json                 |
/// | motion    | blendshape CSV, Live Link Face CSV   | .csv                  |
/// | motion    | face landmarks CSV (OpenFace, plain) | .csv                  |
/// | motion    | TRC markers                          | .trc                  |
/// | motion    | C3D markers                          | .c3d                  |
/// | motion    | MOCHA EST (ASCII, binary), .ema      | .ema .est             |
/// | motion    | NumPy array (frames x channels)      | .npy                  |
/// | alignment | Praat TextGrid (long, short; UTF-16) | .TextGrid             |
/// | alignment | label files: seconds, HTK, ESPS      | .lab .txt .phn .rec   |
/// | alignment | Festival segments                    | .seg .segs            |
///
/// `.npz` (NumPy zip archives, BEAT2 FLAME takes) needs libzip: read_motion refuses them and
/// points to read_npz_motion in coart/io/npz.hpp, which reads `.npz` and `.npy` alike.

#include <coart/core/precompiled.hpp>
#include <coart/core/text.hpp>
#include <coart/io/beat_json.hpp>
#include <coart/io/blendshape_csv.hpp>
#include <coart/io/c3d.hpp>
#include <coart/io/est.hpp>
#include <coart/io/label_file.hpp>
#include <coart/io/landmarks_csv.hpp>
#include <coart/io/npy.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/io/trc.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

namespace coart {

enum class FileKind { motion, alignment, unknown };

/// What a file holds, judged by its extension and first bytes.
inline FileKind file_kind(const std::string& path) {
  const auto ext = detail::extension_of(path);
  for (const char* e : {"json", "csv", "trc", "c3d", "ema", "est", "npy", "npz"})
    if (detail::equals_ci(ext, e)) return FileKind::motion;
  for (const char* e : {"textgrid", "lab", "txt", "phn", "rec", "seg", "segs"})
    if (detail::equals_ci(ext, e)) return FileKind::alignment;
  return FileKind::unknown;
}

namespace detail {
/// The first bytes of `path` (up to 16), for a signature; empty for anything but a regular file
/// and when it cannot be read (the reader that follows says why), so a pipe or a FIFO is never
/// opened twice or waited on.
inline std::string file_head(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return {};
  std::ifstream in(path, std::ios::binary);
  char buf[16];
  in.read(buf, sizeof buf);
  return std::string(buf, static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
}
}  // namespace detail

COART_FUNCTION MotionTrack read_motion(const std::string& path);

/// The phones of a JSON alignment as io/write_alignment.hpp writes it (`coart align -o .json`):
/// `{"phones": [{"start": S, "end": E, "label": L}, ...], ...}`.
COART_FUNCTION PhoneSequence parse_alignment_json(std::string_view data, const std::string& path,
                                                  const AlignmentOptions& options = {});

COART_FUNCTION PhoneSequence read_alignment(const std::string& path,
                                            const AlignmentOptions& options = {});

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/read.cpp>
#endif
