#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/policy.hpp>
#include <wallfollow/robot_profile.hpp>

#include "json_util.hpp"

namespace wallfollow {
namespace {

using Json = nlohmann::ordered_json;

const Json& Field(const Json& root, const char* key, const std::string& source) {
  if (!root.contains(key)) throw InputError(source, std::string("a field '") + key + "'");
  return root.at(key);
}

// A number as the file wrote it. nlohmann reads an integer beyond 64 bits as the nearest double,
// which dump() writes as 1.8446744073709552e+19: the first integer in `text` of that value is
// quoted instead (a message naming 18446744073709551617, not a number the file does not hold).
std::string NumberText(const Json& v, const std::string& text) {
  if (!v.is_number_float()) return v.dump();
  const double d = v.get<double>();
  if (!(std::fabs(d) >= 9.2e18) || std::floor(d) != d) return v.dump();
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '"') {  // skip a string, with its escapes
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\') ++i;
      }
      ++i;
      continue;
    }
    if (c != '-' && (c < '0' || c > '9')) {
      ++i;
      continue;
    }
    size_t end = i + 1;
    while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
    const bool integer =
        end == text.size() || std::string(".eE").find(text[end]) == std::string::npos;
    while (end < text.size() &&
           std::string("0123456789.eE+-").find(text[end]) != std::string::npos) {
      ++end;
    }
    const std::string token = text.substr(i, end - i);
    if (integer && std::strtod(token.c_str(), nullptr) == d) return token;
    i = end;
  }
  return v.dump();
}

// The settings object: exactly PolicyKeys(), each a number or a list of numbers, checked by the
// configuration's own parser.
std::vector<std::pair<std::string, std::string>> ParseSettings(const Json& s, Config& config,
                                                               const std::string& source,
                                                               const std::string& text) {
  if (!s.is_object()) throw InputError(source, "settings: an object of configuration fields");
  const std::vector<std::string> keys = PolicyKeys();
  for (const auto& item : s.items()) {
    if (std::find(keys.begin(), keys.end(), item.key()) == keys.end()) {
      throw InputError(source, "settings." + item.key() + ": not a policy setting (expected " +
                                   std::to_string(keys.size()) +
                                   " fields from world.robot_radius "
                                   "to actions.angular, docs/policy.md)");
    }
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& key : keys) {
    if (!s.contains(key)) throw InputError(source, "settings." + key + ": missing");
    const Json& v = s.at(key);
    const bool numbers =
        v.is_number() || (v.is_array() && std::all_of(v.begin(), v.end(),
                                                      [](const Json& x) { return x.is_number(); }));
    if (!numbers) {
      throw InputError(source, "settings." + key + ": expected a number or a list of numbers");
    }
    SetConfigValue(config, key, NumberText(v, text), source + ": settings");
    out.emplace_back(key, GetConfigValue(config, key));
  }
  try {
    ValidateConfig(config);
  } catch (const InputError& e) {
    // Named by the policy file, not "config": the settings it holds are what is wrong.
    throw InputError(source, "settings: " + std::string(e.what()).substr(e.where().size() + 2));
  }
  return out;
}

void CheckNames(const Json& names, const std::vector<std::string>& expected, const char* field,
                const char* what, const std::string& source) {
  if (!names.is_array() || names.size() != expected.size()) {
    throw InputError(source, std::string(field) + ": expected " + std::to_string(expected.size()) +
                                 " " + what + " names, found " +
                                 (names.is_array() ? std::to_string(names.size()) : "no list"));
  }
  for (size_t k = 0; k < expected.size(); ++k) {
    if (!names[k].is_string() || names[k].get<std::string>() != expected[k]) {
      throw InputError(source, std::string(field) + "[" + std::to_string(k) + "]: expected '" +
                                   expected[k] + "' (the " + what +
                                   " order of the settings), found " + names[k].dump());
    }
  }
}

QTable ParseTable(const Json& t, const std::string& source) {
  const auto shape = [&](const std::string& found) {
    return InputError(source, "qtable: expected " + std::to_string(kNumStates) +
                                  " rows (one per state) of " + std::to_string(kNumActions) +
                                  " values (one per action), found " + found);
  };
  if (!t.is_array()) throw shape("no list");
  if (t.size() != static_cast<size_t>(kNumStates)) throw shape(std::to_string(t.size()) + " rows");
  QTable q;
  for (int s = 0; s < kNumStates; ++s) {
    const Json& row = t[static_cast<size_t>(s)];
    if (!row.is_array() || row.size() != static_cast<size_t>(kNumActions)) {
      throw shape("row " + std::to_string(s) + " with " +
                  (row.is_array() ? std::to_string(row.size()) : std::string("no list of")) +
                  " values");
    }
    for (int a = 0; a < kNumActions; ++a) {
      const Json& v = row[static_cast<size_t>(a)];
      if (!v.is_number() || !std::isfinite(v.get<double>())) {
        throw InputError(source, "qtable[" + std::to_string(s) + "][" + std::to_string(a) +
                                     "]: expected a finite number, found " + v.dump());
      }
      q.at(s, a) = v.get<double>();
    }
  }
  return q;
}

}  // namespace

