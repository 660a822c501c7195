// The bodies of coart/io/rhubarb.hpp (core/precompiled.hpp).
#include <coart/io/rhubarb.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#undef COART_DETAIL_INSIDE

#include <nlohmann/json.hpp>

namespace coart {

namespace detail {
/// A run of one mouth shape `s` from centisecond `a` to `b` (mouth_cues()).
struct CueRun {
  long long a, b;
  char s;
};

/// Neighbouring runs of one shape joined.
inline void merge_equal_runs(std::vector<CueRun>& runs) {
  std::vector<CueRun> out;
  for (const auto& r : runs)
    if (!out.empty() && out.back().s == r.s)
      out.back().b = r.b;
    else
      out.push_back(r);
  runs = std::move(out);
}

/// The runs of one shape per frame (`shapes` at `times`, in seconds) in centiseconds, cut at
/// `stop`.
COART_FUNCTION
std::vector<CueRun> cue_runs(std::span<const double> times, std::span<const char> shapes,
                             long long stop) {
  auto cs = [](double t) { return static_cast<long long>(std::llround(t * 100)); };
  std::vector<CueRun> runs;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const long long a = std::max(0LL, cs(times[i]));
    const long long b = std::min(stop, i + 1 < times.size() ? cs(times[i + 1]) : stop);
    if (b <= a) continue;
    if (!runs.empty() && runs.back().s == shapes[i] && runs.back().b == a)
      runs.back().b = b;
    else
      runs.push_back({a, b, shapes[i]});
  }
  return runs;
}

/// Pauses inside speech: an X shorter than 12 cs takes the shape before it, one up to 35 cs a
/// B (a C before a B).
inline void fill_speech_pauses(std::vector<CueRun>& runs) {
  // pauses inside speech
  for (std::size_t i = 1; i + 1 < runs.size(); ++i) {
    if (runs[i].s != 'X') continue;
    const long long d = runs[i].b - runs[i].a;
    if (d < 12)
      runs[i].s = runs[i - 1].s;
    else if (d <= 35)
      runs[i].s = runs[i + 1].s == 'B' ? 'C' : 'B';
  }
}

/// Runs shorter than 7 cs: a closure (A) takes the time from a neighbour that can spare it, any
/// other joins its longer neighbour.
COART_FUNCTION
void keep_min_cue_duration(std::vector<CueRun>& runs) {
  auto merge_equal = [&]() { merge_equal_runs(runs); };
  constexpr long long min_cs = 7;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const long long d = runs[i].b - runs[i].a;
      if (d >= min_cs || runs.size() == 1) continue;
      const bool first = i == 0, last = i + 1 == runs.size();
      if (runs[i].s == 'A') {  // a closure keeps its place: take time from a neighbour
        const long long need = min_cs - d;
        if (!last && runs[i + 1].b - runs[i + 1].a - need >= min_cs) {
          runs[i].b += need, runs[i + 1].a += need;
          changed = true;
          break;
        }
        if (!first && runs[i - 1].b - runs[i - 1].a - need >= min_cs) {
          runs[i].a -= need, runs[i - 1].b -= need;
          changed = true;
          break;
        }
      }
      const long long left = first ? -1 : runs[i - 1].b - runs[i - 1].a;
      const long long right = last ? -1 : runs[i + 1].b - runs[i + 1].a;
      if (right > left)
        runs[i + 1].a = runs[i].a;
      else
        runs[i - 1].b = runs[i].b;
      runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(i));
      merge_equal();
      changed = true;
      break;
    }
  }
}
}  // namespace detail

COART_FUNCTION_BODY
std::vector<MouthCue> mouth_cues(std::span<const double> times, std::span<const char> shapes,
                                 double end, std::string_view extended) {
  check_rhubarb_extended_shapes(extended);
  if (times.size() != shapes.size()) throw DimensionError("mouth cues: #times != #shapes");
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || (i > 0 && !(times[i] > times[i - 1])))
      throw OptionError("mouth cues: frame times must be finite and increase (frame " +
                        std::to_string(i) + ")");
    if (!is_rhubarb_shape(shapes[i]))
      throw OptionError(std::string("mouth cues: '") + shapes[i] + "' is not a shape A-H or X");
  }
  // centiseconds
  const long long stop = static_cast<long long>(std::llround(end * 100));
  std::vector<detail::CueRun> runs = detail::cue_runs(times, shapes, stop);
  detail::fill_speech_pauses(runs);
  detail::merge_equal_runs(runs);
  // minimum duration 7 cs
  detail::keep_min_cue_duration(runs);
  auto sec = [](long long c) { return static_cast<double>(c) / 100; };
  std::vector<MouthCue> cues;
  if (runs.empty() || runs.front().a > 0)
    cues.push_back({0, runs.empty() ? sec(stop) : sec(runs.front().a), 'X'});
  for (const auto& r : runs) cues.push_back({sec(r.a), sec(r.b), r.s});
  if (cues.back().end < sec(stop)) cues.push_back({cues.back().end, sec(stop), 'X'});
  // the character's shapes: a missing extended shape becomes its basic one, equal cues join
  std::vector<MouthCue> out;
  for (auto c : cues) {
    if (!rhubarb_has_shape(extended, c.shape)) c.shape = rhubarb_basic_shape(c.shape);
    if (!out.empty() && out.back().shape == c.shape)
      out.back().end = c.end;
    else
      out.push_back(c);
  }
  return out;
}

