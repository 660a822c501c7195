#pragma once
/// \file npz.hpp
/// NumPy `.npz` archives (a zip of `.npy` entries, as np.savez and np.savez_compressed write
/// them, stored or deflated) and BEAT2 FLAME takes -> MotionTrack. The zip is read with libzip;
/// each entry is parsed by coart/io/npy.hpp.
///
/// This header needs libzip: link it (Debian: libzip-dev; pkg-config: libzip; in coart's own
/// build the `coart_npz` target) in the target that includes it. The rest of coart does not, and
/// coart/coart.hpp does not include this header.
///
/// BEAT2 (`smplxflame_30`) face takes hold `expressions` (frames, 100) FLAME expression
/// coefficients, `poses` (frames, 165) SMPL-X axis-angle (55 joints x 3; the jaw is joint 22,
/// `poses[:, 66:69]`, x = opening), `trans`, `betas`, `model`, `gender` and `mocap_frame_rate`.
/// As motion: channels `expr00` .. `expr99`, then `jaw.x`, `jaw.y`, `jaw.z`; the frame rate from
/// `mocap_frame_rate` (else NpzMotionOptions::fps); times k / fps from 0. An archive with neither
/// `expressions` nor `poses` but exactly one 2-D array gives that array as channels `c00`, ...
/// A plain `.npy` (frames, channels) is accepted by read_npz_motion too (see npy.hpp).
///
/// Bounded: an entry whose declared size exceeds what its compressed bytes can inflate to is
/// refused before allocating, and so are entries that together inflate to more than
/// npz_max_inflated(): 100 times the archive plus 1 MiB, and 1 GiB at most, unless the
/// environment variable COART_NPZ_MAX_BYTES sets another limit (in bytes). Two entries of one
/// name are refused.
///
/// Example:
///     auto m = coart::read_npz_motion("2_scott_0_1_1_head.npz");  // 1200 frames x 103, 30 fps
///     auto a = coart::read_npz("take.npz");  // a.find("poses")->shape == {1200, 165}

#include <coart/io/npy.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <zip.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace coart {

/// The arrays of an `.npz`, in archive order, named without `.npy`.
struct NpzArchive {
  std::vector<std::pair<std::string, NpyArray>> arrays;
  std::string source;

  /// The array of that name, or nullptr.
  const NpyArray* find(std::string_view name) const {
    for (const auto& [n, a] : arrays)
      if (n == name) return &a;
    return nullptr;
  }
  /// "expressions (1200, 100) <f8, poses (1200, 165) <f4, ..."
  std::string describe() const {
    std::string s;
    for (const auto& [n, a] : arrays) s += (s.empty() ? "" : ", ") + n + " " + a.describe();
    return s;
  }
};

/// The most parse_npz() inflates from an archive of `archive_bytes`: COART_NPZ_MAX_BYTES when
/// the environment sets it (a whole number of bytes), else min(100 x archive + 1 MiB, 1 GiB).
inline std::uint64_t npz_max_inflated(std::uint64_t archive_bytes) {
  if (const char* e = std::getenv("COART_NPZ_MAX_BYTES"); e && *e) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(e, &end, 10);
    if (*end == '\0') return v;
  }
  return std::min<std::uint64_t>(archive_bytes * 100 + (1u << 20), std::uint64_t(1) << 30);
}

namespace detail {
struct ZipDiscard {
  void operator()(zip_t* z) const { zip_discard(z); }
};
struct ZipFileClose {
  void operator()(zip_file_t* f) const { zip_fclose(f); }
};
inline std::string zip_message(int code) {
  zip_error_t e;
  zip_error_init_with_code(&e, code);
  std::string s = zip_error_strerror(&e);
  zip_error_fini(&e);
  return s;
}
}  // namespace detail

