#pragma once
/// \file beat_json.hpp
/// BEAT JSON -> MotionTrack: `{"names": [...], "frames": [{"weights": [...], "time": t, ...}]}`
/// (ARKit blendshape weights as BEAT v0.2.1 ships them). The file is streamed through
/// nlohmann_json's SAX interface, so a take of tens of megabytes is never held as a DOM.
/// Other keys (`rotation`, ...) are skipped.
///
/// Example:
///     auto track = coart::read_beat_json("26_reamey_0_103_103_head.json");   // 3059 x 51, 60 fps

#include <coart/core/motion_track.hpp>
#include <coart/core/precompiled.hpp>

#include <string>
#include <vector>

namespace coart {

/// Parse BEAT JSON text in memory; `source` names it in errors.
COART_FUNCTION MotionTrack parse_beat_json(std::string_view text, const std::string& source);

/// Stream a BEAT JSON file.
COART_FUNCTION MotionTrack read_beat_json(const std::string& path);

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/beat_json.cpp>
#endif
