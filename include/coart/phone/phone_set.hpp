#pragma once
/// \file phone_set.hpp
/// PhoneSet: the phones a model knows, by dense id, and the mapping from the labels aligners
/// and TTS engines write to those ids.
///
/// PhoneSet::arpabet() is the default: silence (id 0, "sil") and the 39 ARPAbet phones
/// (AA .. ZH). Label normalization, in order: surrounding white space trimmed; stress digits
/// stripped (AH0 -> AH); then, by dialect,
///  - the phone names, case-insensitively (Festival writes `aa`, MFA writes `AA1`);
///  - aliases: silence (``, `sil`, `sp`, `spn`, `pau`, `h#`, `#`, `breath`), and TIMIT/Festival
///    extras (`ax` -> AH, `axr` -> ER, `ix` -> IH, `dx` -> D, ...);
///  - the MOCHA-TIMIT set (`@` -> AH, `ii` -> IY, `uu` -> UW, `ei` -> EY, ...).
/// Only one MOCHA label clashes with ARPAbet: `uh` (MOCHA's "strut", ARPAbet AH; ARPAbet's UH is
/// "hood"). LabelDialect::mocha reads it the MOCHA way; arpabet and automatic the ARPAbet way.
/// detect_dialect() picks mocha for a label list that uses MOCHA-only symbols.
///
/// Unknown labels are an error naming the label and place (UnknownLabelError) by default, or map
/// to a fallback phone (UnknownLabelPolicy::map_to).
///
/// Example:
///     const auto& ps = coart::PhoneSet::arpabet();
///     coart::PhoneId p = ps.map("AH0");          // ps.name(p) == "AH"
///     ps.find("pau") == ps.silence();            // true

#include <coart/core/error.hpp>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace coart {

/// A dense phone index into a PhoneSet.
using PhoneId = std::uint16_t;

/// How to read labels that differ between phone alphabets.
enum class LabelDialect { automatic, arpabet, mocha };

/// What to do with a label the phone set does not know.
struct UnknownLabelPolicy {
  bool error = true;     ///< throw UnknownLabelError (default)
  PhoneId fallback = 0;  ///< else: map to this phone
  static UnknownLabelPolicy map_to(PhoneId p) { return {false, p}; }
};

class PhoneSet {
 public:
  /// A phone set from its names; names[0] is the silence phone. Names must be unique.
  explicit PhoneSet(std::vector<std::string> names) : names_(std::move(names)) {
    if (names_.empty()) throw Error("phone set: no phones");
    if (names_.size() > 0xFFFF) throw Error("phone set: more than 65535 phones");
    for (std::size_t i = 0; i < names_.size(); ++i) {
      const std::string key = upper(names_[i]);
      if (!by_name_.emplace(key, static_cast<PhoneId>(i)).second)
        throw Error("phone set: duplicate phone '" + names_[i] + "'");
    }
  }

  /// Silence plus the 39 ARPAbet phones, with the aliases described above.
  static const PhoneSet& arpabet() {
    static const PhoneSet set = [] {
      PhoneSet s({"sil", "AA", "AE", "AH", "AO", "AW", "AY", "B", "CH", "D", "DH", "EH", "ER", "EY",
                  "F",   "G",  "HH", "IH", "IY", "JH", "K",  "L", "M",  "N", "NG", "OW", "OY", "P",
                  "R",   "S",  "SH", "T",  "TH", "UH", "UW", "V", "W",  "Y", "Z",  "ZH"});
      for (const char* a : {"", "sil", "sp", "spn", "pau", "h#", "#", "breath", "silence", "<sil>"})
        s.add_alias(a, "sil");
      const std::pair<const char*, const char*> extras[] = {
          {"ax", "AH"}, {"axr", "ER"}, {"ix", "IH"}, {"ux", "UW"}, {"el", "L"}, {"em", "M"},
          {"en", "N"},  {"nx", "N"},   {"dx", "D"},  {"hv", "HH"}, {"q", "T"}};
      for (auto [a, p] : extras) s.add_alias(a, p);
      const std::pair<const char*, const char*> mocha[] = {
          {"@", "AH"},  {"@@", "ER"}, {"a", "AE"},  {"aa", "AA"},     {"ai", "AY"}, {"au", "AW"},
          {"e", "EH"},  {"e@", "EH"}, {"ei", "EY"}, {"i", "IH"},      {"i@", "IH"}, {"ii", "IY"},
          {"iy", "IY"}, {"o", "AA"},  {"oi", "OY"}, {"oo", "AO"},     {"ou", "OW"}, {"u", "UH"},
          {"uh", "AH"}, {"uu", "UW"}, {"h", "HH"},  {"breath", "sil"}};
      for (auto [a, p] : mocha) s.add_mocha_alias(a, p);
      return s;
    }();
    return set;
  }