COART_FUNCTION_BODY
std::string mouth_cues_json(const std::vector<MouthCue>& cues, const std::string& sound_file) {
  std::string s =
      "{\n  \"metadata\": {\n    \"soundFile\": " +
      nlohmann::json(sound_file).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
      ",\n    \"duration\": " + detail::format_cs(cues.empty() ? 0 : cues.back().end) +
      "\n  },\n  \"mouthCues\": [\n";
  for (std::size_t i = 0; i < cues.size(); ++i)
    s += "    { \"start\": " + detail::format_cs(cues[i].start) +
         ", \"end\": " + detail::format_cs(cues[i].end) + ", \"value\": \"" + cues[i].shape +
         "\" }" + (i + 1 < cues.size() ? ",\n" : "\n");
  return s + "  ]\n}\n";
}

COART_FUNCTION_BODY
std::string mouth_cues_xml(const std::vector<MouthCue>& cues, const std::string& sound_file) {
  std::string file;
  for (char c : sound_file) {
    if (c == '&')
      file += "&amp;";
    else if (c == '<')
      file += "&lt;";
    else if (c == '>')
      file += "&gt;";
    else if (c == '"')
      file += "&quot;";
    else if (c == '\'')
      file += "&apos;";
    else
      file += static_cast<unsigned char>(c) < 0x20 ? '?' : c;
  }
  std::string s = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<rhubarbResult>\n  <metadata>\n";
  s += file.empty() ? "    <soundFile/>\n" : "    <soundFile>" + file + "</soundFile>\n";
  s += "    <duration>" + detail::format_cs(cues.empty() ? 0 : cues.back().end) +
       "</duration>\n  </metadata>\n  <mouthCues>\n";
  for (const auto& c : cues)
    s += "    <mouthCue start=\"" + detail::format_cs(c.start) + "\" end=\"" +
         detail::format_cs(c.end) + "\">" + c.shape + "</mouthCue>\n";
  return s + "  </mouthCues>\n</rhubarbResult>\n";
}

COART_FUNCTION_BODY
std::string mouth_cues_dat(const std::vector<MouthCue>& cues, std::string_view extended,
                           const RhubarbDatOptions& o) {
  check_rhubarb_extended_shapes(extended);
  check_rhubarb_dat_frame_rate(o.frame_rate);
  auto frame = [&](double t) {  // centiseconds, then seconds, as Rhubarb keeps time
    const double cs = static_cast<double>(std::llround(t * 100));
    return 1 + static_cast<long long>(o.frame_rate * (cs / 100));
  };
  auto name = [&](char shape) {
    return o.preston_blair ? std::string(preston_blair_name(shape)) : std::string(1, shape);
  };
  std::string s = "MohoSwitch1\n";
  long long last = 0;
  for (const auto& c : cues) {
    const long long f = frame(c.start);
    if (f == last) continue;
    s += std::to_string(f) + " " + name(c.shape) + "\n";
    last = f;
  }
  long long f = frame(cues.empty() ? 0.0 : cues.back().end);
  if (f == last) ++f;
  return s + std::to_string(f) + " " + name(rhubarb_has_shape(extended, 'X') ? 'X' : 'A') + "\n";
}

COART_FUNCTION_BODY
std::vector<MouthCue> parse_mouth_cues(std::string_view text, const std::string& source) {
  std::vector<MouthCue> cues;
  const auto body = detail::trim(text);
  if (!body.empty() && body.front() == '{') {
    const nlohmann::json j = detail::parse_json(text, source);
    const detail::JsonAt root(j, source);
    const auto list = root["mouthCues"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto c = list[i];
      const std::string v = c["value"].string();
      if (v.size() != 1 || !is_rhubarb_shape(v[0]))
        c["value"].fail("expected a shape A-H or X, found '" + v + "'");
      MouthCue m{c["start"].number(), c["end"].number(), v[0]};
      if (!(m.end > m.start) || (!cues.empty() && std::abs(m.start - cues.back().end) > 1e-9))
        c.fail("a cue must start where the previous one ended and end after it starts");
      cues.push_back(m);
    }
    return cues;
  }
  detail::LineCursor lines(text);
  std::string_view line;
  std::vector<std::pair<double, char>> rows;
  while (lines.next(line)) {
    if (detail::trim(line).empty()) continue;
    const Location where = Location::at_line(source, lines.line());
    const auto f = detail::split(detail::trim(line), "\t", true);
    if (f.size() != 2)
      throw ParseError(where, "expected 'TIME<TAB>SHAPE', found " + detail::quoted(line));
    const double t = detail::parse_double(detail::trim(f[0]), where, "a time in seconds");
    const auto shape = detail::trim(f[1]);
    if (shape.size() != 1 || !is_rhubarb_shape(shape[0]))
      throw ParseError(where, "expected a shape A-H or X, found " + detail::quoted(shape));
    if (!rows.empty() && !(t > rows.back().first))
      throw ParseError(where, "time " + detail::format_number(t) + " does not come after " +
                                  detail::format_number(rows.back().first));
    rows.emplace_back(t, shape[0]);
  }
  for (std::size_t i = 0; i + 1 < rows.size(); ++i)
    cues.push_back({rows[i].first, rows[i + 1].first, rows[i].second});
  return cues;
}

COART_FUNCTION_BODY
std::vector<MouthCue> read_mouth_cues(const std::string& path) {
  return parse_mouth_cues(detail::read_file(path), path);
}
}  // namespace coart
