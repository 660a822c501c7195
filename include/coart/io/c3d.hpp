#pragma once
/// \file c3d.hpp
/// C3D (biomechanics / motion-capture binary) -> MotionTrack of 3-D points, channels
/// `<label>.x`, `<label>.y`, `<label>.z` (labels from POINT:LABELS).
///
/// Handled: integer (scaled by POINT:SCALE) and float storage (negative scale), the Intel (84),
/// DEC (85) and MIPS (86, big-endian) processor formats, analog samples skipped, and a negative
/// residual word marking an invalid point (NaN). Every offset and count is checked against the
/// file size before use, and errors name the byte offset.
///
/// Layout (C3D.org, "The C3D File Format User Guide"): a 512-byte header block (parameter block
/// number, 0x50, point count, analog measurements per frame, first and last frame, max gap,
/// scale, data start block, analog samples per frame, frame rate), a parameter section (groups
/// and parameters, each `name length, id, name, offset to next, ...`), then the frames.
///
/// Example:
///     auto markers = coart::read_c3d("take.c3d");

#include <coart/core/motion_track.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace coart {

namespace detail {
class C3dBytes {
 public:
  C3dBytes(std::string_view d, std::string source) : d_(d), src_(std::move(source)) {}
  int processor = 84;  // 84 Intel, 85 DEC, 86 MIPS
  std::size_t size() const { return d_.size(); }
  void need(std::size_t at, std::size_t n, const char* what) const {
    if (at > d_.size() || n > d_.size() - at)
      throw ParseError(Location::at_byte(src_, std::min(at, d_.size())),
                       std::string("file ends inside ") + what + " (needs " + std::to_string(n) +
                           " bytes at offset " + std::to_string(at) + ", file has " +
                           std::to_string(d_.size()) + ")");
  }
  std::uint8_t u8(std::size_t at) const {
    need(at, 1, "a byte");
    return static_cast<std::uint8_t>(d_[at]);
  }
  std::int8_t i8(std::size_t at) const { return static_cast<std::int8_t>(u8(at)); }
  std::uint16_t u16(std::size_t at) const {
    need(at, 2, "a 16-bit word");
    const auto a = static_cast<std::uint8_t>(d_[at]), b = static_cast<std::uint8_t>(d_[at + 1]);
    return processor == 86 ? static_cast<std::uint16_t>((a << 8) | b)
                           : static_cast<std::uint16_t>(a | (b << 8));
  }
  std::int16_t i16(std::size_t at) const { return static_cast<std::int16_t>(u16(at)); }
  float f32(std::size_t at) const {
    need(at, 4, "a float");
    unsigned char b[4];
    std::memcpy(b, d_.data() + at, 4);
    float v;
    if (processor == 86) {  // big-endian IEEE
      const unsigned char r[4] = {b[3], b[2], b[1], b[0]};
      std::memcpy(&v, r, 4);
    } else if (processor ==
               85) {  // DEC VAX F-floating: word-swapped, exponent bias 128 + hidden 0.1f
      const unsigned char r[4] = {b[2], b[3], b[0], b[1]};
      std::memcpy(&v, r, 4);
      v /= 4.0f;
    } else {
      std::memcpy(&v, b, 4);
    }
    return v;
  }
  std::string_view chars(std::size_t at, std::size_t n) const {
    need(at, n, "a name");
    return d_.substr(at, n);
  }
  const std::string& source() const { return src_; }

