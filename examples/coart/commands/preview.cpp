// coart preview: one self-contained HTML page that plays a .glb's morph-target animation with its
// speech: the rig, the glb and the audio (base64) and the player (three.js bundled) all inline.
#include "shared/player.hpp"
#include "tool.hpp"

#include <CLI/CLI.hpp>

#include <coart/core/text.hpp>
#include <coart/io/json.hpp>

#include <coart/audio/read_audio.hpp>
#include <coart/io/gltf.hpp>
#include <coart/io/read.hpp>
#include <coart/io/write.hpp>
#include <coart/version.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace coart::tool {

namespace {
std::string base64(std::string_view bytes) {
  static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  auto at = [&](std::size_t k) { return static_cast<unsigned char>(bytes[k]); };
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (at(i) << 16) | (at(i + 1) << 8) | at(i + 2);
    for (int s = 18; s >= 0; s -= 6) out += table[(v >> s) & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = at(i) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (at(i) << 16) | (at(i + 1) << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

/// JSON text safe inside <script>...</script>: `<`, `>` and `&` (which JSON has only inside
/// strings) as \u003c, \u003e and \u0026, the same strings, so no `</script` or `<!--` from an
/// input ends or hides the rest of the page.
std::string script_safe(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s)
    o += c == '<' ? "\\u003c" : c == '>' ? "\\u003e" : c == '&' ? "\\u0026" : std::string(1, c);
  return o;
}

}  // namespace

PlayerMedia read_player_media(const std::string& glb_path, const std::string& audio_path,
                              const std::string& phones_path) {
  PlayerMedia m;
  if (!glb_path.empty()) {
    m.glb = read_file(glb_path);
    m.glb_path = glb_path;
    const Glb g = parse_glb(m.glb, glb_path);
    const JsonAt j(g.doc, glb_path);
    if (!j.has("animations") || j["animations"].size() == 0)
      throw ParseError(Location{glb_path},
                       "has no animation to play (write one with coart synth -o OUT.glb)");
    bool morphs = false;
    if (j.has("meshes"))
      for (std::size_t i = 0; i < j["meshes"].size(); ++i)
        if (j["meshes"][i].has("primitives"))
          for (std::size_t k = 0; k < j["meshes"][i]["primitives"].size(); ++k)
            morphs = morphs || j["meshes"][i]["primitives"][k].has("targets");
    if (!morphs) throw ParseError(Location{glb_path}, "has no mesh with morph targets");
    for (std::size_t a = 0; a < j["animations"].size(); ++a) {  // inputs carry their max
      const auto anim = j["animations"][a];
      if (anim.has("extras") && anim["extras"].has("phones")) {  // the player shows them
        const auto phones = anim["extras"]["phones"];
        for (std::size_t k = 0; k < phones.size(); ++k) {
          const auto p = phones[k];
          if (!p.is_array() || p.size() != 3) p.fail("expected a phone [start, end, label]");
          if (!(p[0].number() <= p[1].number())) p.fail("a phone that ends before it starts");
          p[2].string();
        }
      }
      const auto samplers = anim["samplers"];
      for (std::size_t k = 0; k < samplers.size(); ++k) {
        const auto input = j["accessors"][samplers[k]["input"].index()];
        if (input.has("max") && input["max"].size() > 0)
          m.animation_end = std::max(m.animation_end, input["max"][0].number());
      }
    }
    for (const char* key : {"buffers", "images"})
      if (j.has(key))
        for (std::size_t i = 0; i < j[key].size(); ++i)
          if (j[key][i].has("uri") && j[key][i]["uri"].string().rfind("data:", 0) != 0)
            throw ParseError(
                Location{glb_path},
                std::string(key) + "[" + std::to_string(i) +
                    "] is an external file: the page holds a self-contained .glb only");
  }
  if (!audio_path.empty()) {
    const std::string ext = lower_extension(audio_path);
    if (ext == ".wav")
      m.audio_type = "audio/wav";
    else if (ext == ".flac")
      m.audio_type = "audio/flac";
    else if (ext == ".ogg" || ext == ".oga")
      m.audio_type = "audio/ogg";
    else
      throw OptionError("--wav " + audio_path +
                        ": expected a .wav, .flac or .ogg file (what browsers play)");
    m.audio = read_file(audio_path);
    AudioOptions o;
    o.rate = 0;  // only read it: it goes into the page as it is
    o.silence_peak = -1;
    m.audio_duration = read_audio(audio_path, o).duration();
    m.audio_path = audio_path;
  }
  if (!phones_path.empty()) {
    AlignmentOptions o;
    o.unknown = UnknownLabelPolicy::map_to(PhoneSet::arpabet().silence());  // shown as written
    m.phones = read_alignment(phones_path, o);
  }
  return m;
}

std::string player_script() {
  std::string path;
  try {
    path = default_asset("coart-player.js");
  } catch (const OptionError& e) {  // say what is missing, and how to get it
    const std::string what = e.what();
    const auto from = what.find("(looked in "), to = what.find("):", from);
    throw OptionError("no player: coart-player.js is not installed " +
                      (from == std::string::npos || to == std::string::npos
                           ? std::string()
                           : what.substr(from, to - from + 1) + " ") +
                      "(it is built with three.js and esbuild, which scripts/setup installs); set "
                      "COART_DATA_DIR to the folder that holds it");
  }
  std::string js = read_file(path);
  if (js.find("</script") != std::string::npos)
    throw ParseError(Location{path}, "holds '</script': it cannot be inlined into a page");
  return js;
}

std::string player_section(const PlayerMedia& m, const std::string& script) {
  nlohmann::json data = {{"glb", base64(m.glb)},
                         {"name", std::filesystem::path(m.glb_path).filename().string()}};
  data["audio"] = m.audio_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(base64(m.audio));
  data["audioType"] = m.audio_type;
  if (m.phones) {
    nlohmann::json phones = nlohmann::json::array();
    for (const auto& p : m.phones->phones) phones.push_back({p.start, p.end, p.label});
    data["phones"] = std::move(phones);
  } else {
    data["phones"] = nullptr;
  }
  if (m.range) data["range"] = {m.range->first, m.range->second};
  return "<div id=\"coart-player\"></div>\n<script type=\"application/json\" id=\"coart-data\">" +
         script_safe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)) +
         "</script>\n<script>" + script + "</script>\n";
}

