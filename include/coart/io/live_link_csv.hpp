#pragma once
/// \file live_link_csv.hpp
/// MotionTrack -> Live Link Face CSV, the take layout of Epic's Live Link Face app that Unreal's
/// Live Link Face importer reads: `Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,
/// HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll`:
/// 63 columns, BlendShapeCount 61 (the 52 ARKit blendshapes in the app's order, then 9 head and
/// eye rotations), one row a frame. Timecode is `HH:MM:SS:FF.mmm` with FF the frame at the
/// timecode rate (60, as the app records; `.mmm` the fraction of a frame, so any animation rate
/// is kept). Channels are matched to the column names by target_key() (`mouthSmile_L` is
/// MouthSmileLeft, `headYaw` is HeadYaw); every column is written, and one the track lacks is 0:
/// the head and eye rotations are 0 unless the track has them (a Live Link Face take read back
/// keeps them) or LiveLinkCsvOptions::head gives them: a capture (a Live Link Face take, an
/// ARKit CSV or BEAT JSON, SMPL-X head rotations from io/head_rotations.hpp) whose head and eye
/// rotations and 14 eye blendshapes (EyeBlink, EyeLook..., EyeSquint, EyeWide) fill the columns
/// the track lacks, sampled at the track's times (linearly between the capture's frames, its
/// first and last frames held before and after it). io/blendshape_csv.hpp reads the file back.
///
///     std::vector<std::string> dropped;
///     coart::write_file_atomically("take.csv", coart::live_link_face_csv(track, {}, &dropped));

#include <coart/core/error.hpp>
#include <coart/core/motion_track.hpp>
#include <coart/io/target_key.hpp>
#include <coart/io/write.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <array>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

/// The 52 ARKit blendshapes in Live Link Face's column order, then its 9 rotations.
inline constexpr std::array<std::string_view, 61> live_link_face_columns = {"EyeBlinkLeft",
                                                                            "EyeLookDownLeft",
                                                                            "EyeLookInLeft",
                                                                            "EyeLookOutLeft",
                                                                            "EyeLookUpLeft",
                                                                            "EyeSquintLeft",
                                                                            "EyeWideLeft",
                                                                            "EyeBlinkRight",
                                                                            "EyeLookDownRight",
                                                                            "EyeLookInRight",
                                                                            "EyeLookOutRight",
                                                                            "EyeLookUpRight",
                                                                            "EyeSquintRight",
                                                                            "EyeWideRight",
                                                                            "JawForward",
                                                                            "JawRight",
                                                                            "JawLeft",
                                                                            "JawOpen",
                                                                            "MouthClose",
                                                                            "MouthFunnel",
                                                                            "MouthPucker",
                                                                            "MouthRight",
                                                                            "MouthLeft",
                                                                            "MouthSmileLeft",
                                                                            "MouthSmileRight",
                                                                            "MouthFrownLeft",
                                                                            "MouthFrownRight",
                                                                            "MouthDimpleLeft",
                                                                            "MouthDimpleRight",
                                                                            "MouthStretchLeft",
                                                                            "MouthStretchRight",
                                                                            "MouthRollLower",
                                                                            "MouthRollUpper",
                                                                            "MouthShrugLower",
                                                                            "MouthShrugUpper",
                                                                            "MouthPressLeft",
                                                                            "MouthPressRight",
                                                                            "MouthLowerDownLeft",
                                                                            "MouthLowerDownRight",
                                                                            "MouthUpperUpLeft",
                                                                            "MouthUpperUpRight",
                                                                            "BrowDownLeft",
                                                                            "BrowDownRight",
                                                                            "BrowInnerUp",
                                                                            "BrowOuterUpLeft",
                                                                            "BrowOuterUpRight",
                                                                            "CheekPuff",
                                                                            "CheekSquintLeft",
                                                                            "CheekSquintRight",
                                                                            "NoseSneerLeft",
                                                                            "NoseSneerRight",
                                                                            "TongueOut",
                                                                            "HeadYaw",
                                                                            "HeadPitch",
                                                                            "HeadRoll",
                                                                            "LeftEyeYaw",
                                                                            "LeftEyePitch",
                                                                            "LeftEyeRoll",
                                                                            "RightEyeYaw",
                                                                            "RightEyePitch",
                                                                            "RightEyeRoll"};

