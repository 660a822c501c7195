#pragma once
/// \file est.hpp
/// MOCHA-TIMIT EMA -> MotionTrack with coil channels `ui.x`, `ul.y`, ... (the file's `ui_x`
/// with the axis after a dot, so `ul.*` selects a coil):
///  - EST Track files (Edinburgh Speech Tools), ASCII or binary: a header `EST_File Track`,
///    `DataType ascii|binary`, `NumFrames`, `NumChannels`, `ByteOrder 01` (little-endian) or
///    `10` (big-endian), `Channel_<i> <name>`, ..., `EST_Header_End`; then NumFrames records of
///    (time, presence, NumChannels values), as float32 for binary;
///  - the headerless ASCII form of the MOCHAtools demo (`.ema`): rows of 22 numbers, time,
///    presence, then ui_x li_x ul_x ll_x tt_x ui_y li_y ul_y ll_y tt_y tb_x td_x v_x **** bn_x
///    tb_y td_y v_y **** bn_y (units of 1/100 mm).
/// Unused channels (`****`) are dropped; frames whose presence flag is 0 are missing (NaN).
/// A header claiming more frames than the file holds is an error, before any allocation.
///
/// Example:
///     auto ema = coart::read_est("fsew0_001.ema");   // 966 frames at 500 Hz, 18 channels

#include <coart/core/motion_track.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <cstring>
#include <string>
#include <vector>

namespace coart {

namespace detail {
inline std::string ema_channel_name(std::string_view raw) {
  std::string n(trim(raw));
  const auto u = n.rfind('_');
  if (u != std::string::npos && u + 2 == n.size() &&
      (n[u + 1] == 'x' || n[u + 1] == 'y' || n[u + 1] == 'z'))
    n[u] = '.';
  return n;
}

inline MotionTrack est_finish(std::string source, std::string format,
                              const std::vector<std::string>& raw_names, std::vector<double>& times,
                              const std::vector<double>& values,
                              const std::vector<double>& presence) {
  MotionTrack t;
  t.source = std::move(source);
  t.format = std::move(format);
  t.per_recording_origin = true;
  std::vector<std::size_t> keep;
  for (std::size_t k = 0; k < raw_names.size(); ++k)
    if (trim(raw_names[k]).find_first_not_of('*') != std::string_view::npos) {
      keep.push_back(k);
      t.channels.push_back(ema_channel_name(raw_names[k]));
    }
  const std::size_t n = times.size(), c = raw_names.size();
  t.values.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(keep.size()));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < keep.size(); ++j)
      t.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          presence[i] == 0 ? std::nan("") : values[i * c + keep[j]];
  t.times = std::move(times);
  t.rate = MotionTrack::estimate_rate(t.times);
  t.validate();
  return t;
}

// the headerless MOCHA ASCII .ema
inline MotionTrack parse_mocha_ema(std::string_view data, const std::string& source) {
  static const std::vector<std::string> mocha = {
      "ui_x", "li_x", "ul_x", "ll_x", "tt_x", "ui_y", "li_y", "ul_y", "ll_y", "tt_y",
      "tb_x", "td_x", "v_x",  "****", "bn_x", "tb_y", "td_y", "v_y",  "****", "bn_y"};
  std::vector<double> times, values, presence;
  LineCursor lines(data);
  std::string_view line;
  while (lines.next(line)) {
    const auto f = split_ws(line);
    if (f.empty()) continue;
    const Location where = Location::at_line(source, lines.line());
    if (f.size() != 22)
      throw ParseError(where,
                       "expected 22 columns (time, presence, 20 MOCHA channels) or an 'EST_File "
                       "Track' header, found " +
                           std::to_string(f.size()) + " columns");
    times.push_back(parse_double(f[0], where, "a time"));
    presence.push_back(parse_double(f[1], where, "a presence flag"));
    for (std::size_t k = 2; k < 22; ++k)
      values.push_back(parse_double(f[k], where, "a coordinate"));
  }
  if (times.empty()) throw ParseError(Location{source}, "empty file: no EMA frames");
  return est_finish(source, "MOCHA EMA (ASCII, headerless)", mocha, times, values, presence);
}

/// An EST Track header, read up to and including its EST_Header_End line.
struct EstHeader {
  std::size_t pos = 0, line_no = 0;  // where the records start; the header's last line
  std::string type, byte_order = "01";
  std::uint64_t frames = 0, channels = 0;
  std::vector<std::string> names;  // NumChannels names, "ch<k>" for those not named
};

