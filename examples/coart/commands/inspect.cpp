// coart inspect FILE... [--json]: what a file holds, before learning from it.
#include "tool.hpp"

#include <CLI/CLI.hpp>

#include <coart/core/text.hpp>
#include <coart/io/head_rotations.hpp>
#include <coart/io/json.hpp>

#include <coart/io/obj_blendshapes.hpp>
#include <coart/io/read.hpp>
#include <coart/prep/landmark_normalize.hpp>
#ifdef COART_HAVE_NPZ
#include <coart/io/npz.hpp>
#endif

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

namespace coart::tool {

namespace {

nlohmann::json inspect_motion(const std::string& path, bool raw_landmarks) {
  LandmarkNormalizeResult head;
  const MotionTrack t = read_motion_file(path, raw_landmarks, &head);
  nlohmann::json j = {{"file", path},
                      {"kind", "motion"},
                      {"format", t.format},
                      {"frames", t.frames()},
                      {"rate", t.rate},
                      {"duration", t.duration()},
                      {"start", t.times.empty() ? 0.0 : t.times.front()},
                      {"channel_count", t.channel_count()},
                      {"channels", t.channels},
                      {"missing_values", t.missing_count()}};
  if (head.frames_fitted > 0)
    j["head_motion_removed"] = {{"frames", head.frames_fitted},
                                {"rotation_max_deg", head.rotation_max_deg},
                                {"scale_min", head.scale_min},
                                {"scale_max", head.scale_max},
                                {"skull_motion_rms", head.skull_motion_rms},
                                {"residual_rms", head.residual_rms}};
  return j;
}

nlohmann::json inspect_alignment(const std::string& path) {
  AlignmentOptions options;
  options.unknown = UnknownLabelPolicy::map_to(PhoneSet::silence());
  const PhoneSequence seq = read_alignment(path, options);
  std::set<std::string> distinct;
  for (const auto& p : seq.phones) distinct.insert(std::string(PhoneSet::arpabet().name(p.id)));
  return {
      {"file", path},
      {"kind", "alignment"},
      {"format", seq.format},
      {"dialect", seq.dialect == LabelDialect::mocha ? "mocha" : "arpabet"},
      {"phones", seq.size()},
      {"start", seq.start()},
      {"end", seq.end()},
      {"duration", seq.end() - seq.start()},
      {"first", seq.empty() ? nlohmann::json(nullptr)
                            : nlohmann::json{{"phone", PhoneSet::arpabet().name(seq.phones[0].id)},
                                             {"label", seq.phones[0].label},
                                             {"start", seq.phones[0].start},
                                             {"end", seq.phones[0].end}}},
      {"distinct_phones", distinct.size()},
      {"unknown_labels", seq.unknown_labels}};
}

nlohmann::json inspect_mesh(const std::string& path) {
  const ObjMesh m = read_obj_mesh(path);
  return {{"file", path},
          {"kind", "mesh"},
          {"format", "OBJ"},
          {"vertices", m.positions.rows()},
          {"triangles", m.triangles.rows()}};
}

/// A string from a file as the terminal shows it: control bytes as \xNN, a long one elided.
std::string shown(const nlohmann::json& s) { return printable_message(s.get<std::string>()); }

/// Whether a .json file is an alignment as `coart align -o .json` writes it (its "phones" near
/// the start) rather than BEAT motion (its "names" first).
bool is_alignment_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const auto phones = head.find("\"phones\""), names = head.find("\"names\"");
  return phones != std::string::npos && (names == std::string::npos || phones < names);
}

void print_text(const nlohmann::json& j) {
  std::printf("%s\n", shown(j["file"]).c_str());
  std::printf("  kind      %s (%s)\n", j["kind"].get<std::string>().c_str(),
              shown(j["format"]).c_str());
  if (j["kind"] == "motion") {
    std::printf("  frames    %lld at %.6g fps, %.3f s\n", j["frames"].get<long long>(),
                j["rate"].get<double>(), j["duration"].get<double>());
    std::string names;
    for (const auto& c : j["channels"]) names += (names.empty() ? "" : " ") + shown(c);
    if (names.size() > 200) names = names.substr(0, 200) + " ...";
    std::printf("  channels  %lld: %s\n", j["channel_count"].get<long long>(), names.c_str());
    if (j["missing_values"].get<long long>() > 0)
      std::printf("  missing   %lld values\n", j["missing_values"].get<long long>());
    if (j.contains("head_motion_removed")) {
      const auto& h = j["head_motion_removed"];
      std::printf(
          "  head      motion removed from %lld frames: rotation up to %.1f deg, scale "
          "%.3f-%.3f, skull points moved %.2f units RMS (fit residual %.2f; 100 units "
          "= the outer eye corners' distance)\n",
          h["frames"].get<long long>(), h["rotation_max_deg"].get<double>(),
          h["scale_min"].get<double>(), h["scale_max"].get<double>(),
          h["skull_motion_rms"].get<double>(), h["residual_rms"].get<double>());
    }
  } else if (j["kind"] == "alignment") {
    std::printf("  phones    %zu (%zu distinct, %s labels), %.3f-%.3f s\n",
                j["phones"].get<std::size_t>(), j["distinct_phones"].get<std::size_t>(),
                j["dialect"].get<std::string>().c_str(), j["start"].get<double>(),
                j["end"].get<double>());
    if (!j["first"].is_null())
      std::printf("  first     %s (label '%s') %.2f-%.2f s\n",
                  j["first"]["phone"].get<std::string>().c_str(),
                  shown(j["first"]["label"]).c_str(), j["first"]["start"].get<double>(),
                  j["first"]["end"].get<double>());
    std::string unknown;
    for (const auto& u : j["unknown_labels"]) unknown += " '" + shown(u) + "'";
    unknown = printable_message(unknown);
    std::printf("  unknown   %s\n", unknown.empty() ? "none" : unknown.c_str() + 1);
  } else {
    std::printf("  mesh      %lld vertices, %lld triangles\n", j["vertices"].get<long long>(),
                j["triangles"].get<long long>());
  }
}

}  // namespace

Action add_inspect(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "inspect", "Report what motion, alignment and mesh files hold (check them before learning)");
  auto files = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("files", *files,
                  "Motion (.json .csv .trc .c3d .ema .est .npy .npz), alignment (.TextGrid .lab "
                  "...) or .obj "
                  "files")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", *json, "Print one JSON array, one object per file");
  auto raw = std::make_shared<bool>(false);
  add_raw_landmarks(cmd, *raw);
  return [cmd, files, json, raw]() {
    if (!cmd->parsed()) return -1;
    nlohmann::json all = nlohmann::json::array();
    int status = 0;
    for (const auto& f : *files) {
      try {
        nlohmann::json j;
        const auto ext = extension_of(f);
        if (equals_ci(ext, "obj"))
          j = inspect_mesh(f);
        else if (file_kind(f) == FileKind::alignment ||
                 (equals_ci(ext, "json") && is_alignment_json(f)))
          j = inspect_alignment(f);
        else
          j = inspect_motion(f, *raw);
        if (*json)
          all.push_back(j);
        else
          print_text(j);
      } catch (const Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        if (*json) all.push_back({{"file", f}, {"error", e.what()}});
        status = 1;
      }
    }
    if (*json) std::cout << dump_json(all, 2) << "\n";
    return status;
  };
}

}  // namespace coart::tool
