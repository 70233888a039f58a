// yaml-cpp errors as wallfollow's one input error type, shared by the map and config loaders.
// Private to src/ (core and io).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <wallfollow/error.hpp>

namespace wallfollow {

// Parses YAML text; a syntax error is an InputError naming `source` and the line.
inline YAML::Node LoadYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line + 1, "malformed YAML (" + e.msg + ")");
  }
}

// Runs `fn`, turning any yaml-cpp exception that escaped the field checks (a missing node read
// as a sequence, say) into an InputError naming the line; `what` is what was expected.
template <class Fn>
auto GuardYaml(const std::string& source, const std::string& what, Fn&& fn) {
  try {
    return fn();
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.is_null() ? 0 : e.mark.line + 1, what + " (" + e.msg + ")");
  }
}

}  // namespace wallfollow
