#pragma once

#include <string>
#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/trainer.hpp>

namespace wallfollow {

// Everything a training or evaluation run is configured by. Every field is addressable as
// "section.field" (e.g. "train.alpha", "lidar.range_max") from a YAML file or --set.
struct Config {
  EnvConfig env;
  TrainConfig train;
};

// One addressable field of a Config.
struct ConfigField {
  std::string key;    // "section.field"
  std::string units;  // for --help and the README
};

// The keys of every field, in a stable order.
std::vector<ConfigField> ConfigFields();

// Sets `key` from its text form, checking type and range. `where` names the origin in errors
// ("--set", "run.yaml:12"). Throws InputError.
void SetConfigValue(Config& config, const std::string& key, const std::string& value,
                    const std::string& where);

// Applies "key=value".
void ApplySetting(Config& config, const std::string& assignment,
                  const std::string& where = "--set");

// Reads a YAML file of sections ("train: {alpha: 0.3}") onto `config`. Throws InputError.
void LoadConfigFile(Config& config, const std::string& path);
void ParseConfigYaml(Config& config, const std::string& text, const std::string& source);

// The fully resolved configuration as YAML, loadable by LoadConfigFile.
std::string ConfigToYaml(const Config& config);

// Checks cross-field consistency (e.g. range_min < range_max). Throws InputError.
void ValidateConfig(const Config& config);

}  // namespace wallfollow
