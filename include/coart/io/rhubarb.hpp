#pragma once
/// \file rhubarb.hpp
/// Mouth cues for 2-D animation in the formats of Rhubarb Lip Sync: the mouth shapes A-H and X
/// (A closed: P B M; B slightly open, teeth together: most consonants, EE; C open: EH IH AH EY;
/// D wide open: AA AE AY AW; E slightly rounded: AO ER; F puckered: UW OW W; G F V; H L; X idle,
/// for silence), in the layouts Rhubarb writes: TSV (`start<TAB>shape` lines, ending with the end
/// time and X), JSON (`{"metadata": {"soundFile", "duration"}, "mouthCues": [{"start", "end",
/// "value"}]}`), XML (`<rhubarbResult>` with the same metadata and `<mouthCue start end>`
/// elements) and DAT, the switch data file Moho and OpenToonz read (`MohoSwitch1`, then `FRAME
/// SHAPE` lines at a frame rate, with Rhubarb's letters or Preston Blair's names).
///
/// mouth_cues() turns one shape per frame into cues with Rhubarb's timing rules, in centiseconds
/// as Rhubarb keeps time: a pause (X) shorter than 0.12 s inside speech holds the shape before
/// it, one of up to 0.35 s relaxes to B (C where B comes next); a cue shorter than 0.07 s merges
/// into the longer of its neighbours, except closures (A), which take time from a neighbour that
/// can spare it, so every P, B and M still closes the mouth; silence before and after the speech
/// is X. animation_mouth_cues() picks each frame's shape from the phone whose key shape weighs
/// most in that frame of a synthesized animation (so the cues follow the model's co-articulated
/// timing, not the raw phone boundaries). parse_mouth_cues() reads TSV and JSON back.
///
/// G, H and X are Rhubarb's optional extended shapes: `extended` names those the character has
/// drawn ("GHX", Rhubarb's default; "GX"; "" for the six basic shapes A-F only, Rhubarb's
/// `--extendedShapes ""`). A shape left out becomes its nearest basic shape (G and X become A,
/// H becomes C, as Rhubarb converts them) once the timing rules have run, and neighbouring cues
/// of the same shape join.
///
///     const auto cues = coart::mouth_cues(times, shapes, duration);      // or ..., duration, "")
///     coart::write_file_atomically("speech.tsv", coart::mouth_cues_tsv(cues));
///     coart::write_file_atomically("speech.dat",
///                                  coart::mouth_cues_dat(cues, "GHX", {.frame_rate = 30}));

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

/// One cue: `shape` from `start` to `end` (seconds).
struct MouthCue {
  double start = 0, end = 0;
  char shape = 'X';
  friend bool operator==(const MouthCue&, const MouthCue&) = default;
};

/// Rhubarb's shape for an ARPAbet phone (stress digits and case ignored; silence and unknown
/// labels are X).
inline char rhubarb_shape(std::string_view phone) {
  std::string p;
  for (char c : phone)
    if (!std::isdigit(static_cast<unsigned char>(c)))
      p += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  struct Row {
    const char* phones;
    char shape;
  };
  static constexpr Row table[] = {
      {" P B M ", 'A'},       {" F V ", 'G'},
      {" L ", 'H'},           {" UW OW W UH ", 'F'},
      {" AO ER OY ", 'E'},    {" AA AE AY AW ", 'D'},
      {" EH IH AH EY ", 'C'}, {" IY T D K G NG HH S Z SH ZH CH JH TH DH N R Y ", 'B'}};
  const std::string needle = " " + p + " ";
  for (const auto& r : table)
    if (std::string_view(r.phones).find(needle) != std::string_view::npos) return r.shape;
  return 'X';
}

inline bool is_rhubarb_shape(char c) { return (c >= 'A' && c <= 'H') || c == 'X'; }

/// The basic shape (A-F) that stands in for an extended one a character lacks: G (F V, upper
/// teeth on the lower lip) and X (idle) become A (closed), H (L) becomes C (open); A-F are their
/// own.
inline char rhubarb_basic_shape(char c) {
  if (c == 'G' || c == 'X') return 'A';
  if (c == 'H') return 'C';
  return c;
}

/// Check a set of extended shapes: G, H and X, each at most once, in any order ("GHX", "XG",
/// ""). OptionError otherwise, naming what was found.
inline void check_rhubarb_extended_shapes(std::string_view extended) {
  for (std::size_t i = 0; i < extended.size(); ++i) {
    const char c = extended[i];
    if ((c != 'G' && c != 'H' && c != 'X') || extended.find(c, i + 1) != std::string_view::npos)
      throw OptionError("Rhubarb extended shapes '" + std::string(extended) +
                        "': expected some of G, H and X, each at most once (\"\" for A-F only)");
  }
}

/// Whether a character with the extended shapes `extended` has `shape`.
inline bool rhubarb_has_shape(std::string_view extended, char shape) {
  return rhubarb_basic_shape(shape) == shape || extended.find(shape) != std::string_view::npos;
}

/// Cues from one shape per frame: frame i shows shapes[i] from times[i] to times[i + 1] (the
/// last to `end`), with the timing rules of the file comment, in the shapes A-F and those of
/// `extended` (the others become their basic shapes). Times in seconds, increasing.
COART_FUNCTION std::vector<MouthCue> mouth_cues(std::span<const double> times,
                                                std::span<const char> shapes, double end,
                                                std::string_view extended = "GHX");