inline EstHeader read_est_header(std::string_view data, const std::string& source) {
  EstHeader h;
  bool have_frames = false, have_channels = false, ended = false;
  std::vector<std::size_t> name_lines;
  while (h.pos < data.size()) {
    const auto e = data.find('\n', h.pos);
    const auto line =
        trim(data.substr(h.pos, e == std::string_view::npos ? std::string_view::npos : e - h.pos));
    h.pos = e == std::string_view::npos ? data.size() : e + 1;
    ++h.line_no;
    const Location where = Location::at_line(source, h.line_no);
    if (line == "EST_Header_End") {
      ended = true;
      break;
    }
    const auto f = split_ws(line);
    if (f.empty()) continue;
    if (h.line_no == 1) {
      if (f.size() < 2 || f[1] != "Track")
        throw ParseError(where, "expected 'EST_File Track', found " + quoted(line));
      continue;
    }
    const std::string_view value = f.size() >= 2 ? f[1] : std::string_view();
    if (f[0] == "DataType")
      h.type = std::string(value);
    else if (f[0] == "ByteOrder")
      h.byte_order = std::string(value);
    else if (f[0] == "NumFrames")
      h.frames = parse_count(value, where, "NumFrames", data.size()), have_frames = true;
    else if (f[0] == "NumChannels")
      h.channels = parse_count(value, where, "NumChannels", 4096), have_channels = true;
    else if (f[0].substr(0, 8) == "Channel_") {
      const auto idx = parse_count(f[0].substr(8), where, "a channel index", 4095);
      if (h.names.size() <= idx) h.names.resize(idx + 1), name_lines.resize(idx + 1);
      h.names[idx] = std::string(value);
      name_lines[idx] = h.line_no;
    }
  }
  const Location head = Location::at_line(source, h.line_no);
  if (!ended) throw ParseError(head, "file ends before EST_Header_End");
  if (!have_frames || !have_channels)
    throw ParseError(head, "the header lacks NumFrames or NumChannels");
  if (h.names.size() > h.channels)
    throw ParseError(Location::at_line(source, name_lines.back()),
                     "channel index beyond NumChannels");
  h.names.resize(h.channels);
  for (std::size_t k = 0; k < h.names.size(); ++k)
    if (h.names[k].empty()) h.names[k] = "ch" + std::to_string(k);
  return h;
}

// the float32 records after a binary header
inline MotionTrack parse_est_binary(std::string_view data, const std::string& source,
                                    const EstHeader& h) {
  const Location head = Location::at_line(source, h.line_no);
  const std::size_t pos = h.pos, frames = h.frames, width = 2 + h.channels;
  if (h.byte_order != "01" && h.byte_order != "10")
    throw ParseError(head, "ByteOrder must be 01 (little-endian) or 10 (big-endian), found '" +
                               h.byte_order + "'");
  const bool swap = h.byte_order == "10";
  const std::size_t have = data.size() - pos, need = frames * width * 4;
  if (frames > have / (width * 4) || need != have)
    throw ParseError(Location::at_byte(source, pos),
                     "NumFrames " + std::to_string(frames) + " x " + std::to_string(width) +
                         " float32 needs " + std::to_string(frames * width * 4) +
                         " bytes, the file has " + std::to_string(have));
  std::vector<double> times, values, presence;
  times.reserve(frames);
  values.reserve(frames * h.channels);
  for (std::size_t i = 0; i < frames; ++i)
    for (std::size_t k = 0; k < width; ++k) {
      unsigned char b[4];
      std::memcpy(b, data.data() + pos + (i * width + k) * 4, 4);
      if (swap) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      float v;
      std::memcpy(&v, b, 4);
      if (!std::isfinite(v))
        throw ParseError(Location::at_byte(source, pos + (i * width + k) * 4),
                         "not a finite number");
      if (k == 0)
        times.push_back(v);
      else if (k == 1)
        presence.push_back(v);
      else
        values.push_back(v);
    }
  return est_finish(source,
                    std::string("MOCHA EST (binary, ") + (swap ? "big" : "little") + "-endian)",
                    h.names, times, values, presence);
}

// the text records after an ascii header
inline MotionTrack parse_est_ascii(std::string_view data, const std::string& source,
                                   const EstHeader& h) {
  const std::size_t frames = h.frames, width = 2 + h.channels;
  std::vector<double> times, values, presence;
  LineCursor lines(data.substr(h.pos));
  std::string_view line;
  while (lines.next(line)) {
    const auto f = split_ws(line);
    if (f.empty()) continue;
    const Location where = Location::at_line(source, h.line_no + lines.line());
    if (f.size() != width)
      throw ParseError(where, "expected " + std::to_string(width) + " columns, found " +
                                  std::to_string(f.size()));
    if (times.size() >= frames)
      throw ParseError(where, "more frames than NumFrames (" + std::to_string(frames) + ")");
    times.push_back(parse_double(f[0], where, "a time"));
    presence.push_back(parse_double(f[1], where, "a presence flag"));
    for (std::size_t k = 2; k < width; ++k) values.push_back(parse_double(f[k], where, "a value"));
  }
  if (times.size() != frames)
    throw ParseError(Location{source}, "NumFrames says " + std::to_string(frames) +
                                           ", the file has " + std::to_string(times.size()));
  return est_finish(source, "MOCHA EST (ASCII)", h.names, times, values, presence);
}
}  // namespace detail

inline MotionTrack parse_est(std::string_view data, const std::string& source) {
  if (data.substr(0, 8) != "EST_File") return detail::parse_mocha_ema(data, source);
  const detail::EstHeader h = detail::read_est_header(data, source);
  if (h.type == "binary") return detail::parse_est_binary(data, source, h);
  if (h.type != "ascii")
    throw ParseError(Location::at_line(source, h.line_no),
                     "DataType must be ascii or binary, found '" + h.type + "'");
  return detail::parse_est_ascii(data, source, h);
}

inline MotionTrack read_est(const std::string& path) {
  return parse_est(detail::read_file(path), path);
}

}  // namespace coart