struct LiveLinkCsvOptions {
  double timecode_fps = 60;  ///< the rate FF counts at (the reader's BlendshapeCsvOptions::fps)
  /// A capture whose head and eye rotations and eye blendshapes fill the columns the track lacks
  /// (the file comment); must outlive the call.
  const MotionTrack* head = nullptr;
};

/// Whether Live Link Face column `k` (of live_link_face_columns) is head or eye motion: the 14
/// eye blendshapes and the 9 rotations, which LiveLinkCsvOptions::head fills.
inline bool is_live_link_head_column(std::size_t k) { return k < 14 || (k >= 52 && k < 61); }

namespace detail {
/// Seconds -> `HH:MM:SS:FF.mmm` at fps.
/// Channel `c` of `t` at time `at` (linear between frames, the first and last held outside
/// them; a missing value is 0); `cursor` is the frame to look from, for times that increase.
inline double sample_channel(const MotionTrack& t, Eigen::Index c, double at, std::size_t& cursor) {
  const auto& ts = t.times;
  if (ts.empty()) return 0;
  auto value = [&](std::size_t f) {
    const double v = t.values(static_cast<Eigen::Index>(f), c);
    return std::isfinite(v) ? v : 0.0;
  };
  if (!(at > ts.front())) return value(0);
  if (!(at < ts.back())) return value(ts.size() - 1);
  if (cursor >= ts.size() || ts[cursor] > at) cursor = 0;
  while (cursor + 1 < ts.size() && ts[cursor + 1] <= at) ++cursor;
  const double w = (at - ts[cursor]) / (ts[cursor + 1] - ts[cursor]);
  return (1 - w) * value(cursor) + w * value(cursor + 1);
}

inline std::string format_timecode(double seconds, double fps) {
  const auto ms = static_cast<long long>(std::llround(seconds * fps * 1000));  // frame thousandths
  const long long frames = ms / 1000, frac = ms % 1000;
  const auto per_second = static_cast<long long>(std::llround(fps));
  const long long s = frames / per_second, ff = frames % per_second;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld:%02lld.%03lld", s / 3600, s / 60 % 60,
                s % 60, ff, frac);
  return buf;
}
}  // namespace detail

