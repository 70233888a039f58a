#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/trainer.hpp>
#include <wallfollow/wall_index.hpp>

namespace wallfollow {

// Everything a training or evaluation run is configured by. Every field is addressable as
// "section.field" (e.g. "train.alpha", "lidar.range_max") from a YAML file or --set. A
// default-constructed Config is the report's recipe (Table II); presets change it (ApplyPreset).
struct Config {
  EnvConfig env;
  TrainConfig train;
  WallIndexConfig index;
};

// One addressable field of a Config.
struct ConfigField {
  std::string key;            // "section.field"
  std::string units;          // for --list-keys and the README
  std::string default_value;  // as ConfigToYaml writes it, for the report preset
};

// The keys of every field, in a stable order.
std::vector<ConfigField> ConfigFields();

// The recipes a run can start from: "report" (the report's experiment, bit for bit) and
// "default" (the measured default recipe, README "Training recipes").
std::vector<std::string> PresetNames();
// Replaces `config` by the named preset. Throws InputError naming `where` for an unknown name.
void ApplyPreset(Config& config, const std::string& name, const std::string& where = "--preset");

// Where a program's configuration comes from, lowest precedence first: the preset, the robot
// profile, the file, the dedicated flags, then every --set in order.
struct ConfigSources {
  std::string preset = "default";     // see PresetNames()
  std::string robot;                  // a robot profile (robot_profile.hpp; "": the preset's)
  std::string file;                   // a YAML configuration file ("": none)
  std::optional<std::uint64_t> seed;  // --seed
  std::optional<int> max_episodes;    // --max-episodes
  std::string spawn;                  // --spawn ("": unchanged)
  std::vector<std::string> sets;      // --set KEY=VALUE, applied in order
};
// The resolved and validated configuration. Throws InputError naming the source of a bad value.
Config ResolveConfig(const ConfigSources& sources);
// `e`, an error about a field ("config: KEY: ..." or one whose where() is the key, such as
// train.suite's), named by the --config file and the line of the key when the file gave it and
// --set did not ("c.yaml:2: train.suite: ..."); otherwise `e` itself. A value checked only after
// the configuration is resolved (a train.suite folder read when training starts) is named so too.
InputError NamedByConfigFile(const ConfigSources& sources, const InputError& e);

// The fields `sources` set beyond the preset: every field a robot profile decides (when a robot is
// named, whichever: naming one decides them all), those of the configuration file, --seed,
// --max-episodes, --spawn and the --set keys.
std::vector<std::string> GivenConfigKeys(const ConfigSources& sources);

// Sets `key` from its text form, checking type and range. `where` names the origin in errors
// ("--set", "run.yaml:12"). Throws InputError.
void SetConfigValue(Config& config, const std::string& key, const std::string& value,
                    const std::string& where);

// The text form of `key`'s value, as ConfigToYaml writes it. Throws InputError for an unknown key.
std::string GetConfigValue(const Config& config, const std::string& key);

// Applies "key=value".
void ApplySetting(Config& config, const std::string& assignment,
                  const std::string& where = "--set");

// Reads a YAML file of sections ("train: {alpha: 0.3}") onto `config`. Throws InputError.
void LoadConfigFile(Config& config, const std::string& path);
// The keys ("section.field") a configuration file sets, in file order.
std::vector<std::string> ConfigFileKeys(const std::string& path);
// The same with the line of each key (1-based).
std::vector<std::pair<std::string, int>> ConfigFileKeyLines(const std::string& path);
void ParseConfigYaml(Config& config, const std::string& text, const std::string& source);

// The fully resolved configuration as YAML, loadable by LoadConfigFile.
std::string ConfigToYaml(const Config& config);

// Checks cross-field consistency (e.g. range_min < range_max). Throws InputError.
void ValidateConfig(const Config& config);

}  // namespace wallfollow
