#pragma once
/// \file write_animation.hpp
/// A synthesized animation (synth/synthesize.hpp: an Animation, or an AnimationOf<K> whose K
/// names its channels) written to a file whose format the path's extension and the options
/// choose, through an OutputSet (core/output_set.hpp), so that a failure
/// leaves no partial file and several outputs are committed together.
///
/// The formats (AnimationFormat), what chooses them, and their layout:
///   - curves_csv: `.csv`; `time,<channel>,...` (io/write.hpp).
///   - curves_json: `.json`; the curves (io/write.hpp), `key_shapes` and per frame `weights`
///     `[[key, weight], ...]`; values below 1e-6 in magnitude as 0 (animation_json_zero).
///   - glb: `.glb`; the rig (`rig`, `target_map`) with a glTF animation of its morph weights
///     (io/gltf.hpp).
///   - live_link_csv: AnimationLayout::live_link and `.csv`; Live Link Face CSV
///     (io/live_link_csv.hpp).
///   - rhubarb_tsv: `.tsv`, or AnimationLayout::rhubarb and `.tsv`/`.txt`; Rhubarb Lip Sync mouth
///     cues (io/rhubarb.hpp).
///   - rhubarb_json: AnimationLayout::rhubarb and `.json`; Rhubarb's JSON mouth cues.
///   - rhubarb_xml: `.xml`; Rhubarb's XML mouth cues.
///   - rhubarb_dat: `.dat`; Rhubarb's DAT, the switch data of Moho and OpenToonz, at
///     AnimationWriteOptions::rhubarb_dat's frame rate and shape names.
///
/// With `oculus_visemes`, the curves written (CSV, JSON, .glb) are the weights of the 15 Oculus
/// visemes from the animation's blend weights (blend_visemes(), synth/visemes.hpp) instead of the
/// channels.
///
/// Example:
///     coart::OutputSet out;
///     const coart::AnimationWritten w =
///         coart::write_animation(out, "take.json", {.animation = anim, .key_shapes = phones}, {});
///     out.commit();                                       // take.json appears only now
///
/// The reader for each written format: read_motion (.csv, .json curves, Live Link Face CSV),
/// parse_mouth_cues (Rhubarb), parse_glb (the rig).

#include <coart/core/error.hpp>
#include <coart/core/output_set.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/core/text.hpp>
#include <coart/io/gltf.hpp>
#include <coart/io/json.hpp>
#include <coart/io/rhubarb.hpp>
#include <coart/io/rig_targets.hpp>
#include <coart/io/write.hpp>
#include <coart/phone/alignment.hpp>
#include <coart/synth/synthesize.hpp>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

/// The layout asked for; the extension decides the rest (the file comment's table).
enum class AnimationLayout { automatic, curves, live_link, rhubarb };

/// "auto", "curves", "livelink" or "rhubarb" (the tool's --format); nothing for another name.
inline std::optional<AnimationLayout> animation_layout_named(std::string_view name) {
  if (name == "auto") return AnimationLayout::automatic;
  if (name == "curves") return AnimationLayout::curves;
  if (name == "livelink") return AnimationLayout::live_link;
  if (name == "rhubarb") return AnimationLayout::rhubarb;
  return std::nullopt;
}

/// The file written.
enum class AnimationFormat {
  curves_csv,
  curves_json,
  glb,
  live_link_csv,
  rhubarb_tsv,
  rhubarb_json,
  rhubarb_xml,
  rhubarb_dat
};

/// Whether `f` is one of Rhubarb's mouth cue formats.
inline bool is_rhubarb_format(AnimationFormat f) {
  return f == AnimationFormat::rhubarb_tsv || f == AnimationFormat::rhubarb_json ||
         f == AnimationFormat::rhubarb_xml || f == AnimationFormat::rhubarb_dat;
}