 private:
  std::string_view d_;
  std::string src_;
};

struct C3dParameter {
  int type = 0;
  std::vector<int> dims;
  std::size_t data_at = 0;
};

/// The 512-byte header block's fields (the processor type, read from the parameter section's
/// header, is set on the bytes: it decides how the header's words are read).
struct C3dHeader {
  std::size_t param_at = 0;
  std::size_t points = 0, analog_per_frame = 0, first = 0, last = 0;
  float scale = 0;
  std::size_t data_block = 0;
  float rate = 0;
};

inline C3dHeader read_c3d_header(C3dBytes& b) {
  const std::string& source = b.source();
  b.need(0, 512, "the 512-byte header");
  if (b.u8(1) != 0x50)
    throw ParseError(Location::at_byte(source, 1), "not a C3D file (byte 1 is not 0x50)");
  if (b.u8(0) == 0) throw ParseError(Location::at_byte(source, 0), "parameter block number 0");
  C3dHeader h;
  h.param_at = (static_cast<std::size_t>(b.u8(0)) - 1) * 512;
  b.need(h.param_at, 4, "the parameter section header");
  b.processor = b.u8(h.param_at + 3);
  if (b.processor < 84 || b.processor > 86)
    throw ParseError(
        Location::at_byte(source, h.param_at + 3),
        "unknown processor type " + std::to_string(b.processor) + " (84 Intel, 85 DEC, 86 MIPS)");
  h.points = b.u16(2), h.analog_per_frame = b.u16(4);
  h.first = b.u16(6), h.last = b.u16(8);
  h.scale = b.f32(12);
  h.data_block = b.u16(16);
  h.rate = b.f32(20);
  if (h.last < h.first)
    throw ParseError(
        Location::at_byte(source, 8),
        "last frame " + std::to_string(h.last) + " before first frame " + std::to_string(h.first));
  return h;
}

/// The parameter section: group id -> name, and (GROUP:PARAM) -> parameter.
struct C3dParameters {
  std::map<int, std::string> groups;
  std::map<std::string, C3dParameter> params;
  const C3dParameter* find(const std::string& group, const std::string& name) const {
    for (const auto& [gid, gname] : groups)
      if (gname == group) {
        auto it = params.find(std::to_string(gid) + ":" + name);
        return it == params.end() ? nullptr : &it->second;
      }
    return nullptr;
  }
};

inline C3dParameters read_c3d_parameters(const C3dBytes& b, std::size_t param_at) {
  C3dParameters out;
  std::size_t at = param_at + 4;
  const std::size_t param_end =
      param_at + 512 * static_cast<std::size_t>(std::max<int>(1, b.u8(param_at + 2)));
  for (int guard = 0; guard < 100000 && at + 2 <= std::min(param_end, b.size()); ++guard) {
    const int name_len = std::abs(static_cast<int>(b.i8(at)));
    const int id = b.i8(at + 1);
    if (name_len == 0 || id == 0) break;
    std::string name;
    for (char c : b.chars(at + 2, static_cast<std::size_t>(name_len)))
      name += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const std::size_t offset_at = at + 2 + static_cast<std::size_t>(name_len);
    const std::size_t next = b.u16(offset_at);
    if (id < 0) {
      out.groups[-id] = name;
    } else {
      C3dParameter p;
      p.type = b.i8(offset_at + 2);
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
        throw ParseError(Location::at_byte(b.source(), offset_at + 2),
                         "parameter " + name + " has unknown type " + std::to_string(p.type));
      const int ndims = b.u8(offset_at + 3);
      std::size_t count = 1;
      for (int k = 0; k < ndims; ++k) {
        p.dims.push_back(b.u8(offset_at + 4 + static_cast<std::size_t>(k)));
        count *= static_cast<std::size_t>(p.dims.back());
      }
      p.data_at = offset_at + 4 + static_cast<std::size_t>(ndims);
      b.need(p.data_at, count * static_cast<std::size_t>(std::abs(p.type)), "parameter data");
      out.params[std::to_string(id) + ":" + name] = p;
    }
    if (next == 0) break;
    at = offset_at + next;
  }
  return out;
}

/// What the frames are read with: the header's values, overridden by the parameter section's.
struct C3dLayout {
  float scale = 0;
  double rate = 0;
  std::size_t data_block = 0;
  std::vector<std::string> labels;
};

// the parameter section overrides the header; a bad value is reported where it was read
inline C3dLayout c3d_layout(const C3dBytes& b, const C3dHeader& h, const C3dParameters& params) {
  const std::string& source = b.source();
  C3dLayout l;
  l.scale = h.scale;
  l.data_block = h.data_block;
  std::size_t scale_at = 12, rate_at = 20;
  const char *scale_name = "the header's point scale", *rate_name = "the header's frame rate";
  if (auto p = params.find("POINT", "SCALE"); p && p->type == 4)
    l.scale = b.f32(p->data_at), scale_at = p->data_at, scale_name = "POINT:SCALE";
  l.rate = h.rate;
  if (auto p = params.find("POINT", "RATE"); p && p->type == 4)
    l.rate = b.f32(p->data_at), rate_at = p->data_at, rate_name = "POINT:RATE";
  if (auto p = params.find("POINT", "DATA_START"); p && p->type == 2)
    l.data_block = b.u16(p->data_at);
  if (auto p = params.find("POINT", "LABELS"); p && p->type == -1 && p->dims.size() == 2) {
    for (int k = 0; k < p->dims[1]; ++k)
      l.labels.emplace_back(
          detail::trim(b.chars(p->data_at + static_cast<std::size_t>(k * p->dims[0]),
                               static_cast<std::size_t>(p->dims[0]))));
  }
  if (!std::isfinite(l.scale) || l.scale == 0)
    throw ParseError(
        Location::at_byte(source, scale_at),
        std::string(scale_name) + " must be finite and non-zero, not " + format_number(l.scale));
  if (!std::isfinite(l.rate) || l.rate <= 0)
    throw ParseError(Location::at_byte(source, rate_at),
                     std::string(rate_name) + " must be positive, not " + format_number(l.rate));
  if (l.data_block == 0) throw ParseError(Location::at_byte(source, 16), "data start block 0");
  return l;
}

/// The points of the frames into t.values (and t.times): a negative residual or a non-finite
/// coordinate is an invalid point (NaN).
inline void read_c3d_frames(const C3dBytes& b, const C3dLayout& l, std::size_t points,
                            std::size_t frames, std::size_t data_at, std::size_t frame_bytes,
                            MotionTrack& t) {
  const bool is_float = l.scale < 0;
  const std::size_t word = is_float ? 4 : 2;
  t.values.resize(static_cast<Eigen::Index>(frames), static_cast<Eigen::Index>(3 * points));
  t.times.resize(frames);
  const double s = std::abs(l.scale);
  for (std::size_t f = 0; f < frames; ++f) {
    t.times[f] = static_cast<double>(f) / l.rate;
    for (std::size_t k = 0; k < points; ++k) {
      const std::size_t p = data_at + f * frame_bytes + k * 4 * word;
      double xyz[3], residual;
      if (is_float) {
        for (int a = 0; a < 3; ++a) xyz[a] = b.f32(p + static_cast<std::size_t>(a) * 4);
        residual = b.f32(p + 12);
      } else {
        for (int a = 0; a < 3; ++a) xyz[a] = s * b.i16(p + static_cast<std::size_t>(a) * 2);
        residual = b.i16(p + 6);
      }
      const bool valid =
          residual >= 0 && std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2]);
      for (int a = 0; a < 3; ++a)
        t.values(static_cast<Eigen::Index>(f),
                 static_cast<Eigen::Index>(3 * k + static_cast<std::size_t>(a))) =
            valid ? xyz[a] : std::nan("");
    }
  }
}
}  // namespace detail

