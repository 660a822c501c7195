#pragma once
/// \file key_set_json.hpp
/// Key-shape sets from JSON, for the phones of a model:
///
///     {
///       "neutral":  {"jawOpen": 0, "mouthClose": 0},       // optional: the origin (default 0)
///       "keys":     {"AA": {"jawOpen": 0.55}, "PP": {"mouthClose": 0.4, "mouthPressLeft": 0.3},
///                    "sil": {}},
///       "gain":     {"AA": 1.2},                           // optional emphasis per key
///       "overrides": [{"index": 12, "values": {"jawOpen": 0.8}, "gain": 1.5}]   // optional
///     }
///
/// A key name is a phone of the model ("AA", "sil") or a viseme class ("PP", "aa"), matched
/// exactly, then ignoring case; `phone:TH` and `class:TH` say which when a name is both (see
/// resolve_key_name in synth/key_set.hpp). A phone takes its own key, else its class's, else the
/// neutral face. Channels a key
/// leaves out take the neutral value. The channels are the model's when it has key shapes (a name
/// outside them is an error), else every name the file uses, in order of appearance. Values and
/// gains are finite, values at most max_key_value in magnitude and gains in [0, max_key_gain] (as
/// the tool's --gain). Errors name the file and the JSON
/// pointer (`/keys/AA/jawOpen`) or byte. An override's index must be within the phones it is
/// applied to (checked by synthesize).

#include <coart/core/precompiled.hpp>
#include <coart/model/model.hpp>
#include <coart/synth/key_set.hpp>

#include <string>
#include <vector>

namespace coart {

struct KeySetFile {
  KeySet key_set;
  std::vector<KeyOverride> overrides;
  std::vector<std::string> unresolved;  ///< phones that fell back to the neutral face
};

/// The largest key value and gain magnitude a file may give: larger ones would overflow the
/// blending to infinity and be written as empty cells.
inline constexpr double max_key_value = 1e6;
/// The largest gain (emphasis) a key or an override may have; a gain is never negative.
inline constexpr double max_key_gain = 100;

COART_FUNCTION KeySetFile parse_key_set_json(std::string_view text, const ModelInfo& info,
                                             const std::string& source);

COART_FUNCTION KeySetFile read_key_set_json(const std::string& path, const ModelInfo& info);

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/key_set_json.cpp>
#endif