/// How an animation is written.
struct AnimationWriteOptions {
  AnimationLayout layout = AnimationLayout::automatic;
  /// Write the weights of the 15 Oculus visemes (from the blend weights over
  /// AnimationSource::key_shapes, which must be ARPAbet phones) instead of the channels.
  bool oculus_visemes = false;
  std::string rhubarb_shapes = "GHX";  ///< Rhubarb's extended shapes the character has (G, H, X)
  std::string sound_file;              ///< Rhubarb JSON's and XML's `soundFile` ("" = none)
  RhubarbDatOptions rhubarb_dat;       ///< Rhubarb DAT's frame rate and shape names
  std::string rig;                     ///< the rig .glb animated for AnimationFormat::glb
  std::string target_map;  ///< its target map (io/rig_targets.hpp); "" = targets by name
  /// Live Link Face CSV: a capture whose head and eye rotations and eye blendshapes fill the
  /// columns the animation lacks (LiveLinkCsvOptions::head); must outlive the call. OptionError
  /// for another format.
  const MotionTrack* head_motion = nullptr;
};

/// What is written: the animation and what its weights refer to. The pointers are optional and
/// must outlive the call. The animation's frames are key shapes of a type K that names its
/// channels (NamedChannels: the channel vectors of an Animation, a Hana struct of ARKit weights,
/// ...); AnimationSource is the one of an Animation.
template <NamedChannels K>
struct AnimationSourceOf {
  const AnimationOf<K>& animation;
  /// The names of the key shapes the animation's weights index (a model's phones): JSON's
  /// `key_shapes`, the phones Rhubarb's mouth shapes are chosen from, and the phones whose
  /// weights the Oculus visemes sum (for `oculus_visemes`, and for a .glb: its viseme curves
  /// beside the channels, which drive a viseme rig's targets when none matches a channel).
  std::span<const std::string> key_shapes;
  /// The phones synthesized, kept in a .glb's animation (`animation.extras.phones`).
  const PhoneSequence* phones = nullptr;
};
using AnimationSource = AnimationSourceOf<Eigen::VectorXd>;

/// What write_animation() did.
struct AnimationWritten {
  AnimationFormat format = AnimationFormat::curves_csv;
  /// For a summary: "rig" (path, meshes, targets, animated, unused_channels) for a .glb,
  /// "visemes" (set, from, count) with oculus_visemes, "mouth_cues" (their count) for Rhubarb,
  /// "head_motion" (source, columns: those it filled) for Live Link Face with a head motion.
  nlohmann::json summary = nlohmann::json::object();
  std::string rig_report;                     ///< a .glb: which curve drives which target
  std::vector<std::string> dropped_channels;  ///< Live Link Face: channels with no column
};

/// The format of `path` under `o` (the file comment's table). OptionError naming the path when
/// they do not fit: an unknown extension, Live Link Face as anything but .csv or with visemes,
/// mouth cues as anything but .tsv, .txt, .json, .xml or .dat or with visemes, a rig with another
/// layout, a target map with anything but a rig.
inline AnimationFormat animation_format(const std::string& path, const AnimationWriteOptions& o) {
  std::string ext(extension_of(path));
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string where = path + ": ";
  if (ext == "glb") {
    if (o.layout == AnimationLayout::live_link || o.layout == AnimationLayout::rhubarb)
      throw OptionError(where + "format " +
                        (o.layout == AnimationLayout::rhubarb
                             ? "rhubarb writes .tsv, .json, .xml or .dat"
                             : "livelink writes .csv") +
                        ", not a rig");
    return AnimationFormat::glb;
  }
  if (!o.target_map.empty())
    throw OptionError(where + "a target map (" + o.target_map +
                      ") drives a rig's morph targets: it goes with a .glb");
  if (o.layout == AnimationLayout::live_link) {
    if (ext != "csv") throw OptionError(where + "Live Link Face CSV is written as .csv");
    if (o.oculus_visemes)
      throw OptionError(where + "Live Link Face CSV holds ARKit blendshapes, not Oculus visemes");
    return AnimationFormat::live_link_csv;
  }
  if (o.layout == AnimationLayout::rhubarb ||
      (o.layout == AnimationLayout::automatic && (ext == "tsv" || ext == "xml" || ext == "dat"))) {
    if (o.oculus_visemes)
      throw OptionError(where + "mouth cues are chosen from the phones; visemes do not apply");
    if (ext == "tsv" || ext == "txt") return AnimationFormat::rhubarb_tsv;
    if (ext == "json") return AnimationFormat::rhubarb_json;
    if (ext == "xml") return AnimationFormat::rhubarb_xml;
    if (ext == "dat") {
      try {
        check_rhubarb_dat_frame_rate(o.rhubarb_dat.frame_rate);
      } catch (const OptionError& e) {
        throw OptionError(where + std::string(e.what()).substr(7));
      }
      return AnimationFormat::rhubarb_dat;
    }
    throw OptionError(where + "Rhubarb mouth cues are written as .tsv, .json, .xml or .dat");
  }
  if (ext == "csv") return AnimationFormat::curves_csv;
  if (ext == "json") return AnimationFormat::curves_json;
  throw OptionError(where +
                    "unknown output format (use .csv, .json, .glb, or .tsv, .xml or .dat for "
                    "mouth cues)");
}

