// The player of `coart preview` and of the report: an animated .glb with its speech and phones,
// played in the browser by the bundled three.js player, inline in one HTML page.
#pragma once

#include "tool.hpp"

#include <coart/phone/alignment.hpp>

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <utility>

namespace coart::tool {

/// `coart preview`.
Action add_preview(CLI::App& app);

/// What the player shows: an animated .glb, optionally its speech and phones.
struct PlayerMedia {
  std::string glb, glb_path;
  std::string audio, audio_path, audio_type;  ///< audio "" = none
  double animation_end = 0;                   ///< the last key of the .glb's animations, seconds
  double audio_duration = 0;                  ///< seconds
  std::optional<PhoneSequence> phones;
  /// The span the timeline shows, seconds (the report's: the range scored); none = all of it.
  std::optional<std::pair<double, double>> range;
};
/// Read and check the player's inputs (a .glb with an animation, audio a browser plays and
/// libsndfile reads, timed phones); "" = not given (the .glb too). Errors name the file.
PlayerMedia read_player_media(const std::string& glb_path, const std::string& audio_path,
                              const std::string& phones_path);
/// The bundled player (three.js, its GLTFLoader and the player, one script): coart-player.js of
/// the default assets' folder (COART_DATA_DIR, share/coart beside the tool, the build tree).
std::string player_script();
/// The animated rig of a synthesis as .glb bytes, as `synth -o .glb` writes it with `o` (prints
/// the rig's targeting report on stderr).
std::string animation_glb(const SynthResult& r, const OutputOptions& o);
/// The player as an HTML fragment: its element, its data (base64) and `script` inline.
std::string player_section(const PlayerMedia& m, const std::string& script);

}  // namespace coart::tool