Action add_preview(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "preview", "One self-contained HTML page that plays a .glb's animation with its speech");
  auto in = std::make_shared<std::string>();
  auto wav = std::make_shared<std::string>();
  auto phones = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("glb", *in, "The animated rig (.glb, as coart synth, say and animate write it)")
      ->required();
  cmd->add_option("--wav", *wav, "The speech to play with it (.wav, .flac or .ogg)");
  cmd->add_option("--phones", *phones,
                  "Timed phones to show (TextGrid, label file, or coart align's JSON)");
  cmd->add_option("-o,--output", *out, "The .html to write")->required();
  return [=]() {
    if (!cmd->parsed()) return -1;
    if (lower_extension(*out) != ".html" && lower_extension(*out) != ".htm")
      throw OptionError("-o " + *out + ": the preview is written as .html");
    check_outputs_distinct({*in, *wav, *phones}, {*out});
    const PlayerMedia m = read_player_media(*in, *wav, *phones);
    const std::string script = player_script();
    if (!m.audio_path.empty() && m.animation_end > 0 &&
        std::abs(m.animation_end - m.audio_duration) > 0.5)
      std::fprintf(stderr, "coart: note: the animation lasts %.2f s, %s %.2f s\n", m.animation_end,
                   m.audio_path.c_str(), m.audio_duration);
    const std::string name = std::filesystem::path(*in).filename().string();
    std::string page =
        "<!doctype html>\n<html><head><meta charset=\"utf-8\">"
        "<meta name=\"viewport\" content=\"width=device-width\">"
        "<meta name=\"generator\" content=\"coart " +
        std::string(version_string) + "\"><title>" + html_escape(name) +
        " - coart preview</title><style>body{font-family:sans-serif;margin:16px}"
        "h1{font-size:16px;font-weight:normal;margin:0 0 8px}</style></head><body>\n<h1>" +
        html_escape(name) + (m.audio_path.empty() ? "" : " with " + html_escape(m.audio_path)) +
        "</h1>\n" + player_section(m, script) + "</body></html>\n";
    write_file_atomically(*out, page);
    std::printf("wrote %s (%zu kB)\n", out->c_str(), page.size() / 1024);
    return 0;
  };
}

}  // namespace coart::tool
