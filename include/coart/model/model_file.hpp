#pragma once
/// \file model_file.hpp
/// The model file: a compact, versioned, checksummed binary form of a Model (its JSON export is
/// io/model_json.hpp).
///
/// Layout (version 7, little-endian; see docs/model-file.md; version 1 ends before the
/// Cohen-Massaro f64s, version 2 before the solved key shapes, version 3 before the blends,
/// version 4 has no gains and ranges):
///
///     "COARTMDL"  u32 version  u8 degree  u8 max_order  u16 flags(0)
///     f64 shrink  f64 lag  u16 pca_dims  f64 pca_covered  u32 training_frames  u32 training_phones
///     phones:  u16 P, P x (u8 length, bytes)          classes: u8 V, V x (u8 length, bytes), P x
///     u8 class for n = 2..max_order:
///       pooled entry;  u32 E, E x (n x u16 phone, entry);  u32 C, C x (n x u8 class, entry)
///       entry = f32 error, u16 count, u16 points (both saturating), n x (degree + 1) x f32
///       coefficients
///     u8 has_key_shapes; if 1: u16 C, C x (u8 length, bytes) channel names, u16 K,
///       C x f32 PCA mean, C x K x f32 basis (column-major), P x u32 sample counts, P x C x f32
///       means
///     f64 Cohen-Massaro theta, f64 exponent c (the baseline fitted on the same training data)
///     u8 has_solved (0 without key shapes); if 1: f64 ridge, P x C x f32 solved key shapes
///     version 4: f64 blend ridge, u8 B blends: str8 name, u8 linear, dominance (alpha, theta, c,
///       timing, undershoot: each u8 n, n x f64; f64 window, f64 reference duration),
///       u8 has_keys; if 1: P x C x f32 key shapes; version 5, with keys: u8 has_gain; if 1:
///       C x f32 gain, f64 articulation
///     version 5: u8 has_range (0 without key shapes); if 1: C x f32 lo, C x f32 hi
///     version 6: u8 centre (0 not normalized or no key shapes, 2 mean, 3 rest); if not 0:
///       C x f64 offset, C x f64 scale (the training recordings' frame, core/recording_frame.hpp)
///     version 7: u8 has_context (0 without key shapes); if 1: f64 lambda, u32 T contexts, each
///       3 x u16 (left, phone, right; 0xFFFF = any), u32 count, C x f32 offset
///       (model/context_keys.hpp)
///     u32 CRC-32 (IEEE) of every byte before it
///
/// Loading checks the magic, the version, every count against the bytes left, and the checksum,
/// so another version, a truncated file or a flipped byte gives a clear coart::ParseError; then
/// every field (finite numbers in range, unique names, consistent counts), naming the field.

#include <coart/core/precompiled.hpp>
#include <coart/model/model.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace coart {

inline constexpr std::uint32_t model_file_version = 7;
inline constexpr std::uint32_t model_file_oldest_version = 1;
inline constexpr char model_file_magic[9] = "COARTMDL";

namespace detail {
inline std::uint32_t crc32(std::string_view bytes) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) c = table[(c ^ b) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}
}  // namespace detail

/// The first fields of a model file: enough to pick the Model type to load it into.
struct ModelFileHeader {
  std::uint32_t version = 0;
  int degree = 0, max_order = 0;
};

/// The header of a model file (magic, version, degree, max order), checked: a ParseError naming
/// `source` when the bytes are not a model file this coart reads.
COART_FUNCTION ModelFileHeader peek_model_file(std::string_view bytes, const std::string& source);

/// The model file's bytes of `m` (Error on a big-endian host; DimensionError when the key
/// shapes, blends or ranges it carries do not match its phones and channels).
template <class M>
std::string model_to_bytes(const M& m);

/// The model in `bytes`, every count, the checksum and every field checked (ParseError naming
/// `source` and the field or byte); a file of another degree or max order than M's is refused.
template <class M>
M model_from_bytes(std::string_view bytes, const std::string& source);

namespace detail {
/// The bytes of the file at `path` (an Error naming it when it cannot be read).
COART_FUNCTION std::string read_model_file(const std::string& path);
/// `bytes` to `path`, atomically (core/output_set.hpp).
COART_FUNCTION void write_model_file(const std::string& path, std::string_view bytes);
}  // namespace detail

/// Writes model_to_bytes(m) to `path` atomically (a reader never sees half a file).
template <class M>
void save_model(const std::string& path, const M& m) {
  detail::write_model_file(path, model_to_bytes(m));
}

/// model_from_bytes of the file at `path` (ParseError naming it).
template <class M>
M load_model(const std::string& path) {
  return model_from_bytes<M>(detail::read_model_file(path), path);
}

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/model/model_file.cpp>
#endif
