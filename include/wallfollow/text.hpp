#pragma once

#include <string>
#include <vector>

namespace wallfollow {

// Small text helpers shared by the parsers.

// `s` without leading and trailing white space (spaces, tabs, CR, LF, VT, FF).
std::string Trim(const std::string& s);

// `s` split at every `sep` (an empty string gives no items; "a," gives "a").
std::vector<std::string> Split(const std::string& s, char sep);

// Parses a finite double (the whole text). Throws InputError(where, "key: expected a finite
// number, got '...'").
double ParseFinite(const std::string& text, const std::string& where, const std::string& key);

// `v` for a message a person reads: at most three decimals, no trailing zeros ("0.15" for
// 0.14999999999999858, "3" for 3.0, "1e-05" for values below 0.001). Data files use the exact
// FormatDouble instead.
std::string FormatRounded(double v);

// The Levenshtein distance of two short strings (insertions, deletions, substitutions), for the
// did-you-mean hints of flags and configuration keys.
size_t EditDistance(const std::string& a, const std::string& b);

}  // namespace wallfollow
