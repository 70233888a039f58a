#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <sstream>
#include <wallfollow/error.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {

std::string Trim(const std::string& s) {
  constexpr const char* kSpace = " \t\r\n\v\f";
  const size_t a = s.find_first_not_of(kSpace);
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(kSpace) - a + 1);
}

std::vector<std::string> Split(const std::string& s, char sep, EmptyItems empty) {
  std::vector<std::string> out;
  size_t from = 0;
  for (size_t at = s.find(sep); at != std::string::npos; at = s.find(sep, from)) {
    out.push_back(s.substr(from, at - from));
    from = at + 1;
  }
  // getline's reading: nothing after the last separator is no item.
  if (empty == EmptyItems::kKeep || from < s.size()) out.push_back(s.substr(from));
  return out;
}

std::string TextEncodingProblem(const std::string& text, int& line) {
  line = 0;
  const auto starts = [&](std::initializer_list<char> bytes) {
    return text.size() >= bytes.size() && std::equal(bytes.begin(), bytes.end(), text.begin());
  };
  const bool wide_bom =
      starts({'\xFF', '\xFE'}) || starts({'\xFE', '\xFF'}) || starts({'\0', '\0', '\xFE', '\xFF'});
  const size_t head = std::min<size_t>(text.size(), 4);
  if (wide_bom || text.find('\0') < head) {
    return "UTF-8 text, but the file is UTF-16 or UTF-32 (convert it, e.g. iconv -f UTF-16 -t "
           "UTF-8)";
  }
  const size_t nul = text.find('\0');
  if (nul == std::string::npos) return "";
  line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n'));
  return "text without NUL bytes, but one is at byte " + std::to_string(nul);
}

namespace {

// The length of the run of decimal digits at s[pos].
size_t Digits(const std::string& s, size_t pos) {
  size_t k = pos;
  while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k])) != 0) ++k;
  return k - pos;
}

// `t` (trimmed) is [+-]digits, with a fraction and exponent if `real`.
bool IsDecimal(const std::string& t, bool real) {
  size_t pos = (!t.empty() && (t[0] == '+' || t[0] == '-')) ? 1 : 0;
  const size_t whole = Digits(t, pos);
  pos += whole;
  if (!real) return whole > 0 && pos == t.size();
  size_t fraction = 0;
  if (pos < t.size() && t[pos] == '.') {
    fraction = Digits(t, pos + 1);
    pos += 1 + fraction;
  }
  if (whole + fraction == 0) return false;
  if (pos < t.size() && (t[pos] == 'e' || t[pos] == 'E')) {
    ++pos;
    if (pos < t.size() && (t[pos] == '+' || t[pos] == '-')) ++pos;
    const size_t exponent = Digits(t, pos);
    if (exponent == 0) return false;
    pos += exponent;
  }
  return pos == t.size();
}

}  // namespace

std::optional<double> ParseDecimal(const std::string& text) {
  const std::string t = Trim(text);
  if (!IsDecimal(t, true)) return std::nullopt;
  errno = 0;
  const double v = std::strtod(t.c_str(), nullptr);
  // ERANGE: beyond a double (1e999) or below its normal range (1e-400 would read as 0).
  if (errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::int64_t> ParseInteger(const std::string& text, std::int64_t lo,
                                         std::int64_t hi) {
  const std::string t = Trim(text);
  if (!IsDecimal(t, false)) return std::nullopt;
  const char* first = t.data() + (t[0] == '+' ? 1 : 0);
  std::int64_t v = 0;
  const auto r = std::from_chars(first, t.data() + t.size(), v);
  if (r.ec != std::errc() || v < lo || v > hi) return std::nullopt;
  return v;
}

std::optional<std::uint64_t> ParseUnsigned(const std::string& text) {
  const std::string t = Trim(text);
  if (!IsDecimal(t, false) || t[0] == '-') return std::nullopt;
  const char* first = t.data() + (t[0] == '+' ? 1 : 0);
  std::uint64_t v = 0;
  const auto r = std::from_chars(first, t.data() + t.size(), v);
  if (r.ec != std::errc()) return std::nullopt;
  return v;
}

double ParseFinite(const std::string& text, const std::string& where, const std::string& key) {
  const std::optional<double> v = ParseDecimal(text);
  if (!v) {
    throw InputError(where, key + ": expected a finite number, got '" + text + "'");
  }
  return *v;
}

std::string FormatRounded(double v) {
  char buf[48];
  if (v != 0 && std::abs(v) < 1e-3) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  // One row of the dynamic-programming table at a time.
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace wallfollow
