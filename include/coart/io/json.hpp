#pragma once
/// \file json.hpp
/// Checked JSON for readers of JSON files: parse_json() turns nlohmann's exceptions (syntax,
/// invalid UTF-8, a number out of range such as 1e999) into a ParseError at the byte; JsonAt reads
/// a parsed value by its JSON pointer (RFC 6901), so a missing member or a wrongly typed one is a
/// ParseError naming the file and the pointer (`keys.json: /keys/AA/jawOpen: expected a number,
/// found a string`), never nlohmann's own text; dump_json() writes JSON that may hold non-UTF-8
/// names (a label read from a file) without throwing. Every coart reader of JSON goes through
/// these.
///
///     JsonAt accessors: operator[](key) and operator[](index) (required members and elements),
///     has(key), size(), for_each_member(f(name, JsonAt)), number() (finite), index(max) (a
///     whole number in [0, max]), string(), boolean(), expect_object(), expect_array(),
///     fail(what) (a ParseError at this value).
///
/// Example:
///     const nlohmann::json doc = coart::parse_json(coart::read_file(path), path);
///     const coart::JsonAt root(doc, path);
///     const double fps = root["fps"].number();          // "take.json: /fps: expected a number"
///     for (std::size_t i = 0; i < root["frames"].size(); ++i) use(root["frames"][i][0].number());
///     coart::write_file_atomically(out, coart::dump_json(doc, 2) + "\n");

// The definitions are private (coart/detail/json.hpp) because readers below this layer share
// them; these are their public names.
#define COART_DETAIL_INSIDE
#include <coart/detail/json.hpp>
#undef COART_DETAIL_INSIDE

#include <nlohmann/json.hpp>

namespace coart {

/// The deepest nesting of arrays and objects parse_json() accepts (512): deeper is refused before
/// parsing, since writing the value back out recurses once per level.
using detail::max_json_depth;
/// JSON text -> value; any defect is a ParseError naming `source` and the byte (counted from
/// `offset`, where the text starts in the file).
using detail::parse_json;
/// `j` as text (nlohmann's `dump(indent)`); strings that are not UTF-8 are written with U+FFFD in
/// place of the bad bytes.
using detail::dump_json;
/// A JSON value and where it is: the file and its JSON pointer. Every accessor checks the type and
/// throws ParseError naming both.
using detail::JsonAt;

}  // namespace coart
