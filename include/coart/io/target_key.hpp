#pragma once
/// \file target_key.hpp
/// target_key(): a blendshape or morph target name reduced for matching, so that the spellings
/// of ARKit names that rigs and tools use (`mouthSmile_L`, `MouthSmileLeft`, `mouth_smile_left`,
/// `blendShape1.mouthSmileLeft`) compare equal.
///
///     coart::target_key("mouthSmile_L") == coart::target_key("MouthSmileLeft");  // true

#include <cctype>
#include <string>
#include <string_view>

namespace coart {

/// A target or curve name reduced for matching: the part after the last '.' (unless that is a
/// side, `.L`), lower case, without `_ - . ` and spaces, a final separated `L`/`R` read as
/// left/right, and the viseme spellings `viseme_ih/oh/ou` read as `viseme_I/O/U`.
/// `mouthSmile_L`, `MouthSmileLeft`, `mouth_smile_left` -> "mouthsmileleft".
inline std::string target_key(std::string_view name) {
  auto is_sep = [](char c) { return c == '_' || c == '-' || c == '.' || c == ' '; };
  auto is_side = [](char c) { return c == 'L' || c == 'l' || c == 'R' || c == 'r'; };
  if (const auto dot = name.rfind('.'); dot != std::string_view::npos && dot + 1 < name.size() &&
                                        !(dot + 2 == name.size() && is_side(name[dot + 1])))
    name.remove_prefix(dot + 1);
  std::string side;
  if (name.size() >= 3 && is_sep(name[name.size() - 2]) && is_side(name.back())) {
    side = (name.back() == 'L' || name.back() == 'l') ? "left" : "right";
    name.remove_suffix(2);
  }
  std::string k;
  for (char c : name)
    if (!is_sep(c)) k += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  k += side;
  if (k.rfind("viseme", 0) == 0) {
    const std::string v = k.substr(6);
    if (v == "ih") k = "visemei";
    if (v == "oh") k = "visemeo";
    if (v == "ou") k = "visemeu";
  }
  return k;
}

}  // namespace coart