/// Parse a whole `.npz` (zip bytes). `source` names it in errors; an entry's errors name
/// `<source>/<entry>.npy` and the byte offset inside the entry.
inline NpzArchive parse_npz(std::string_view data, const std::string& source) {
  if (data.size() < 4 || data.substr(0, 2) != "PK")
    throw ParseError(Location::at_byte(source, 0),
                     "not an .npz (a zip archive starts with 'PK', found " +
                         detail::quoted(data.substr(0, 4)) + ")");
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(data.data(), data.size(), 0, &err);
  if (!src) {
    const std::string m = zip_error_strerror(&err);
    zip_error_fini(&err);
    throw ParseError(Location{source}, "zip: " + m);
  }
  std::unique_ptr<zip_t, detail::ZipDiscard> z(zip_open_from_source(src, ZIP_RDONLY, &err));
  if (!z) {
    zip_source_free(src);
    const std::string m = zip_error_strerror(&err);
    zip_error_fini(&err);
    throw ParseError(Location{source}, "not a readable zip archive: " + m);
  }
  zip_error_fini(&err);

  NpzArchive out;
  out.source = source;
  const zip_int64_t entries = zip_get_num_entries(z.get(), 0);
  const std::uint64_t limit = npz_max_inflated(data.size());
  std::uint64_t inflated = 0;
  for (zip_int64_t i = 0; i < entries; ++i) {
    const auto index = static_cast<zip_uint64_t>(i);
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(z.get(), index, 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME) ||
        !(st.valid & ZIP_STAT_SIZE) || !(st.valid & ZIP_STAT_COMP_SIZE))
      throw ParseError(Location{source}, "zip entry " + std::to_string(i) + ": cannot stat it");
    std::string name = st.name;
    if (name.size() < 4 || name.compare(name.size() - 4, 4, ".npy") != 0) continue;
    const std::string where = source + "/" + name;
    // deflate inflates at most 1032:1; stored entries are their own size
    const bool stored = (st.valid & ZIP_STAT_COMP_METHOD) && st.comp_method == ZIP_CM_STORE;
    const zip_uint64_t bound = stored ? st.comp_size : st.comp_size * 1032 + 1024;
    if (st.size > bound || st.size > data.size() * 1032 + 1024)
      throw ParseError(Location{where}, "declared size " + std::to_string(st.size) +
                                            " bytes exceeds what the archive can hold (" +
                                            std::to_string(st.comp_size) + " bytes compressed)");
    inflated += st.size;
    if (inflated > limit)
      throw ParseError(Location{where}, "the archive inflates to more than " +
                                            std::to_string(limit) + " bytes, the limit for a " +
                                            std::to_string(data.size()) +
                                            "-byte .npz (set COART_NPZ_MAX_BYTES to raise it)");
    if (out.find(std::string_view(name).substr(0, name.size() - 4)))
      throw ParseError(Location{where}, "appears twice in the archive");
    std::unique_ptr<zip_file_t, detail::ZipFileClose> f(zip_fopen_index(z.get(), index, 0));
    if (!f)
      throw ParseError(Location{where},
                       std::string("cannot open the zip entry: ") + zip_strerror(z.get()));
    std::string bytes(static_cast<std::size_t>(st.size), '\0');
    std::size_t got = 0;
    while (got < bytes.size()) {
      const zip_int64_t r = zip_fread(f.get(), bytes.data() + got, bytes.size() - got);
      if (r < 0)
        throw ParseError(Location{where},
                         std::string("cannot read the zip entry: ") + zip_file_strerror(f.get()));
      if (r == 0) break;
      got += static_cast<std::size_t>(r);
    }
    char extra;
    if (got != bytes.size() || zip_fread(f.get(), &extra, 1) != 0)
      throw ParseError(Location{where}, "the zip entry's data does not match its declared size " +
                                            std::to_string(st.size));
    name.resize(name.size() - 4);
    out.arrays.emplace_back(name, parse_npy(bytes, where));
  }
  return out;
}

inline NpzArchive read_npz(const std::string& path) {
  return parse_npz(detail::read_file(path), path);
}

struct NpzMotionOptions {
  double fps = 30;  ///< for a `.npy`, and an `.npz` without `mocap_frame_rate`
};

