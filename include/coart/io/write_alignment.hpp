#pragma once
/// \file write_alignment.hpp
/// Timed phones (and words) out: Praat TextGrid (long text form, read back by read_textgrid),
/// label files (`start end label` in seconds, read back by read_label_file) and JSON.
///
/// A tier is a list of LabelIntervals; gaps between intervals are written as empty (silent)
/// intervals so the TextGrid covers [0, end] without holes. An optional note becomes a point tier
/// "note" at time 0 (readers of the phone tiers skip it).
///
/// Example:
///     coart::AlignmentTiers t{phones_as_intervals(seq), words, 2.5, ""};
///     coart::write_file_atomically("take.TextGrid", coart::textgrid_text(t));

#include <coart/io/write.hpp>
#include <coart/phone/alignment.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace coart {

struct AlignmentTiers {
  std::vector<LabelInterval> phones;
  std::vector<LabelInterval> words;  ///< empty: no words tier
  double end = 0;                    ///< the end of the recording (>= the last interval's end)
  std::string note;                  ///< e.g. "phones recognized without a transcript"
};

/// A PhoneSequence's phones as intervals (labels as the sequence has them; silence as "sil").
inline std::vector<LabelInterval> phones_as_intervals(const PhoneSequence& s) {
  std::vector<LabelInterval> out;
  for (const auto& p : s.phones) out.push_back({p.start, p.end, p.label, 0});
  return out;
}

namespace detail {
inline std::string praat_quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
inline std::string praat_number(double v) {
  std::string s;
  append_number(s, v);
  return s.empty() ? "0" : s;
}
/// Intervals with their gaps filled by empty intervals, from 0 to end.
inline std::vector<LabelInterval> covering(const std::vector<LabelInterval>& iv, double end,
                                           bool silence_empty) {
  std::vector<LabelInterval> out;
  double t = 0;
  for (const auto& i : iv) {
    if (i.start > t + 1e-9) out.push_back({t, i.start, "", 0});
    LabelInterval c = i;
    c.start = std::max(c.start, t);
    if (silence_empty && (c.label == "sil" || c.label == "SIL")) c.label.clear();
    if (c.end > c.start) out.push_back(std::move(c));
    t = std::max(t, i.end);
  }
  if (end > t + 1e-9) out.push_back({t, end, "", 0});
  return out;
}
}  // namespace detail

/// The tiers as a long-form TextGrid: "words" (when present), then "phones"; silence is written
/// as an empty interval (as the Montreal Forced Aligner does).
inline std::string textgrid_text(const AlignmentTiers& t) {
  double end = t.end;
  for (const auto* tier : {&t.phones, &t.words})
    if (!tier->empty()) end = std::max(end, tier->back().end);
  std::vector<std::pair<std::string, std::vector<LabelInterval>>> tiers;
  if (!t.words.empty()) tiers.emplace_back("words", detail::covering(t.words, end, true));
  tiers.emplace_back("phones", detail::covering(t.phones, end, true));
  const std::string e = detail::praat_number(end);
  std::string s =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = " + e +
      "\ntiers? <exists>\nsize = " + std::to_string(tiers.size() + (t.note.empty() ? 0 : 1)) +
      "\nitem []:\n";
  std::size_t k = 0;
  for (const auto& [name, iv] : tiers) {
    s += "    item [" + std::to_string(++k) + "]:\n        class = \"IntervalTier\"\n";
    s += "        name = " + detail::praat_quoted(name) +
         "\n        xmin = 0\n        xmax = " + e +
         "\n        intervals: size = " + std::to_string(iv.size()) + "\n";
    for (std::size_t i = 0; i < iv.size(); ++i) {
      s += "        intervals [" + std::to_string(i + 1) +
           "]:\n            xmin = " + detail::praat_number(iv[i].start) +
           "\n            xmax = " + detail::praat_number(iv[i].end) +
           "\n            text = " + detail::praat_quoted(iv[i].label) + "\n";
    }
  }
  if (!t.note.empty()) {
    s += "    item [" + std::to_string(++k) + "]:\n        class = \"TextTier\"\n";
    s += "        name = \"note\"\n        xmin = 0\n        xmax = " + e +
         "\n        points: size = 1\n        points [1]:\n            number = 0\n"
         "            mark = " +
         detail::praat_quoted(t.note) + "\n";
  }
  return s;
}

/// The phones as a label file: `start end label` per line, seconds.
inline std::string label_file_text(const std::vector<LabelInterval>& phones) {
  std::string s;
  for (const auto& p : phones) {
    detail::append_number(s, p.start);
    s += ' ';
    detail::append_number(s, p.end);
    s += ' ' + p.label + '\n';
  }
  return s;
}

/// {"end": e, "note": n, "phones": [{"label","start","end"}...], "words": [...]}
inline nlohmann::json alignment_json(const AlignmentTiers& t) {
  auto tier = [](const std::vector<LabelInterval>& iv) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& i : iv) a.push_back({{"label", i.label}, {"start", i.start}, {"end", i.end}});
    return a;
  };
  nlohmann::json j{{"end", t.end}, {"phones", tier(t.phones)}, {"words", tier(t.words)}};
  if (!t.note.empty()) j["note"] = t.note;
  return j;
}

}  // namespace coart
