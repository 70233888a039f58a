#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wallfollow {

// Small text helpers shared by the parsers.

// `s` without leading and trailing white space (spaces, tabs, CR, LF, VT, FF).
std::string Trim(const std::string& s);

// `s` split at every `sep` (an empty string gives no items; "a," gives "a").
std::vector<std::string> Split(const std::string& s, char sep);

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
