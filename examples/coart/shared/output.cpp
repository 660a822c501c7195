// Writing animation, shared by the commands that synthesize: the output options, the format
// checks, and the writers (.csv, .json, .tsv, .xml, .dat, Live Link Face CSV, .glb).
#include "tool.hpp"

#include <CLI/CLI.hpp>
#include "shared/player.hpp"

#include <coart/core/text.hpp>
#include <coart/io/json.hpp>
#include <coart/io/read.hpp>
#include <coart/io/write.hpp>
#include <coart/io/write_animation.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace coart::tool {

void add_output_options(CLI::App* cmd, OutputOptions& o) {
  cmd->add_option("--rig", o.rig, "Rig .glb for -o .glb (default: the bundled ICT FaceKit head)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--target-map", o.target_map,
                  "JSON map from the rig's morph targets (NAME, OBJECT/NAME or OBJECT/INDEX, "
                  "OBJECT as Blender or three.js names it) to curves, "
                  "weighted sums of curves, or visemes (docs/formats.md#rig-targets)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--visemes", o.visemes,
                  "oculus: write the weights of the 15 Oculus visemes (viseme_sil .. viseme_U), "
                  "the blend weights of their phones, instead of the channels; none: the "
                  "channels")
      ->check(CLI::IsMember({"none", "oculus"}))
      ->capture_default_str();
  cmd->add_option("--format", o.format,
                  "Layout: auto (by extension: .csv curves, .json curves and key weights, .tsv, "
                  ".xml and .dat Rhubarb mouth cues, .glb the rig), curves, livelink (Live Link "
                  "Face CSV), rhubarb (Rhubarb Lip Sync mouth cues: .tsv, .json, .xml or .dat)")
      ->check(CLI::IsMember({"auto", "curves", "livelink", "rhubarb"}))
      ->capture_default_str();
  cmd->add_option("--rhubarb-shapes", o.rhubarb_shapes,
                  "Rhubarb's extended mouth shapes the character has, for mouth cues: some of G, "
                  "H, X (as Rhubarb's --extendedShapes); one left out becomes a basic shape A-F; "
                  "--rhubarb-shapes \"\" for A-F only")
      ->capture_default_str();
  cmd->add_option("--head-motion", o.head_motion,
                  "Live Link Face CSV: take the head and eye rotations and the eye blendshapes "
                  "from this capture (a Live Link Face take, ARKit CSV, BEAT JSON, or a BEAT2 "
                  "SMPL-X .npz), sampled at the animation's frames; without it they are 0")
      ->check(CLI::ExistingFile);
  cmd->add_option("--dat-frame-rate", o.dat_frame_rate,
                  "Frames per second of a .dat output (Rhubarb's Moho switch data, as Rhubarb's "
                  "--datFrameRate; default 24)")
      ->check(finite_range(24.0, 100.0));
  cmd->add_flag("--dat-preston-blair", o.dat_preston_blair,
                "A .dat output names the shapes as Preston Blair does (MBP, etc, E, AI, O, U, FV, "
                "L, rest), as Rhubarb's --datUsePrestonBlair");
}

namespace {
/// The DAT options of `o` as the library takes them.
RhubarbDatOptions dat_options(const OutputOptions& o) {
  return {.frame_rate = o.dat_frame_rate > 0 ? o.dat_frame_rate : 24.0,
          .preston_blair = o.dat_preston_blair};
}
/// The library's options for `o` (its names were checked by the command line); the bundled rig
/// when a .glb is written without --rig.
AnimationWriteOptions write_options(const std::string& path, const OutputOptions& o) {
  AnimationWriteOptions w;
  w.layout = animation_layout_named(o.format).value_or(AnimationLayout::automatic);
  w.oculus_visemes = o.visemes == "oculus";
  w.rhubarb_shapes = o.rhubarb_shapes;
  w.sound_file = o.sound_file;
  w.rhubarb_dat = dat_options(o);
  w.rig = o.rig;
  w.target_map = o.target_map;
  if (w.rig.empty() && (path.empty() || animation_format(path, w) == AnimationFormat::glb))
    w.rig = default_asset("ict-mouth.glb");
  return w;
}

AnimationSource source_of(const SynthResult& r) { return {r.animation, r.phones, &r.timed_phones}; }

std::string name_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}
}  // namespace

std::string written_what(const nlohmann::json& s) {
  if (s.contains("mouth_cues"))
    return std::to_string(s["mouth_cues"].get<std::size_t>()) + " mouth cues";
  if (s.contains("visemes"))
    return std::to_string(s["visemes"]["count"].get<std::size_t>()) + " Oculus visemes";
  return std::to_string(s["channels"].get<std::size_t>()) + " channels";
}

void check_output_format(const std::string& path, const OutputOptions& o) {
  try {
    check_rhubarb_extended_shapes(o.rhubarb_shapes);
  } catch (const OptionError&) {
    throw OptionError("--rhubarb-shapes '" + o.rhubarb_shapes +
                      "': expected some of G, H and X, each at most once (empty for A-F only)");
  }
  AnimationWriteOptions w;
  w.layout = animation_layout_named(o.format).value_or(AnimationLayout::automatic);
  w.oculus_visemes = o.visemes == "oculus";
  w.rhubarb_dat = dat_options(o);
  AnimationFormat f{};
  w.target_map = o.target_map;
  try {
    f = animation_format(path, w);
  } catch (const OptionError& e) {  // named as the command line gives it
    throw OptionError("-o " + std::string(e.what()).substr(std::string_view("coart: ").size()));
  }
  if (f != AnimationFormat::live_link_csv && !o.head_motion.empty())
    throw OptionError("--head-motion: for Live Link Face CSV (--format livelink -o .csv), not " +
                      path);
  if (f != AnimationFormat::rhubarb_dat && (o.dat_frame_rate > 0 || o.dat_preston_blair))
    throw OptionError(
        std::string(o.dat_frame_rate > 0 ? "--dat-frame-rate" : "--dat-preston-blair") +
        ": for a .dat output (Rhubarb's Moho switch data), not " + path);
}

std::string animation_glb(const SynthResult& r, const OutputOptions& o) {
  const AnimatedRig rig = animation_rig(source_of(r), write_options("", o));
  std::fprintf(stderr, "coart: %s", terminal_text(rig.plan.report()).c_str());
  return rig.glb;
}

nlohmann::json write_animation(OutputSet& out, const std::string& path, const SynthResult& r,
                               const OutputOptions& o) {
  AnimationWriteOptions wo = write_options(path, o);
  std::optional<MotionTrack> head;
  if (!o.head_motion.empty()) {
    head = read_head_motion(o.head_motion);
    wo.head_motion = &*head;
  }
  const AnimationWritten w = coart::write_animation(out, path, source_of(r), wo);
  if (!w.rig_report.empty()) std::fprintf(stderr, "coart: %s", terminal_text(w.rig_report).c_str());
  if (!w.dropped_channels.empty())
    std::fprintf(stderr, "coart: note: %s: %zu channels are no Live Link Face column: %s\n",
                 printable_message(path).c_str(), w.dropped_channels.size(),
                 printable_message(name_list(w.dropped_channels)).c_str());
  return w.summary;
}

}  // namespace coart::tool