/// Below this magnitude an animation's JSON writes a value as 0: the far tails of a blend
/// (3e-25) are no motion, only digits.
inline constexpr double animation_json_zero = 1e-6;

/// The animation as JSON: the curves (motion_to_json of its track) and, per frame, the sparse
/// key-shape weights `[[key, weight], ...]` over `key_shapes` (written as `key_shapes`); values
/// and weights below animation_json_zero in magnitude are written as 0.
COART_FUNCTION nlohmann::json animation_json(const Animation& a,
                                             std::span<const std::string> key_shapes);

/// The same for frames of a K that names its channels (the curves are its coefficients).
template <NamedChannels K>
requires(!std::same_as<K, Eigen::VectorXd>) nlohmann::json
    animation_json(const AnimationOf<K>& a, std::span<const std::string> key_shapes) {
  return animation_json(channel_animation(a), key_shapes);
}

/// The rig `o.rig` (with `o.target_map`) animated by the animation's channels, and beside them
/// the Oculus viseme weights when its key shapes are ARPAbet phones (what write_animation()
/// writes for a .glb without `oculus_visemes`). ParseError naming the rig when no target is driven.
COART_FUNCTION AnimatedRig animation_rig(const AnimationSource& s, const AnimationWriteOptions& o);

/// Write `s` to `path` in animation_format(path, o) as one of the outputs of `out` (nothing is
/// on disk under `path` before out.commit()). CSV is streamed, so a long take is not held twice
/// in memory. Throws OptionError for a path the options do not fit or `oculus_visemes` without
/// ARPAbet key shapes, and the readers' errors (the rig, the target map) naming the file.
COART_FUNCTION AnimationWritten write_animation(OutputSet& out, const std::string& path,
                                                const AnimationSource& s,
                                                const AnimationWriteOptions& o);

/// The same for frames of a K that names its channels: written as the curves of its
/// coefficients (channel_animation()), exactly as the Animation of those channels is.
template <NamedChannels K>
requires(!std::same_as<K, Eigen::VectorXd>) AnimationWritten
    write_animation(OutputSet& out, const std::string& path, const AnimationSourceOf<K>& s,
                    const AnimationWriteOptions& o) {
  const Animation channels = channel_animation(s.animation);
  return write_animation(out, path, AnimationSource{channels, s.key_shapes, s.phones}, o);
}

/// The rig animated by frames of a K that names its channels, as animation_rig() of an Animation.
template <NamedChannels K>
requires(!std::same_as<K, Eigen::VectorXd>) AnimatedRig
    animation_rig(const AnimationSourceOf<K>& s, const AnimationWriteOptions& o) {
  const Animation channels = channel_animation(s.animation);
  return animation_rig(AnimationSource{channels, s.key_shapes, s.phones}, o);
}

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/write_animation.cpp>
#endif
