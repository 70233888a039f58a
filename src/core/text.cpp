#include <cmath>
#include <cstdlib>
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

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

double ParseFinite(const std::string& text, const std::string& where, const std::string& key) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) {
    throw InputError(where, key + ": expected a finite number, got '" + text + "'");
  }
  return v;
}

}  // namespace wallfollow
