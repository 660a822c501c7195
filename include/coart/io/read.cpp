// The bodies of coart/io/read.hpp (core/precompiled.hpp).
#include <coart/io/read.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#undef COART_DETAIL_INSIDE

namespace coart {

COART_FUNCTION_BODY
MotionTrack read_motion(const std::string& path) {
  const auto ext = detail::extension_of(path);
  refuse_sound_file(detail::file_head(path), path, "motion capture");
  if (detail::equals_ci(ext, "json")) return read_beat_json(path);
  if (detail::equals_ci(ext, "csv")) {
    const std::string data = detail::read_file(path);
    const std::string_view head = std::string_view(data).substr(0, data.find_first_of("\r\n"));
    return is_landmark_csv_header(head) ? parse_landmarks_csv(data, path)
                                        : parse_blendshape_csv(data, path);
  }
  if (detail::equals_ci(ext, "trc")) return read_trc(path);
  if (detail::equals_ci(ext, "c3d")) return read_c3d(path);
  if (detail::equals_ci(ext, "ema") || detail::equals_ci(ext, "est")) return read_est(path);
  if (detail::equals_ci(ext, "npy")) return read_npy_motion(path);
  if (detail::equals_ci(ext, "npz"))
    throw ParseError(Location{path},
                     ".npz archives need libzip: read them with read_npz_motion "
                     "(coart/io/npz.hpp)");
  // sniff
  const std::string data = detail::read_file(path);
  if (data.size() >= 512 && static_cast<unsigned char>(data[1]) == 0x50)
    return parse_c3d(data, path);
  if (data.rfind("EST_File", 0) == 0) return parse_est(data, path);
  if (data.rfind("\x93NUMPY", 0) == 0) return parse_npy_motion(data, path);
  if (data.rfind("PathFileType", 0) == 0) return parse_trc(data, path);
  if (!data.empty() && data.find_first_not_of(" \t\r\n") != std::string::npos &&
      data[data.find_first_not_of(" \t\r\n")] == '{')
    return parse_beat_json(data, path);
  throw ParseError(
      Location{path},
      "unknown motion format (expected .json, .csv, .trc, .c3d, .ema, .est, .npy or .npz)");
}

COART_FUNCTION_BODY
PhoneSequence parse_alignment_json(std::string_view data, const std::string& path,
                                   const AlignmentOptions& options) {
  const nlohmann::json doc = detail::parse_json(data, path);
  const detail::JsonAt j(doc, path);
  const auto list = j["phones"];
  std::vector<LabelInterval> iv;
  for (std::size_t i = 0; i < list.size(); ++i)
    iv.push_back(
        {list[i]["start"].number(), list[i]["end"].number(), list[i]["label"].string(), 0});
  return to_phone_sequence(iv, path, "JSON alignment", options);
}

COART_FUNCTION_BODY
PhoneSequence read_alignment(const std::string& path, const AlignmentOptions& options) {
  const auto ext = detail::extension_of(path);
  std::string data = detail::read_file(path);
  refuse_sound_file(data, path, "timed phones",
                    "animate a recording with `coart animate`, or time its phones with `coart "
                    "align`");
  if (data.rfind("\xEF\xBB\xBF", 0) == 0) data.erase(0, 3);  // a UTF-8 byte-order mark
  if (detail::equals_ci(ext, "json")) return parse_alignment_json(data, path, options);
  const std::string head = detail::to_utf8(data.substr(0, 256 & ~std::size_t(1)), path);
  if (detail::equals_ci(ext, "textgrid") || head.find("ooTextFile") != std::string::npos) {
    TextGridOptions o;
    o.alignment = options;
    return parse_textgrid(std::move(data), path, o);
  }
  // .seg/.segs: Festival's utt.save.segs writes an ESPS label file (header, `#`, `end color
  // label`); coart's own segment dumps are `phone start end`
  const bool esps_header = data.rfind("#\n", 0) == 0 || data.rfind("#\r\n", 0) == 0 ||
                           data.find("\n#\n") != std::string::npos ||
                           data.find("\n#\r\n") != std::string::npos;
  if ((detail::equals_ci(ext, "seg") || detail::equals_ci(ext, "segs")) && !esps_header)
    return parse_festival_segments(data, path, options);
  // a label file whose first field is not a number is Festival segment output
  detail::LineCursor lines(data);
  std::string_view line;
  while (lines.next(line)) {
    const auto f = detail::split_ws(line);
    if (f.empty() || f[0] == "#") continue;
    double v;
    if (f.size() == 3 && !detail::try_parse_double(f[0], v) && detail::try_parse_double(f[1], v) &&
        detail::try_parse_double(f[2], v) && data.find("\n#") == std::string::npos)
      return parse_festival_segments(data, path, options);
    break;
  }
  LabelFileOptions o;
  o.alignment = options;
  return parse_label_file(data, path, o);
}
}  // namespace coart