/// The cues of a synthesized animation (synth/synthesize.hpp's Animation: times, and per frame
/// the weights of the phones' key shapes; `phones` names the model's phones): each frame shows
/// the shape whose phones weigh most in it together (the blend weights summed per shape through
/// rhubarb_shape(), as the Oculus visemes sum them per class; X where none weighs), until `end`
/// seconds; in the shapes A-F and those of `extended`, as mouth_cues().
template <class Animation>
std::vector<MouthCue> animation_mouth_cues(const Animation& a, std::span<const std::string> phones,
                                           double end, std::string_view extended = "GHX") {
  static constexpr std::string_view all = "ABCDEFGHX";
  std::vector<int> shape_of;  // per phone, an index into `all`
  for (const auto& p : phones) shape_of.push_back(static_cast<int>(all.find(rhubarb_shape(p))));
  std::vector<char> shapes;
  shapes.reserve(a.times.size());
  for (std::size_t f = 0; f < a.times.size(); ++f) {
    std::array<float, all.size()> sum{};
    if (f + 1 < a.weight_begin.size())
      for (auto k = a.weight_begin[f]; k < a.weight_begin[f + 1]; ++k)
        if (a.weights[k].phone < shape_of.size())
          sum[static_cast<std::size_t>(shape_of[a.weights[k].phone])] += a.weights[k].weight;
    char shape = 'X';
    float best = 0;
    for (std::size_t s = 0; s < all.size(); ++s)
      if (sum[s] > best) {
        best = sum[s];
        shape = all[s];
      }
    shapes.push_back(shape);
  }
  return mouth_cues(a.times, shapes, end, extended);
}

namespace detail {
inline std::string format_cs(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", t);
  return buf;
}
}  // namespace detail

/// Rhubarb's TSV: `start<TAB>shape` per cue, then the end time with the closed mouth: X, or A
/// for a character without X (`extended` as mouth_cues()).
inline std::string mouth_cues_tsv(const std::vector<MouthCue>& cues,
                                  std::string_view extended = "GHX") {
  check_rhubarb_extended_shapes(extended);
  std::string s;
  for (const auto& c : cues) s += detail::format_cs(c.start) + "\t" + c.shape + "\n";
  if (!cues.empty()) {
    s += detail::format_cs(cues.back().end) + "\t";
    s += rhubarb_has_shape(extended, 'X') ? 'X' : 'A';
    s += '\n';
  }
  return s;
}

/// Rhubarb's JSON: metadata (soundFile, duration) and mouthCues.
COART_FUNCTION std::string mouth_cues_json(const std::vector<MouthCue>& cues,
                                           const std::string& sound_file = "");

/// Rhubarb's XML: the declaration, then `rhubarbResult` with `metadata` (soundFile, duration)
/// and `mouthCues`, one `<mouthCue start="S" end="E">SHAPE</mouthCue>` a cue, indented by two
/// spaces a level. The sound file is escaped for XML (& < > " '); control bytes become '?'.
COART_FUNCTION std::string mouth_cues_xml(const std::vector<MouthCue>& cues,
                                          const std::string& sound_file = "");

/// How Rhubarb's DAT (Moho switch data) is written: Rhubarb's --datFrameRate and
/// --datUsePrestonBlair.
struct RhubarbDatOptions {
  double frame_rate = 24;      ///< frames per second, 24 to 100 (Rhubarb's range)
  bool preston_blair = false;  ///< Preston Blair's shape names instead of the letters
};

/// Preston Blair's name for a shape, as Rhubarb's DAT writes it: A MBP, B etc, C E, D AI, E O,
/// F U, G FV, H L, X rest.
inline std::string_view preston_blair_name(char shape) {
  switch (shape) {
    case 'A': return "MBP";
    case 'B': return "etc";
    case 'C': return "E";
    case 'D': return "AI";
    case 'E': return "O";
    case 'F': return "U";
    case 'G': return "FV";
    case 'H': return "L";
    default: return "rest";
  }
}

/// Check a DAT frame rate: OptionError unless it is in [24, 100] frames per second.
inline void check_rhubarb_dat_frame_rate(double fps) {
  if (!(fps >= 24 && fps <= 100))
    throw OptionError("Rhubarb DAT: frame rate " + detail::format_number(fps) +
                      ": expected 24 to 100 frames per second");
}

/// Rhubarb's DAT, the switch data file of Moho and OpenToonz: `MohoSwitch1`, then `FRAME SHAPE`
/// a cue, the frame 1 + the cue's start times the frame rate (rounded down, as Rhubarb counts
/// them: frame 1 starts at 0 s), a cue that starts in the frame of the one before left out; then
/// the end's frame with the closed mouth (X, or A for a character without X; one frame after
/// the last cue when both fall in one frame). Shapes as letters, or Preston Blair's names
/// (preston_blair_name()). OptionError for a frame rate outside [24, 100].
COART_FUNCTION std::string mouth_cues_dat(const std::vector<MouthCue>& cues,
                                          std::string_view extended = "GHX",
                                          const RhubarbDatOptions& o = {});

/// Read cues back from Rhubarb TSV or JSON (told apart by a leading '{'). Errors name the file
/// and the line or JSON pointer.
COART_FUNCTION std::vector<MouthCue> parse_mouth_cues(std::string_view text,
                                                      const std::string& source);

COART_FUNCTION std::vector<MouthCue> read_mouth_cues(const std::string& path);

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/rhubarb.cpp>
#endif