/// Live Link Face CSV a row at a time, for frames that come one by one (a live stream): the
/// columns are matched to the channels once, then header() and append_row() write the lines
/// live_link_face_csv() writes.
///
///     coart::LiveLinkFaceRows rows(channels, "live");
///     std::string line = rows.header();
///     rows.append_row(line, t, [&](Eigen::Index c) { return frame[c]; });
class LiveLinkFaceRows {
 public:
  /// `channels` named as the track's (the file comment); `source` names them in errors. Channels
  /// that are none of the 61 columns are listed in `dropped` (when given). OptionError when no
  /// channel is one of them or the timecode rate is not a whole number in [1, 1000].
  LiveLinkFaceRows(const std::vector<std::string>& channels, const std::string& source,
                   double timecode_fps = 60, std::vector<std::string>* dropped = nullptr)
      : fps_(timecode_fps) {
    if (!(fps_ >= 1) || fps_ > 1000 || fps_ != std::round(fps_))
      throw OptionError(
          "Live Link Face CSV: the timecode rate must be a whole number in [1, 1000]");
    col_.fill(-1);
    std::size_t matched = 0;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const std::string key = target_key(channels[c]);
      bool found = false;
      for (std::size_t k = 0; k < col_.size(); ++k)
        if (col_[k] < 0 && target_key(live_link_face_columns[k]) == key) {
          col_[k] = static_cast<Eigen::Index>(c);
          found = true;
          ++matched;
          break;
        }
      if (!found && dropped) dropped->push_back(channels[c]);
    }
    if (matched == 0)
      throw OptionError("Live Link Face CSV: no channel of " + source +
                        " is an ARKit blendshape (the file would hold only zeros)");
  }

  /// The channel of column `k` (of live_link_face_columns), or -1.
  Eigen::Index channel(std::size_t k) const { return col_[k]; }

  /// The header line, with its newline.
  std::string header() const {
    std::string s = "Timecode,BlendShapeCount";
    for (auto name : live_link_face_columns) (s += ',') += name;
    s += '\n';
    return s;
  }

  /// Append the row of the frame at `time` (seconds, 0 .. 10^7; `frame` names it in the error)
  /// to `s`, with its newline: value(c) is channel c's value, missing(k) the value of column k
  /// that no channel fills (0 by default); a value not finite is written 0.
  template <class Value, class Missing>
  requires std::invocable<Missing&, std::size_t>
  void append_row(std::string& s, double time, Value&& value, Missing&& missing,
                  std::size_t frame = 0) const {
    if (!(time >= 0) || time > 1e7)
      throw OptionError("Live Link Face CSV: frame " + std::to_string(frame) + " has time " +
                        detail::format_number(time) + " (expected 0 .. 10^7 s)");
    s += detail::format_timecode(time, fps_);
    s += ",61";
    for (std::size_t k = 0; k < col_.size(); ++k) {
      s += ',';
      const double v = col_[k] >= 0 ? static_cast<double>(value(col_[k])) : missing(k);
      detail::append_number(s, std::isfinite(v) ? v : 0.0);
    }
    s += '\n';
  }
  template <class Value>
  void append_row(std::string& s, double time, Value&& value, std::size_t frame = 0) const {
    append_row(
        s, time, value, [](std::size_t) { return 0.0; }, frame);
  }

 private:
  double fps_;
  std::array<Eigen::Index, 61> col_;
};

/// The track as Live Link Face CSV. Channels that are none of the 61 columns are listed in
/// `dropped` (when given). OptionError when no channel is one of them (nothing to write) or a
/// time is negative; the timecode rate must be a whole number of frames per second. `filled`
/// (when given) names the columns `o.head` filled.
template <class = void>
std::string live_link_face_csv(const MotionTrack& t, const LiveLinkCsvOptions& o = {},
                               std::vector<std::string>* dropped = nullptr,
                               std::vector<std::string>* filled = nullptr) {
  const LiveLinkFaceRows rows(t.channels, t.source, o.timecode_fps, dropped);
  std::array<Eigen::Index, 61> head_col;  // the columns o.head fills
  head_col.fill(-1);
  if (o.head)
    for (std::size_t k = 0; k < head_col.size(); ++k)
      if (rows.channel(k) < 0 && is_live_link_head_column(k))
        for (Eigen::Index c = 0; c < o.head->channel_count(); ++c)
          if (target_key(o.head->channels[static_cast<std::size_t>(c)]) ==
              target_key(live_link_face_columns[k])) {
            head_col[k] = c;
            if (filled) filled->emplace_back(live_link_face_columns[k]);
            break;
          }
  std::size_t cursor = 0;
  std::string s = rows.header();
  for (Eigen::Index f = 0; f < t.frames(); ++f) {
    const double time = t.times[static_cast<std::size_t>(f)];
    rows.append_row(
        s, time, [&](Eigen::Index c) { return t.values(f, c); },
        [&](std::size_t k) {
          return head_col[k] >= 0 ? detail::sample_channel(*o.head, head_col[k], time, cursor)
                                  : 0.0;
        },
        static_cast<std::size_t>(f));
  }
  return s;
}

}  // namespace coart
