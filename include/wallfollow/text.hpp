#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wallfollow {

// Small text helpers shared by the parsers.

// `s` without leading and trailing white space (spaces, tabs, CR, LF, VT, FF).
std::string Trim(const std::string& s);

// What Split makes of items left empty between separators.
enum class EmptyItems {
  kDropTrailing,  // "a,,b" gives a, "", b; "a," gives a; "" gives no items
  kKeep,          // every item: "a," gives a and ""; "" gives one empty item
};

// `s` split at every `sep`. Lists a user types (map lists, suites, grid values, CSV cells) keep
// empty items, so "a.yaml," or "gen:1+" is refused rather than read as one item.
std::vector<std::string> Split(const std::string& s, char sep,
                               EmptyItems empty = EmptyItems::kDropTrailing);

// Why `text` cannot be read as UTF-8 text, or "" if it can: UTF-16 or UTF-32 (a byte-order mark,
// or NUL bytes among the first four, as YAML detects an encoding; `line` 0) or a NUL byte
// elsewhere (its 1-based line in `line`). yaml-cpp converts UTF-16 silently; our files are UTF-8.
std::string TextEncodingProblem(const std::string& text, int& line);

// The one reading of a number every parser shares (flags, --set, config and map YAML, CSV tables,
// run records, specs): surrounding white space is ignored, then the whole text must be a decimal
// number, an optional sign, digits with an optional fraction and exponent ("5", "+5", "-0.5",
// "1e-3"). Hex ("0x10"), "inf", "nan", digit separators ("1_000") and values a double cannot hold
// ("1e999", "1e-400") give std::nullopt, as does any trailing text.
std::optional<double> ParseDecimal(const std::string& text);

// An integer in the same form (no fraction, no exponent: "1e3" is refused), std::nullopt outside
// [lo, hi].
std::optional<std::int64_t> ParseInteger(const std::string& text, std::int64_t lo, std::int64_t hi);

// A non-negative integer up to 2^64 - 1 (a seed); a sign other than '+' is refused.
std::optional<std::uint64_t> ParseUnsigned(const std::string& text);

// Parses a finite double (the whole text, as ParseDecimal). Throws InputError(where, "key: expected
// a finite number, got '...'").
double ParseFinite(const std::string& text, const std::string& where, const std::string& key);

// `v` for a message a person reads: at most three decimals, no trailing zeros ("0.15" for
// 0.14999999999999858, "3" for 3.0, "1e-05" for values below 0.001). Data files use the exact
// FormatDouble instead.
std::string FormatRounded(double v);

// The Levenshtein distance of two short strings (insertions, deletions, substitutions), for the
// did-you-mean hints of flags and configuration keys.
size_t EditDistance(const std::string& a, const std::string& b);

}  // namespace wallfollow