inline MotionTrack parse_c3d(std::string_view data, const std::string& source) {
  detail::C3dBytes b(data, source);
  const detail::C3dHeader h = detail::read_c3d_header(b);
  const detail::C3dParameters params = detail::read_c3d_parameters(b, h.param_at);
  const detail::C3dLayout l = detail::c3d_layout(b, h, params);

  const bool is_float = l.scale < 0;
  const std::size_t word = is_float ? 4 : 2;
  const std::size_t points = h.points;
  const std::size_t frames = h.last - h.first + 1;
  const std::size_t frame_bytes = (points * 4 + h.analog_per_frame) * word;
  const std::size_t data_at = (l.data_block - 1) * 512;
  if (data_at > b.size() || (frame_bytes > 0 && frames > (b.size() - data_at) / frame_bytes))
    throw ParseError(Location::at_byte(source, 8), "header claims " + std::to_string(frames) +
                                                       " frames of " + std::to_string(frame_bytes) +
                                                       " bytes from byte " +
                                                       std::to_string(data_at) + "; the file has " +
                                                       std::to_string(b.size()) + " bytes");
  MotionTrack t;
  t.source = source;
  t.format = std::string("C3D (") + (is_float ? "float" : "integer") + ", " +
             (b.processor == 84   ? "Intel"
              : b.processor == 85 ? "DEC"
                                  : "MIPS") +
             ")";
  t.rate = l.rate;
  t.per_recording_origin = true;
  for (std::size_t k = 0; k < points; ++k) {
    const std::string name =
        k < l.labels.size() && !l.labels[k].empty() ? l.labels[k] : "P" + std::to_string(k + 1);
    for (const char* axis : {".x", ".y", ".z"}) t.channels.push_back(name + axis);
  }
  detail::read_c3d_frames(b, l, points, frames, data_at, frame_bytes, t);
  t.validate();
  return t;
}

inline MotionTrack read_c3d(const std::string& path) {
  return parse_c3d(detail::read_file(path), path);
}

}  // namespace coart
