#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <string>
#include <utility>
#include <variant>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>

#include "../core/yaml_util.hpp"
#include "config_schema.hpp"

// Configuration files: YAML sections read onto a Config, and a Config written back as YAML.
namespace wallfollow {

namespace {

// A YAML list as the comma-separated text of a three-value field. Only those fields take a list,
// and each item is one number: [0.1] for train.alpha, ["", 0.2, 0.5, 0.8] (the empty item was
// dropped) and ["0.2,0.5", 0.8] were read as if written otherwise.
std::string SequenceValue(const YAML::Node& node, const std::string& key,
                          const std::string& where) {
  const schema::Row* row = schema::FindRow(key);
  if (row != nullptr && !std::holds_alternative<schema::Ref<schema::Triple>>(row->target)) {
    throw InputError(where, key + ": expected one value, not a list");
  }
  std::string value;
  size_t k = 0;
  for (const auto& item : node) {
    if (!item.IsScalar() || item.Scalar().find(',') != std::string::npos) {
      throw InputError(where, key + ": expected a list of numbers, but item " +
                                  std::to_string(k + 1) + " is not one number");
    }
    value += (k++ == 0 ? "" : ",") + item.Scalar();
  }
  return value;
}

// A resolved config.yaml announces its last line in its first: a copy cut at a line break is
// a shorter valid YAML file, read before as the preset's values for every key it lost. Files
// written before the end line (the old first line) load as they did.
constexpr const char* kResolvedHeader =
    "# wallfollow resolved configuration (complete: its last line is '# end')";
constexpr const char* kResolvedEnd = "# end";

void CheckEndLine(const std::string& text, const std::string& source) {
  const size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return;
  const std::string header = kResolvedHeader;
  // Cut inside the first line, it is a comment: an empty configuration, the preset's values.
  if (end + 1 >= header.find('(') && end + 1 < header.size() &&
      header.compare(0, end + 1, text, 0, end + 1) == 0) {
    throw InputError(
        source, 1,
        "a complete resolved configuration, but the file ends inside its first line (it was cut "
        "short: copy it again)");
  }
  if (text.rfind(header, 0) != 0) return;
  const size_t start = text.rfind('\n', end) + 1;  // 0 when there is no line break
  if (text.compare(start, end + 1 - start, kResolvedEnd) == 0) return;
  const auto last_line = std::count(text.begin(), text.begin() + static_cast<long>(end), '\n');
  throw InputError(source, 1 + static_cast<int>(last_line),
                   "its last line '# end', as its first line announces (the file is cut short: "
                   "copy it again, or delete its first line to load what it holds)");
}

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
        value = SequenceValue(kv.second, key, where);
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
  CheckEndLine(text, source);
  GuardYaml(source, "a well-formed configuration", [&] { ParseSections(config, text, source); });
}

void LoadConfigFile(Config& config, const std::string& path) {
  ParseConfigYaml(config, ReadFile(path), path);
}

std::vector<std::pair<std::string, int>> ConfigFileKeyLines(const std::string& path) {
  return GuardYaml(path, "a well-formed configuration", [&] {
    std::vector<std::pair<std::string, int>> keys;
    const YAML::Node root = LoadYaml(ReadFile(path), path);
    if (!root.IsMap()) return keys;
    for (const auto& section : root) {
      if (!section.second.IsMap()) continue;
      for (const auto& kv : section.second) {
        keys.emplace_back(section.first.Scalar() + "." + kv.first.Scalar(),
                          kv.first.Mark().line + 1);
      }
    }
    return keys;
  });
}

std::vector<std::string> ConfigFileKeys(const std::string& path) {
  std::vector<std::string> keys;
  for (auto& [key, line] : ConfigFileKeyLines(path)) keys.push_back(std::move(key));
  return keys;
}

std::string ConfigToYaml(const Config& config) {
  std::string out = std::string(kResolvedHeader) + "\n";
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
  return out + kResolvedEnd + "\n";
}

}  // namespace wallfollow