/// The motion of an archive: BEAT2 FLAME (expressions + jaw), or its only 2-D array.
inline MotionTrack npz_motion(const NpzArchive& z, const NpzMotionOptions& o = {}) {
  const Location here{z.source};
  double fps = o.fps;
  if (const NpyArray* r = z.find("mocap_frame_rate")) {
    if (r->is_string() || r->size() != 1 || !std::isfinite(r->values[0]) || !(r->values[0] > 0))
      throw ParseError(Location{z.source + "/mocap_frame_rate.npy"},
                       "expected one positive number, found " + r->describe());
    fps = r->values[0];
  }
  const NpyArray* expr = z.find("expressions");
  const NpyArray* poses = z.find("poses");
  auto two_d = [&](const NpyArray* a, const char* name) {
    if (a && (a->is_string() || a->shape.size() != 2))
      throw ParseError(Location{z.source + "/" + name + ".npy"},
                       "expected a 2-D numeric array (frames, columns), found " + a->describe());
  };
  two_d(expr, "expressions");
  two_d(poses, "poses");
  if (!expr && !poses) {
    const NpyArray* only = nullptr;
    std::string only_name;
    for (const auto& [n, a] : z.arrays)
      if (!a.is_string() && a.shape.size() == 2) {
        if (only)
          throw ParseError(here, "no 'expressions' or 'poses' array and more than one 2-D array (" +
                                     z.describe() + "): which is the motion?");
        only = &a, only_name = n;
      }
    if (!only)
      throw ParseError(here,
                       "no motion: expected 'expressions' and 'poses' (BEAT2 FLAME) or one "
                       "2-D array, found " +
                           (z.arrays.empty() ? std::string("no .npy entries") : z.describe()));
    MotionTrack t = npy_motion(*only, fps, z.source);
    t.format = "NumPy .npz ('" + only_name + "', frames x channels)";
    return t;
  }
  if (poses && poses->shape[1] < 69)
    throw ParseError(
        Location{z.source + "/poses.npy"},
        "expected SMPL-X poses with the jaw at columns 66-68, found " + poses->describe());
  if (expr && poses && expr->shape[0] != poses->shape[0])
    throw ParseError(here, "'expressions' has " + std::to_string(expr->shape[0]) +
                               " frames, 'poses' " + std::to_string(poses->shape[0]));

  const std::size_t n = expr ? expr->shape[0] : poses->shape[0];
  const std::size_t ne = expr ? expr->shape[1] : 0, nc = ne + (poses ? 3 : 0);
  NpyArray all;
  all.shape = {n, nc};
  all.values.resize(n * nc);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < ne; ++j) all.values[i * nc + j] = expr->at(i, j);
    if (poses)
      for (std::size_t j = 0; j < 3; ++j) all.values[i * nc + ne + j] = poses->at(i, 66 + j);
  }
  MotionTrack t = npy_motion(all, fps, z.source);
  t.channels = detail::numbered_names("expr", ne);
  if (poses) t.channels.insert(t.channels.end(), {"jaw.x", "jaw.y", "jaw.z"});
  if (expr && poses) {  // radians beside unitless coefficients
    t.units.assign(ne, "");
    t.units.insert(t.units.end(), 3, "rad");
  }
  std::string model;
  if (const NpyArray* m = z.find("model"); m && m->is_string() && m->size() == 1)
    model = ", " + m->strings[0];
  t.format = std::string("BEAT2 FLAME .npz (") + (expr ? "expressions" : "") +
             (expr && poses ? " + " : "") + (poses ? "SMPL-X jaw" : "") + model + ")";
  return t;
}

/// `.npz` or `.npy` (by its first bytes) as motion.
inline MotionTrack read_npz_motion(const std::string& path, const NpzMotionOptions& o = {}) {
  const std::string data = detail::read_file(path);
  if (data.rfind("\x93NUMPY", 0) == 0) return parse_npy_motion(data, path, o.fps);
  return npz_motion(parse_npz(data, path), o);
}

}  // namespace coart
