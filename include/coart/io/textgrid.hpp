#pragma once
/// \file textgrid.hpp
/// Praat TextGrid -> PhoneSequence: the long and the short text forms, UTF-8 or UTF-16 (Praat
/// writes both), the tier chosen by name or by index. Montreal Forced Aligner output is the
/// common case (tiers "words" and "phones"; empty text = silence).
///
/// Both text forms are one sequence of values (numbers, "strings", <flags>); the long form adds
/// `name =` decorations and `[i]` indices, which the tokenizer skips, so one parser reads both.
/// Point tiers (TextTier) are parsed and skipped. Binary TextGrids are refused with a message.
///
/// Example:
///     auto phones = coart::read_textgrid("take.TextGrid");             // tier "phones" or "phone"
///     auto words = coart::read_textgrid("take.TextGrid", {.tier = "words"});

#include <coart/core/precompiled.hpp>
#include <coart/phone/alignment.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <string>
#include <vector>

namespace coart {

struct TextGridOptions {
  std::string tier;    ///< tier name; empty = "phones", else "phone", else the only tier
  int tier_index = 0;  ///< 1-based tier index, used when > 0 (overrides the name)
  AlignmentOptions alignment{};
};

/// Parse TextGrid text (already in memory); `source` names it in errors.
COART_FUNCTION PhoneSequence parse_textgrid(std::string data, const std::string& source,
                                            const TextGridOptions& options = {});

COART_FUNCTION PhoneSequence read_textgrid(const std::string& path,
                                           const TextGridOptions& options = {});

}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/io/textgrid.cpp>
#endif
