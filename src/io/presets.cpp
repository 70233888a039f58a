#include <algorithm>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/robot_profile.hpp>
#include <wallfollow/text.hpp>

// The named recipes a configuration starts from, and the order its sources apply in.
namespace wallfollow {

std::vector<std::string> PresetNames() { return {"report", "default"}; }

void ApplyPreset(Config& config, const std::string& name, const std::string& where) {
  if (name == "report") {
    config = Config{};
    return;
  }
  if (name != "default") {
    throw InputError(where, "expected a preset name (report or default), got '" + name + "'");
  }
  // The default recipe (docs/training.md): the report's state and action definitions (with a
  // narrower Close band) and its reward plus progress and front-penalty terms, trained on generated
  // courses with count-based exploration, validation-based selection under noisy ranges and a table
  // repair on the training courses after training (docs/learning-study.md measures each choice).
  Config c;
  c.train.suite = "gen:90:100000";
  c.train.map_weight = 0.2;
  c.train.epsilon_min = 0.05;
  c.train.truncate_after = 150;
  c.train.max_steps = 3000;
  c.train.max_episodes = 6000;
  c.train.max_total_steps = 300000;
  c.train.fallback = UnvisitedFallback::kNearest;
  c.train.validation.every = 50;
  c.train.validation.patience = 3;
  c.train.validation.suite = "gen:36:200000";
  c.train.validation.quality = ValidationQuality::kSpeed;
  c.train.validation.noise_stddev = 0.02;
  c.train.validation.dropout = 0.05;
  c.train.min_tries = 10;
  c.train.learner.alpha_start = 1;
  c.train.repair.budget = 50000;
  c.train.repair.noisy = false;
  // A sector's minimum is Close below 0.35 m instead of the report's 0.5 m (0.05 m beyond the
  // collision distance): the Good band the tables follow a wall in reaches nearer it
  // (docs/learning-study.md, eleventh round).
  c.env.perception.close_below = 0.35;
  c.env.reward.progress = 300;
  c.env.reward.front_penalty = 3000;
  c.env.reward.streak_cap = 20;
  c.env.spawn = SpawnMode::kStarts;
  c.env.start_jitter = 0.15;
  c.env.start_jitter_yaw = 0.3;
  config = c;
}

Config ResolveConfig(const ConfigSources& sources) {
  Config config;
  ApplyPreset(config, sources.preset);
  if (!sources.robot.empty()) ApplyRobot(config, sources.robot);
  if (!sources.file.empty()) LoadConfigFile(config, sources.file);
  if (sources.seed) config.train.seed = *sources.seed;
  if (sources.max_episodes) config.train.max_episodes = *sources.max_episodes;
  if (!sources.spawn.empty()) SetConfigValue(config, "env.spawn", sources.spawn, "--spawn");
  // A key set twice (--set, Python settings) is refused: which value did the user mean?
  std::vector<std::string> keys;
  for (const auto& s : sources.sets) {
    const std::string key = Trim(s.substr(0, s.find('=')));
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) {
      throw InputError("--set", key + ": each key once, but it is given again ('" + s + "')");
    }
    keys.push_back(key);
    ApplySetting(config, s);
  }
  try {
    ValidateConfig(config);
  } catch (const InputError& e) {
    throw NamedByConfigFile(sources, e);
  }
  return config;
}

InputError NamedByConfigFile(const ConfigSources& sources, const InputError& e) {
  if (sources.file.empty()) return e;
  // "config: KEY: ..." or "KEY: ..." (train.suite's spec check).
  const bool generic = e.where() == "config";
  const std::string message =
      generic ? std::string(e.what()).substr(e.where().size() + 2) : std::string(e.what());
  const std::string field = generic ? message.substr(0, message.find_first_of(":/")) : e.where();
  const auto names = [&](const std::string& k) { return k.rfind(field, 0) == 0; };
  for (const std::string& s : sources.sets) {
    if (names(Trim(s.substr(0, s.find('='))))) return e;
  }
  for (const auto& [key, line] : ConfigFileKeyLines(sources.file)) {
    if (names(key)) return InputError(sources.file, line, message);
  }
  return e;
}

std::vector<std::string> GivenConfigKeys(const ConfigSources& sources) {
  std::vector<std::string> keys;
  if (!sources.robot.empty()) {
    for (const RobotProfile& p : RobotProfiles()) {
      for (const auto& [key, value] : p.settings) keys.push_back(key);
    }
  }
  if (!sources.file.empty()) {
    for (const std::string& key : ConfigFileKeys(sources.file)) keys.push_back(key);
  }
  if (sources.seed) keys.emplace_back("train.seed");
  if (sources.max_episodes) keys.emplace_back("train.max_episodes");
  if (!sources.spawn.empty()) keys.emplace_back("env.spawn");
  for (const auto& s : sources.sets) keys.push_back(Trim(s.substr(0, s.find('='))));
  return keys;
}

}  // namespace wallfollow
