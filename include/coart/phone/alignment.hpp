#pragma once
/// \file alignment.hpp
/// PhoneSequence: timed phones (label, start, end, phone id), what every alignment reader and TTS
/// front end produces and what learning and synthesis consume.
///
/// Readers first produce raw LabelIntervals (as the file says them); to_phone_sequence() then
/// checks the times (finite, start <= end, no overlap, not going backwards), maps the labels
/// through a PhoneSet (stress digits stripped, aliases, MOCHA dialect detected), and reports
/// unknown labels by the policy: an error naming the file and line by default.
///
/// Example:
///     auto seq = coart::read_alignment("take.TextGrid");     // coart/io/read.hpp
///     for (const auto& p : seq.phones) std::printf("%s %.2f\n", p.label.c_str(), p.mid());

#include <coart/core/error.hpp>
#include <coart/phone/phone_set.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace coart {

/// One interval as a file states it, with where it was stated (for errors).
struct LabelInterval {
  double start = 0, end = 0;
  std::string label;
  std::size_t line = 0;  ///< 1-based line in the source; 0 when unknown
};

/// A phone with its times in seconds.
struct TimedPhone {
  PhoneId id = 0;
  double start = 0, end = 0;
  std::string label;  ///< the label as the file wrote it
  double mid() const { return 0.5 * (start + end); }
  double duration() const { return end - start; }
};

struct PhoneSequence {
  std::vector<TimedPhone> phones;
  std::string source;  ///< the file it came from
  std::string format;  ///< "TextGrid (long)", "label file (seconds)", ...
  LabelDialect dialect = LabelDialect::arpabet;
  std::vector<std::string> unknown_labels;  ///< distinct labels mapped by a fallback policy

  std::size_t size() const { return phones.size(); }
  bool empty() const { return phones.empty(); }
  double start() const { return phones.empty() ? 0 : phones.front().start; }
  double end() const { return phones.empty() ? 0 : phones.back().end; }
};

struct AlignmentOptions {
  const PhoneSet* phone_set = nullptr;  ///< nullptr = PhoneSet::arpabet()
  UnknownLabelPolicy unknown{};         ///< default: error
  LabelDialect dialect = LabelDialect::automatic;
  double tolerance = 1e-6;  ///< seconds of overlap tolerated between neighbours
};

/// Check and map raw intervals. Throws ParseError (bad times) or UnknownLabelError, naming
/// `source` and the interval's line.
inline PhoneSequence to_phone_sequence(const std::vector<LabelInterval>& intervals,
                                       std::string source, std::string format,
                                       const AlignmentOptions& options = {}) {
  const PhoneSet& ps = options.phone_set ? *options.phone_set : PhoneSet::arpabet();
  PhoneSequence seq;
  seq.source = std::move(source);
  seq.format = std::move(format);
  seq.dialect = options.dialect;
  if (seq.dialect == LabelDialect::automatic) {
    std::vector<std::string> labels;
    labels.reserve(intervals.size());
    for (const auto& iv : intervals) labels.push_back(iv.label);
    seq.dialect = ps.detect_dialect(labels);
  }
  seq.phones.reserve(intervals.size());
  double prev_end = -INFINITY;
  for (const auto& iv : intervals) {
    const Location where = Location::at_line(seq.source, iv.line);
    if (!std::isfinite(iv.start) || !std::isfinite(iv.end))
      throw ParseError(where, "interval times must be finite numbers");
    if (iv.start < 0)
      throw ParseError(where, "interval starts before 0 s (" + std::to_string(iv.start) + ")");
    if (iv.end < iv.start)
      throw ParseError(where, "interval ends (" + std::to_string(iv.end) +
                                  " s) before it starts (" + std::to_string(iv.start) + " s)");
    if (iv.start < prev_end - options.tolerance)
      throw ParseError(where, "interval starts at " + std::to_string(iv.start) +
                                  " s, before the previous one ends (" + std::to_string(prev_end) +
                                  " s): intervals overlap or go backwards");
    prev_end = iv.end;
    if (iv.end == iv.start) continue;  // zero-length intervals carry no frames
    TimedPhone p;
    p.start = iv.start;
    p.end = iv.end;
    p.label = iv.label;
    const auto id = ps.find(iv.label, seq.dialect);
    if (id) {
      p.id = *id;
    } else {
      p.id = ps.map(iv.label, where, options.unknown, seq.dialect);  // throws by default
      bool seen = false;
      for (const auto& u : seq.unknown_labels) seen = seen || u == iv.label;
      if (!seen) seq.unknown_labels.push_back(iv.label);
    }
    seq.phones.push_back(std::move(p));
  }
  return seq;
}

}  // namespace coart