std::vector<std::string> PolicyKeys() {
  return {"world.robot_radius",
          "world.control_period",
          "env.collision_distance",
          "lidar.num_beams",
          "lidar.angle_min",
          "lidar.angle_increment",
          "lidar.range_min",
          "lidar.range_max",
          "perception.front_from",
          "perception.front_to",
          "perception.front_right_from",
          "perception.front_right_to",
          "perception.right_from",
          "perception.right_to",
          "perception.close_below",
          "perception.far_above",
          "perception.fit_from",
          "perception.fit_to",
          "perception.fit_max_range",
          "perception.fit_min_points",
          "perception.aligned_within",
          "actions.linear",
          "actions.angular"};
}

Policy MakePolicy(const QTable& q, const Config& config) {
  Policy p;
  p.q = q;
  p.robot = MatchingRobot(config);
  for (const std::string& key : PolicyKeys())
    p.settings.emplace_back(key, GetConfigValue(config, key));
  return p;
}

std::string PolicyToJson(const Policy& policy) {
  Config config;
  Json settings = Json::object();
  for (const auto& [key, value] : policy.settings) {
    settings[key] = Json::parse(value);
    SetConfigValue(config, key, value, "policy");
  }
  Json states = Json::array(), actions = Json::array(), table = Json::array();
  for (int s = 0; s < kNumStates; ++s) states.push_back(StateName(s));
  for (int a = 0; a < kNumActions; ++a) actions.push_back(ActionName(config.env.actions, a));
  for (int s = 0; s < kNumStates; ++s) {
    Json row = Json::array();
    for (int a = 0; a < kNumActions; ++a) row.push_back(policy.q.at(s, a));
    table.push_back(row);
  }
  Json root = {{"format", kPolicyFormat}, {"version", kPolicyVersion}, {"robot", policy.robot},
               {"settings", settings},    {"states", states},          {"actions", actions}};
  // One line per row of the table keeps the file readable; the rest is indented.
  std::string text = root.dump(2);
  text.insert(text.rfind('\n'), ",\n  \"qtable\": [\n");
  std::string rows;
  for (size_t s = 0; s < table.size(); ++s) {
    rows += "    " + table[s].dump() + (s + 1 < table.size() ? ",\n" : "\n");
  }
  text.insert(text.rfind('\n'), rows + "  ]");
  return text + "\n";
}

Policy ParsePolicyJson(const std::string& text, const std::string& source) {
  const Json root = ParseJsonUniqueKeys<Json>(text, source, "a JSON policy file");
  if (!root.is_object() || !root.contains("format") || root["format"] != kPolicyFormat) {
    throw InputError(source, std::string("a wallfollow policy: an object with \"format\": \"") +
                                 kPolicyFormat + "\"");
  }
  for (const auto& item : root.items()) {
    constexpr const char* kKeys[] = {"format", "version", "robot", "settings",
                                     "states", "actions", "qtable"};
    if (std::none_of(std::begin(kKeys), std::end(kKeys),
                     [&](const char* k) { return item.key() == k; })) {
      throw InputError(source, item.key() +
                                   ": not a policy field (expected format, version, robot, "
                                   "settings, states, actions and qtable)");
    }
  }
  // 1.0 is not the version 1 (the Python loader, where 1.0 == 1 too, refuses it as well).
  if (const Json& v = Field(root, "version", source);
      !v.is_number_integer() || v != kPolicyVersion) {
    throw InputError(source, "version: expected " + std::to_string(kPolicyVersion) + ", found " +
                                 NumberText(root["version"], text));
  }
  Policy p;
  p.source = source;
  const Json& robot = Field(root, "robot", source);
  if (!robot.is_string()) throw InputError(source, "robot: expected a name");
  p.robot = robot.get<std::string>();
  Config config;
  p.settings = ParseSettings(Field(root, "settings", source), config, source, text);
  std::vector<std::string> states, actions;
  for (int s = 0; s < kNumStates; ++s) states.push_back(StateName(s));
  for (int a = 0; a < kNumActions; ++a) actions.push_back(ActionName(config.env.actions, a));
  CheckNames(Field(root, "states", source), states, "states", "state", source);
  CheckNames(Field(root, "actions", source), actions, "actions", "action", source);
  p.q = ParseTable(Field(root, "qtable", source), source);
  return p;
}

Policy LoadPolicy(const std::string& path) { return ParsePolicyJson(ReadFile(path), path); }

std::string PolicyBeside(const std::string& table_path) {
  const auto beside = std::filesystem::path(table_path).parent_path() / kPolicyFileName;
  std::error_code ec;
  return std::filesystem::is_regular_file(beside, ec) ? beside.string() : "";
}

void ApplyPolicy(const Policy& policy, Config& config, const std::vector<std::string>& given) {
  for (const auto& [key, value] : policy.settings) {
    const std::string set = GetConfigValue(config, key);
    if (set != value && std::find(given.begin(), given.end(), key) != given.end()) {
      throw InputError(policy.source, key + ": the table was trained with " + value + " (robot " +
                                          policy.robot + "), but --robot, --config or --set give " +
                                          set +
                                          "; drop that setting, or evaluate a policy trained "
                                          "with it");
    }
    SetConfigValue(config, key, value, policy.source);
  }
  ValidateConfig(config);
}

void CheckPolicyMatches(const Policy& policy, const Config& config, const std::string& use) {
  for (const auto& [key, value] : policy.settings) {
    const std::string set = GetConfigValue(config, key);
    if (set != value) {
      throw InputError(policy.source, key + ": the table was trained with " + value + " (robot " +
                                          policy.robot + "), but " + use + " " + set +
                                          "; give the settings it was trained with (its " +
                                          "config.yaml, or --robot " + policy.robot + ")");
    }
  }
}

}  // namespace wallfollow
