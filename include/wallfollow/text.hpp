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

}  // namespace wallfollow
