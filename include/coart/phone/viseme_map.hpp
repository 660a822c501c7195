#pragma once
/// \file viseme_map.hpp
/// VisemeMap: phone -> viseme class, for back-off to class n-grams and for viseme key-shape sets.
///
/// The class map is data, not code: a text with one class per line, `Name: PHONE PHONE ...`
/// (`#` starts a comment). Every phone of the phone set must be in exactly one class.
/// VisemeMap::oculus15() is the default: the 15 Oculus/Meta visemes (sil PP FF TH DD kk CH SS nn
/// RR aa E ih oh ou) over PhoneSet::arpabet().
///
/// Example:
///     const auto& vm = coart::VisemeMap::oculus15();
///     vm.class_name(vm.of(ps.map("B")));   // "PP"

#include <coart/core/error.hpp>
#include <coart/phone/phone_set.hpp>

#include <array>
#include <cctype>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace coart {

/// A dense viseme class index into a VisemeMap.
using VisemeId = std::uint8_t;

class VisemeMap {
 public:
  /// The Oculus 15 viseme table over ARPAbet.
  static constexpr std::string_view oculus15_table =
      "# Oculus/Meta Lipsync visemes over ARPAbet\n"
      "sil: sil\n"
      "PP: P B M\n"
      "FF: F V\n"
      "TH: TH DH\n"
      "DD: T D\n"
      "kk: K G NG HH\n"
      "CH: CH JH SH ZH\n"
      "SS: S Z\n"
      "nn: N L\n"
      "RR: R ER\n"
      "aa: AA AE AH AY AW\n"
      "E: EH EY\n"
      "ih: IH IY Y\n"
      "oh: AO OW OY\n"
      "ou: UH UW W\n";

  /// Parse a class table (see the file comment) over `phones`; `source` names it in errors.
  static VisemeMap parse(std::string_view text, const PhoneSet& phones,
                         const std::string& source = "<viseme table>") {
    VisemeMap vm;
    vm.of_.assign(phones.size(), kUnassigned);
    std::istringstream in{std::string(text)};
    std::string line;
    std::size_t line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const auto colon = line.find(':');
      const Location where = Location::at_line(source, line_no);
      if (colon == std::string::npos)
        throw ParseError(where, "expected 'Class: PHONE ...', found '" + line + "'");
      std::string name = PhoneSet::normalize(line.substr(0, colon));
      if (name.empty()) throw ParseError(where, "empty viseme class name");
      if (vm.names_.size() >= 255) throw ParseError(where, "more than 255 viseme classes");
      const auto id = static_cast<VisemeId>(vm.names_.size());
      vm.names_.push_back(name);
      std::istringstream members(line.substr(colon + 1));
      std::string label;
      while (members >> label) {
        const auto p = phones.find(label, LabelDialect::arpabet);
        if (!p) throw UnknownLabelError(where, label);
        if (vm.of_[*p] != kUnassigned)
          throw ParseError(where, "phone '" + std::string(phones.name(*p)) +
                                      "' is already in class '" + vm.names_[vm.of_[*p]] + "'");
        vm.of_[*p] = id;
      }
    }
    std::string missing;
    for (std::size_t p = 0; p < vm.of_.size(); ++p)
      if (vm.of_[p] == kUnassigned)
        missing += " " + std::string(phones.name(static_cast<PhoneId>(p)));
    if (!missing.empty())
      throw ParseError(Location{source}, "phones in no viseme class:" + missing);
    return vm;
  }

  static const VisemeMap& oculus15() {
    static const VisemeMap vm = parse(oculus15_table, PhoneSet::arpabet(), "oculus15");
    return vm;
  }

  std::size_t size() const { return names_.size(); }
  VisemeId of(PhoneId p) const { return static_cast<VisemeId>(of_.at(p)); }
  const std::string& class_name(VisemeId v) const { return names_.at(v); }
  std::span<const std::string> class_names() const { return names_; }

 private:
  static constexpr std::uint16_t kUnassigned = 0xFFFF;
  std::vector<std::string> names_;
  std::vector<std::uint16_t> of_;
};

/// The Oculus 15 visemes as Ready Player Me and TalkingHead name their morph targets, in the
/// order of VisemeMap::oculus15() (sil PP FF TH DD kk CH SS nn RR aa E ih oh ou).
inline constexpr std::array<std::string_view, 15> oculus_viseme_targets = {
    "viseme_sil", "viseme_PP", "viseme_FF", "viseme_TH", "viseme_DD",
    "viseme_kk",  "viseme_CH", "viseme_SS", "viseme_nn", "viseme_RR",
    "viseme_aa",  "viseme_E",  "viseme_I",  "viseme_O",  "viseme_U"};

/// The Oculus 15 visemes as Oculus names them, in the same order.
inline constexpr std::array<std::string_view, 15> oculus_viseme_names = {
    "sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS", "nn", "RR", "aa", "E", "ih", "oh", "ou"};

/// Where an Oculus viseme goes on a rig that lacks it: its nearest classes, nearest first (indices
/// into oculus_viseme_targets). A viseme none of whose fallbacks the rig has is left out, which is
/// the neutral face (sil). PP -> FF, FF -> PP; TH -> DD SS nn; DD -> nn SS TH kk; kk -> DD nn ih;
/// CH -> SS ih ou; SS -> DD ih CH; nn -> DD kk SS; RR -> ou oh aa; aa -> oh E; E -> ih aa;
/// ih -> E aa; oh -> ou aa; ou -> oh RR aa.
inline constexpr std::array<std::string_view, 15> oculus_viseme_fallbacks = {
    "",         "FF",       "PP",   "DD SS nn", "nn SS TH kk", "DD nn ih", "SS ih ou", "DD ih CH",
    "DD kk SS", "ou oh aa", "oh E", "ih aa",    "E aa",        "ou aa",    "oh RR aa"};

/// The Oculus viseme (an index into oculus_viseme_targets) a name spells, in either spelling:
/// Oculus' (`sil PP FF TH DD kk CH SS nn RR aa E ih oh ou`) or Ready Player Me's (`viseme_sil`
/// ... `viseme_aa viseme_E viseme_I viseme_O viseme_U`), with or without the `viseme_` prefix,
/// ignoring case. Nothing for another name.
inline std::optional<std::size_t> oculus_viseme_index(std::string_view name) {
  auto lower = [](std::string_view s) {
    std::string l(s);
    for (auto& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return l;
  };
  std::string n = lower(name);
  if (n.rfind("viseme_", 0) == 0) n.erase(0, 7);
  for (std::size_t v = 0; v < oculus_viseme_names.size(); ++v)
    if (n == lower(oculus_viseme_names[v]) || n == lower(oculus_viseme_targets[v].substr(7)))
      return v;
  return std::nullopt;
}

}  // namespace coart
