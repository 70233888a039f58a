#include <yaml-cpp/yaml.h>

#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>

#include "../core/yaml_util.hpp"
#include "config_schema.hpp"

// Configuration files: YAML sections read onto a Config, and a Config written back as YAML.
namespace wallfollow {

namespace {

void ParseSections(Config& config, const std::string& text, const std::string& source) {
  const YAML::Node root = LoadYaml(text, source);
  if (root.IsNull()) return;
  if (!root.IsMap()) throw InputError(source, 1, "a mapping of sections (train, env, lidar, ...)");
  for (const auto& section : root) {
    const std::string name = section.first.Scalar();
    const int sline = section.first.Mark().line + 1;
    if (!section.second.IsMap()) throw InputError(source, sline, name + ": expected a mapping");
    for (const auto& kv : section.second) {
      const std::string key = name + "." + kv.first.Scalar();
      const std::string where = source + ":" + std::to_string(kv.first.Mark().line + 1);
      std::string value;
      if (kv.second.IsScalar()) {
        value = kv.second.Scalar();
      } else if (kv.second.IsSequence()) {
        for (const auto& item : kv.second) value += (value.empty() ? "" : ",") + item.Scalar();
      } else if (kv.second.IsNull()) {
        value = "";
      } else {
        throw InputError(where, key + ": expected a value");
      }
      SetConfigValue(config, key, value, where);
    }
  }
}

}  // namespace

void ParseConfigYaml(Config& config, const std::string& text, const std::string& source) {
  GuardYaml(source, "a well-formed configuration", [&] { ParseSections(config, text, source); });
}

void LoadConfigFile(Config& config, const std::string& path) {
  ParseConfigYaml(config, ReadFile(path), path);
}

std::vector<std::string> ConfigFileKeys(const std::string& path) {
  return GuardYaml(path, "a well-formed configuration", [&] {
    std::vector<std::string> keys;
    const YAML::Node root = LoadYaml(ReadFile(path), path);
    if (!root.IsMap()) return keys;
    for (const auto& section : root) {
      if (!section.second.IsMap()) continue;
      for (const auto& kv : section.second) {
        keys.push_back(section.first.Scalar() + "." + kv.first.Scalar());
      }
    }
    return keys;
  });
}

std::string ConfigToYaml(const Config& config) {
  std::string out = "# wallfollow resolved configuration\n";
  std::string section;
  for (const schema::Row& r : schema::Rows()) {
    const std::string key = r.key;
    const std::string sec = key.substr(0, key.find('.'));
    if (sec != section) {
      out += sec + ":\n";
      section = sec;
    }
    out += "  " + key.substr(key.find('.') + 1) + ": " + schema::FieldText(config, r) + "  # " +
           r.units + "\n";
  }
  return out;
}

}  // namespace wallfollow
