#pragma once
/// \file csv_frames.hpp
/// Private to the CSV motion readers (blendshape_csv.hpp, landmarks_csv.hpp): a CSV file of one
/// header row and then one frame a row, read the way both read it. The header row's cells (a
/// UTF-8 BOM skipped, an empty file refused), then every non-blank row checked for the header's
/// number of cells, its time and values taken by the reader's own function, the times checked
/// to increase, and the values made the track's matrix, its rate set and the track validated.
///
/// Example (in a reader):
///     detail::CsvFrames csv(text, source);
///     ... find the columns in csv.header(), name t.channels ...
///     csv.read(t, 0, [&](const auto& cells, const Location& where, std::vector<double>& v) {
///       v.push_back(...);                      // t.channels.size() values
///       return time;                           // seconds
///     });

#include <coart/core/motion_track.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <string>
#include <string_view>
#include <vector>

namespace coart::detail {

class CsvFrames {
 public:
  /// The header row of `text` (`source` names it in errors); ParseError when there is none.
  CsvFrames(std::string_view text, const std::string& source)
      : lines_(strip_bom(text)), source_(source) {
    std::string_view line;
    if (!lines_.next(line) || trim(line).empty())
      throw ParseError(Location::at_line(source, 1), "empty file: expected a CSV header row");
    header_ = split(trim(line), ",", true);
  }
  /// The header row's cells as written (not trimmed).
  const std::vector<std::string_view>& header() const { return header_; }

  /// Read the frames into `t` (its channels named already): `row(cells, where, values)` appends
  /// the frame's t.channels.size() values to `values` and returns its time in seconds. Then
  /// t.times and t.values are set, t.rate is `rate` (estimated from the times when 0), and t is
  /// validated. ParseError naming the line for a row of another number of cells, and for a time
  /// that does not come after the one before.
  template <class Row>
  void read(MotionTrack& t, double rate, Row&& row) {
    std::vector<double> values;
    std::string_view line;
    while (lines_.next(line)) {
      const auto trimmed = trim(line);
      if (trimmed.empty()) continue;
      const Location where = Location::at_line(source_, lines_.line());
      const auto cells = split(trimmed, ",", true);
      if (cells.size() != header_.size())
        throw ParseError(where, "expected " + std::to_string(header_.size()) + " fields, found " +
                                    std::to_string(cells.size()));
      const double time = row(cells, where, values);
      if (!t.times.empty() && !(time > t.times.back()))
        throw ParseError(where, "time " + format_number(time) + " does not come after " +
                                    format_number(t.times.back()));
      t.times.push_back(time);
    }
    t.values =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            values.data(), static_cast<Eigen::Index>(t.times.size()),
            static_cast<Eigen::Index>(t.channels.size()));
    t.rate = rate > 0 ? rate : MotionTrack::estimate_rate(t.times);
    t.validate();
  }

 private:
  static std::string_view strip_bom(std::string_view text) {
    if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    return text;
  }
  LineCursor lines_;
  std::string source_;
  std::vector<std::string_view> header_;
};

}  // namespace coart::detail