  std::size_t size() const { return names_.size(); }
  std::string_view name(PhoneId id) const { return names_.at(id); }
  std::span<const std::string> names() const { return names_; }
  static constexpr PhoneId silence() { return 0; }
  bool is_silence(PhoneId id) const { return id == silence(); }

  /// Make `alias` (exact after trimming and stress stripping, compared case-insensitively) map to
  /// the phone named `phone`.
  void add_alias(std::string_view alias, std::string_view phone) {
    aliases_[lower(alias)] = id_of(phone);
  }
  /// An alias that applies in the MOCHA dialect (and in automatic, where it does not clash).
  void add_mocha_alias(std::string_view alias, std::string_view phone) {
    mocha_[lower(alias)] = id_of(phone);
  }

  /// The label as compared: trimmed, stress digits stripped.
  static std::string normalize(std::string_view label) {
    auto b = label.find_first_not_of(" \t\r\n\"");
    auto e = label.find_last_not_of(" \t\r\n\"");
    std::string s =
        b == std::string_view::npos ? std::string() : std::string(label.substr(b, e - b + 1));
    while (s.size() > 1 && s.back() >= '0' && s.back() <= '2' &&
           std::isalpha(static_cast<unsigned char>(s[s.size() - 2])))
      s.pop_back();
    return s;
  }

  /// The phone a label names, or nothing.
  std::optional<PhoneId> find(std::string_view label,
                              LabelDialect dialect = LabelDialect::automatic) const {
    const std::string s = normalize(label);
    const std::string low = lower(s);
    if (dialect == LabelDialect::mocha)
      if (auto it = mocha_.find(low); it != mocha_.end()) return it->second;
    if (auto it = by_name_.find(upper(s)); it != by_name_.end()) return it->second;
    if (auto it = aliases_.find(low); it != aliases_.end()) return it->second;
    if (dialect == LabelDialect::automatic)
      if (auto it = mocha_.find(low); it != mocha_.end()) return it->second;
    return std::nullopt;
  }

  /// The phone a label names; unknown labels follow `policy` (by default: UnknownLabelError at
  /// `where`).
  PhoneId map(std::string_view label, const Location& where = {}, UnknownLabelPolicy policy = {},
              LabelDialect dialect = LabelDialect::automatic) const {
    if (auto id = find(label, dialect)) return *id;
    if (policy.error) throw UnknownLabelError(where, std::string(label));
    if (policy.fallback >= size()) throw Error("phone set: fallback phone id out of range");
    return policy.fallback;
  }

  /// mocha when the labels use symbols only MOCHA-TIMIT uses (and no upper-case ARPAbet);
  /// arpabet otherwise.
  LabelDialect detect_dialect(std::span<const std::string> labels) const {
    bool mocha_only = false, upper_case = false;
    for (const auto& l : labels) {
      const std::string s = normalize(l);
      if (std::any_of(s.begin(), s.end(), [](unsigned char ch) { return std::isupper(ch); }))
        upper_case = true;
      const std::string low = lower(s);
      if (mocha_.count(low) && !by_name_.count(upper(s)) && !aliases_.count(low)) mocha_only = true;
    }
    return mocha_only && !upper_case ? LabelDialect::mocha : LabelDialect::arpabet;
  }

  friend bool operator==(const PhoneSet& a, const PhoneSet& b) { return a.names_ == b.names_; }

 private:
  PhoneId id_of(std::string_view phone) const {
    auto it = by_name_.find(upper(phone));
    if (it == by_name_.end()) throw Error("phone set: no phone named '" + std::string(phone) + "'");
    return it->second;
  }
  static std::string upper(std::string_view s) {
    std::string r(s);
    for (auto& ch : r) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return r;
  }
  static std::string lower(std::string_view s) {
    std::string r(s);
    for (auto& ch : r) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return r;
  }

  std::vector<std::string> names_;
  std::unordered_map<std::string, PhoneId> by_name_;  // upper-cased names
  std::unordered_map<std::string, PhoneId> aliases_;  // lower-cased
  std::unordered_map<std::string, PhoneId> mocha_;    // lower-cased
};

/// Refuse a phone list that is not `set`'s names in `set`'s order, such as a model's phones: a
/// model of another, reordered or renamed phone set would silently take each phone for another.
/// ParseError at `where` naming the first difference; `set_name` names the set in it ("ARPAbet").
inline void require_phone_set(std::span<const std::string> phones, const PhoneSet& set,
                              std::string_view set_name, const Location& where) {
  const auto names = set.names();
  const std::string set_text = set_name.empty() ? std::string("the phone set")
                                                : "the " + std::string(set_name) + " phone set";
  if (phones.size() != names.size())
    throw ParseError(where, std::to_string(phones.size()) + " phones; " + set_text + " has " +
                                std::to_string(names.size()));
  for (std::size_t p = 0; p < names.size(); ++p)
    if (phones[p] != names[p])
      throw ParseError(where, "phones[" + std::to_string(p) + "] is '" + phones[p] + "', " +
                                  set_text + " has '" + names[p] + "' there");
}

}  // namespace coart
