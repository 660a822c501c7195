// The bodies of coart/io/textgrid.hpp (core/precompiled.hpp).
#include <coart/io/textgrid.hpp>

#include <cctype>
#include <string_view>

namespace coart {

namespace detail {

struct PraatToken {
  enum Kind { number, string, flag, word } kind;  // word: a bare word where a value belongs
  std::string text;  // number text, string contents (unescaped), or flag name
  std::size_t line;
};

/// Tokens of Praat's text serialization. Decorations (identifiers, '=', ':', '[i]') are skipped.
COART_FUNCTION
std::vector<PraatToken> praat_tokens(std::string_view s, const std::string& source) {
  std::vector<PraatToken> out;
  std::size_t i = 0, line = 1;
  bool after_equals = false;  // in the long form a value follows '='
  while (i < s.size()) {
    const char c = s[i];
    if (c == '=') {
      after_equals = true;
      ++i;
      continue;
    }
    if (c != ' ' && c != '\t' && c != '\r' && !std::isalpha(static_cast<unsigned char>(c)))
      after_equals = false;
    if (c == '\n') {
      ++line, ++i;
    } else if (c == '"') {
      const std::size_t start_line = line;
      std::string text;
      ++i;
      for (;;) {
        if (i >= s.size())
          throw ParseError(Location::at_line(source, start_line), "unterminated string");
        if (s[i] == '"') {
          if (i + 1 < s.size() && s[i + 1] == '"') {
            text += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        if (s[i] == '\n') ++line;
        text += s[i++];
      }
      out.push_back({PraatToken::string, std::move(text), start_line});
    } else if (c == '<') {
      const auto e = s.find('>', i);
      if (e == std::string_view::npos)
        throw ParseError(Location::at_line(source, line), "unterminated <flag>");
      out.push_back({PraatToken::flag, std::string(s.substr(i + 1, e - i - 1)), line});
      i = e + 1;
    } else if (c == '[') {
      const auto e = s.find_first_of("]\n", i);
      if (e == std::string_view::npos || s[e] != ']')
        throw ParseError(Location::at_line(source, line), "unterminated [index]");
      i = e + 1;
    } else if (c == '!') {  // comment to the end of the line
      while (i < s.size() && s[i] != '\n') ++i;
    } else if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.') {
      const auto b = i;
      while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '.' ||
                              s[i] == '-' || s[i] == '+'))
        ++i;
      out.push_back({PraatToken::number, std::string(s.substr(b, i - b)), line});
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const auto b = i;
      while (i < s.size() &&
             (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_' || s[i] == '?'))
        ++i;
      if (after_equals) out.push_back({PraatToken::word, std::string(s.substr(b, i - b)), line});
      after_equals = false;
    } else {
      ++i;  // white space, '=', ':'
    }
  }
  return out;
}

class PraatReader {
 public:
  PraatReader(std::vector<PraatToken> tokens, std::string source)
      : t_(std::move(tokens)), src_(std::move(source)) {}
  bool done() const { return i_ >= t_.size(); }
  std::size_t remaining() const { return t_.size() - i_; }
  std::size_t line() const {
    return i_ < t_.size() ? t_[i_].line : (t_.empty() ? 1 : t_.back().line);
  }
  const PraatToken& next(PraatToken::Kind kind, std::string_view what) {
    if (done())
      throw ParseError(Location::at_line(src_, line()),
                       "file ends where " + std::string(what) + " was expected");
    const auto& tok = t_[i_];
    if (tok.kind != kind)
      throw ParseError(Location::at_line(src_, tok.line),
                       "expected " + std::string(what) + ", found " +
                           (tok.kind == PraatToken::string ? "\"" + tok.text.substr(0, 40) + "\""
                                                           : detail::quoted(tok.text)));
    ++i_;
    return tok;
  }
  double number(std::string_view what) {
    const auto& tok = next(PraatToken::number, what);
    return parse_double(tok.text, Location::at_line(src_, tok.line), what);
  }
  std::uint64_t count(std::string_view what) {
    const auto& tok = next(PraatToken::number, what);
    // each element needs at least one more token
    return parse_count(tok.text, Location::at_line(src_, tok.line), what, remaining());
  }
  std::string string(std::string_view what) { return next(PraatToken::string, what).text; }
  void flag(std::string_view what) { next(PraatToken::flag, what); }
  const std::string& source() const { return src_; }

 private:
  std::vector<PraatToken> t_;
  std::size_t i_ = 0;
  std::string src_;
};

struct PraatTier {
  std::string name;
  std::vector<LabelInterval> intervals;
};

/// The `tiers` tiers after a TextGrid's header (a TextTier's points skipped), and nothing after
/// them.
COART_FUNCTION
std::vector<PraatTier> read_praat_tiers(PraatReader& r, std::uint64_t tiers) {
  const std::string& source = r.source();
  std::vector<PraatTier> found;
  for (std::uint64_t k = 0; k < tiers; ++k) {
    const std::size_t class_line = r.line();
    const std::string tier_class = r.string("a tier class (\"IntervalTier\" or \"TextTier\")");
    PraatTier tier;
    tier.name = r.string("the tier name");
    r.number("the tier xmin");
    r.number("the tier xmax");
    if (tier_class == "IntervalTier") {
      const auto n = r.count("the interval count");
      tier.intervals.reserve(n);
      for (std::uint64_t j = 0; j < n; ++j) {
        LabelInterval iv;
        iv.line = r.line();
        iv.start = r.number("an interval xmin");
        iv.end = r.number("an interval xmax");
        iv.label = r.string("an interval text");
        tier.intervals.push_back(std::move(iv));
      }
    } else if (tier_class == "TextTier") {
      const auto n = r.count("the point count");
      for (std::uint64_t j = 0; j < n; ++j) {
        r.number("a point time");
        r.string("a point mark");
      }
    } else {
      throw ParseError(Location::at_line(source, class_line),
                       "unknown tier class \"" + tier_class + "\"");
    }
    found.push_back(std::move(tier));
  }
  if (!r.done())
    throw ParseError(Location::at_line(source, r.line()),
                     "more after the " + std::to_string(tiers) +
                         " declared tiers: a tier or interval count lower than the file holds");
  return found;
}

/// The tier the options ask for: by index, by name, or the "phones" tier (the only tier when
/// there is one).
COART_FUNCTION
const PraatTier& choose_praat_tier(const std::vector<PraatTier>& found, const std::string& source,
                                   const TextGridOptions& options) {
  const PraatTier* chosen = nullptr;
  std::string names;
  for (const auto& t : found) names += (names.empty() ? "\"" : ", \"") + t.name + "\"";
  if (options.tier_index > 0) {
    if (static_cast<std::size_t>(options.tier_index) > found.size())
      throw OptionError(source + ": tier " + std::to_string(options.tier_index) +
                        " asked for, the file has " + std::to_string(found.size()) + " (" + names +
                        ")");
    chosen = &found[static_cast<std::size_t>(options.tier_index - 1)];
  } else {
    const std::vector<std::string> wanted = options.tier.empty()
                                                ? std::vector<std::string>{"phones", "phone"}
                                                : std::vector<std::string>{options.tier};
    for (const auto& w : wanted)
      for (const auto& t : found)
        if (!chosen && equals_ci(t.name, w)) chosen = &t;
    if (!chosen && options.tier.empty() && found.size() == 1) chosen = &found[0];
    if (!chosen)
      throw OptionError(source + ": no tier named \"" +
                        (options.tier.empty() ? "phones" : options.tier) + "\"; the tiers are " +
                        (names.empty() ? "none" : names));
  }
  return *chosen;
}

}  // namespace detail

COART_FUNCTION_BODY
PhoneSequence parse_textgrid(std::string data, const std::string& source,
                             const TextGridOptions& options) {
  const std::string text = detail::to_utf8(std::move(data), source);
  if (text.find("ooBinaryFile") != std::string::npos && text.find("ooBinaryFile") < 64)
    throw ParseError(Location{source}, "binary TextGrid: save it from Praat as a text file");
  const bool long_form =
      text.find("xmin =") != std::string::npos || text.find("xmin=") != std::string::npos;
  detail::PraatReader r(detail::praat_tokens(text, source), source);
  if (r.string("\"ooTextFile\"") != "ooTextFile")
    throw ParseError(Location::at_line(source, 1), "not a Praat text file");
  const std::string cls = r.string("the object class");
  if (cls != "TextGrid")
    throw ParseError(Location::at_line(source, 2), "expected a TextGrid, found a " + cls);
  r.number("the TextGrid xmin");
  r.number("the TextGrid xmax");
  r.flag("<exists>");
  const auto tiers = r.count("the tier count");
  const std::vector<detail::PraatTier> found = detail::read_praat_tiers(r, tiers);
  const detail::PraatTier& chosen = detail::choose_praat_tier(found, source, options);
  return to_phone_sequence(chosen.intervals, source,
                           std::string("TextGrid (") + (long_form ? "long" : "short") +
                               " text, tier \"" + chosen.name + "\")",
                           options.alignment);
}

COART_FUNCTION_BODY
PhoneSequence read_textgrid(const std::string& path, const TextGridOptions& options) {
  return parse_textgrid(detail::read_file(path), path, options);
}
}  // namespace coart
