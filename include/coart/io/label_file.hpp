#pragma once
/// \file label_file.hpp
/// Label files -> PhoneSequence, in the three layouts aligners and corpora write:
///  - seconds:  `start end label` per line (MOCHA-TIMIT, BEAT, MFA .lab exports);
///  - HTK:      `start end label` in 100 ns units (integers);
///  - ESPS / Festival / xwaves: header lines, a line `#`, then `end color label` per line, each
///    interval starting where the previous one ended.
/// The layout is detected (a `#` line: ESPS; all-integer times ending past 10^4: HTK; else
/// seconds) or given. Extra columns after the label (HTK scores) are ignored.
///
/// Example:
///     auto seq = coart::read_label_file("fsew0_001.lab");

#include <coart/phone/alignment.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <string>
#include <vector>

namespace coart {

enum class LabelLayout { automatic, seconds, htk, esps };

struct LabelFileOptions {
  LabelLayout layout = LabelLayout::automatic;
  AlignmentOptions alignment{};
};

inline PhoneSequence parse_label_file(std::string_view text, const std::string& source,
                                      const LabelFileOptions& options = {}) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte-order mark
  struct Row {
    std::vector<std::string_view> f;
    std::size_t line;
  };
  std::vector<Row> rows;
  bool esps = false;
  {
    detail::LineCursor lines(text);
    std::string_view line;
    std::vector<Row> header_rows;
    while (lines.next(line)) {
      const auto t = detail::trim(line);
      if (t == "#") {
        if (esps)  // would drop every interval before it
          throw ParseError(Location::at_line(source, lines.line()), "a second '#' header line");
        esps = true;
        header_rows.clear();
        rows.clear();
        continue;
      }
      if (t.empty()) continue;
      rows.push_back({detail::split_ws(t), lines.line()});
    }
  }
  LabelLayout layout = options.layout;
  if (layout == LabelLayout::automatic) {
    if (esps) {
      layout = LabelLayout::esps;
    } else {
      bool all_int = !rows.empty();
      double max_end = 0;
      for (const auto& r : rows) {
        for (std::size_t k = 0; k < 2 && k < r.f.size(); ++k)
          all_int = all_int && r.f[k].find_first_not_of("0123456789") == std::string_view::npos;
        double e;
        if (r.f.size() >= 2 && detail::try_parse_double(r.f[1], e)) max_end = std::max(max_end, e);
      }
      layout = all_int && max_end > 1e4 ? LabelLayout::htk : LabelLayout::seconds;
    }
  }
  if (layout == LabelLayout::esps && !esps)
    throw ParseError(Location{source}, "ESPS label file without its '#' header line");

  std::vector<LabelInterval> intervals;
  intervals.reserve(rows.size());
  double prev_end = 0;
  for (const auto& r : rows) {
    const Location where = Location::at_line(source, r.line);
    LabelInterval iv;
    iv.line = r.line;
    if (layout == LabelLayout::esps) {
      if (r.f.size() < 2)
        throw ParseError(where, "expected 'end color label', found " + detail::quoted(r.f[0]));
      iv.start = prev_end;
      iv.end = detail::parse_double(r.f[0], where, "an end time in seconds");
      iv.label = r.f.size() >= 3 ? std::string(r.f[2]) : std::string();
      prev_end = iv.end;
    } else {
      if (r.f.size() < 3) {  // a missing label is not silence
        const std::string_view fields(
            r.f.front().data(),
            static_cast<std::size_t>(r.f.back().data() + r.f.back().size() - r.f.front().data()));
        throw ParseError(where, "expected 'start end label', found " + detail::quoted(fields));
      }
      const double scale = layout == LabelLayout::htk ? 1e-7 : 1.0;
      iv.start = scale * detail::parse_double(r.f[0], where, "a start time");
      iv.end = scale * detail::parse_double(r.f[1], where, "an end time");
      iv.label = r.f.size() >= 3 ? std::string(r.f[2]) : std::string();
    }
    intervals.push_back(std::move(iv));
  }
  const char* name = layout == LabelLayout::esps  ? "ESPS/Festival label file"
                     : layout == LabelLayout::htk ? "HTK label file (100 ns units)"
                                                  : "label file (seconds)";
  return to_phone_sequence(intervals, source, name, options.alignment);
}

inline PhoneSequence read_label_file(const std::string& path,
                                     const LabelFileOptions& options = {}) {
  return parse_label_file(detail::read_file(path), path, options);
}

/// Festival segment output: `phone<TAB>start<TAB>end` per line (seconds), as coart's Festival
/// script writes it (`coart say`). Lines starting with `;` are comments.
inline PhoneSequence parse_festival_segments(std::string_view text, const std::string& source,
                                             const AlignmentOptions& options = {}) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte-order mark
  std::vector<LabelInterval> intervals;
  detail::LineCursor lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const auto t = detail::trim(line);
    if (t.empty() || t.front() == ';') continue;
    const auto f = detail::split_ws(t);
    const Location where = Location::at_line(source, lines.line());
    if (f.size() != 3)
      throw ParseError(where, "expected 'phone start end', found " + detail::quoted(t));
    LabelInterval iv;
    iv.line = lines.line();
    iv.label = std::string(f[0]);
    iv.start = detail::parse_double(f[1], where, "a start time");
    iv.end = detail::parse_double(f[2], where, "an end time");
    intervals.push_back(std::move(iv));
  }
  return to_phone_sequence(intervals, source, "Festival segments", options);
}

inline PhoneSequence read_festival_segments(const std::string& path,
                                            const AlignmentOptions& options = {}) {
  return parse_festival_segments(detail::read_file(path), path, options);
}

}  // namespace coart
