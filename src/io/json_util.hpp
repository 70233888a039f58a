// Reading the JSON files wallfollow writes (policy.json, run.json, summary.json) strictly.
// Private to src/io.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>
#include <wallfollow/error.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {

// Parses `text` as JSON, refusing a key given twice in one object (nlohmann keeps the last one
// silently, so a tampered or hand-merged file would drop a block). Throws InputError naming
// `source` on a syntax error (expecting `what`, e.g. "a JSON policy file") or a duplicate key.
template <class JsonT>
JsonT ParseJsonUniqueKeys(const std::string& text, const std::string& source,
                          const std::string& what) {
  int line = 0;
  const std::string encoding = TextEncodingProblem(text, line);
  if (!encoding.empty()) throw InputError(source, line, encoding);
  std::vector<std::set<std::string>> objects;
  std::string duplicate;
  bool nul = false;
  const auto check = [&](int, typename JsonT::parse_event_t event, JsonT& parsed) {
    // An escaped NUL (\u0000) in a key or text: C++ and the file system end the text there
    // ("tri\u0000ton" read as the robot triton).
    if ((event == JsonT::parse_event_t::key || event == JsonT::parse_event_t::value) &&
        parsed.is_string() &&
        parsed.template get_ref<const std::string&>().find('\0') != std::string::npos) {
      nul = true;
    }
    if (event == JsonT::parse_event_t::object_start) objects.emplace_back();
    if (event == JsonT::parse_event_t::object_end && !objects.empty()) objects.pop_back();
    if (event == JsonT::parse_event_t::key && !objects.empty() &&
        !objects.back().insert(parsed.template get<std::string>()).second && duplicate.empty()) {
      duplicate = parsed.template get<std::string>();
    }
    return true;
  };
  JsonT root;
  try {
    root = JsonT::parse(text, check);
  } catch (const typename JsonT::exception& e) {
    // Not only syntax errors: a number beyond a double (1e400) is an out_of_range error.
    throw InputError(source, what + " (" + e.what() + ")");
  }
  if (nul) throw InputError(source, what + " (a NUL character, \\u0000, in a text)");
  if (!duplicate.empty()) {
    throw InputError(source,
                     "each key once in a JSON object, but '" + duplicate + "' is given again");
  }
  return root;
}

}  // namespace wallfollow
