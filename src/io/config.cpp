#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <variant>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/text.hpp>

#include "../core/yaml_util.hpp"

namespace wallfollow {
namespace {

enum class Range { kAny, kPositive, kNonNegative, kProbability };

// A typed reference into a Config: how to reach the field, and the range it must lie in.
template <class T>
struct Ref {
  T& (*get)(Config&);
  Range range = Range::kAny;
};
// A named choice (an enum): its text form is read and written through these.
struct Choice {
  std::string (*get)(const Config&);
  void (*set)(Config&, const std::string&);  // throws InputError on an unknown name
  const char* expected;                      // for the error message
};
using Triple = std::array<double, 3>;
using Target =
    std::variant<Ref<double>, Ref<int>, Ref<std::uint64_t>, Ref<Triple>, Ref<std::string>, Choice>;

struct Row {
  const char* key;
  const char* units;
  Target target;
};

// A field reached from a Config through a chain of member pointers.
template <auto First, auto... Rest>
constexpr auto& Member(auto& object) {
  if constexpr (sizeof...(Rest) == 0) {
    return object.*First;
  } else {
    return Member<Rest...>(object.*First);
  }
}
template <auto... Path>
auto& At(Config& c) {
  return Member<Path...>(c);
}

// Learning, stopping and validation.
std::vector<Row> TrainRows() {
  using R = Range;
  return {
      {"train.seed", "integer", Ref<std::uint64_t>{&At<&Config::train, &TrainConfig::seed>}},
      {"train.rule", "q|sarsa|expected_sarsa|double_q",
       Choice{[](const Config& c) { return std::string(LearningRuleName(c.train.learner.rule)); },
              [](Config& c, const std::string& v) { c.train.learner.rule = ParseLearningRule(v); },
              "q, sarsa, expected_sarsa or double_q"}},
      {"train.alpha", "learning rate",
       Ref<double>{&At<&Config::train, &TrainConfig::learner, &LearnerConfig::alpha>,
                   R::kProbability}},
      {"train.gamma", "discount",
       Ref<double>{&At<&Config::train, &TrainConfig::learner, &LearnerConfig::gamma>,
                   R::kProbability}},
      {"train.epsilon0", "probability",
       Ref<double>{&At<&Config::train, &TrainConfig::epsilon0>, R::kProbability}},
      {"train.beta", "decay per episode",
       Ref<double>{&At<&Config::train, &TrainConfig::beta>, R::kProbability}},
      {"train.epsilon_min", "probability, floor of the schedule",
       Ref<double>{&At<&Config::train, &TrainConfig::epsilon_min>, R::kProbability}},
      {"train.q_init", "reward units, initial value of every entry",
       Ref<double>{&At<&Config::train, &TrainConfig::q_init>}},
      {"train.return_threshold", "reward units",
       Ref<double>{&At<&Config::train, &TrainConfig::return_threshold>}},
      {"train.max_steps", "steps per episode",
       Ref<int>{&At<&Config::train, &TrainConfig::max_steps>, R::kPositive}},
      {"train.truncate_after", "steps without a wall-following reward, 0: off",
       Ref<int>{&At<&Config::train, &TrainConfig::truncate_after>, R::kNonNegative}},
      {"train.max_episodes", "episodes",
       Ref<int>{&At<&Config::train, &TrainConfig::max_episodes>, R::kPositive}},
      {"train.max_total_steps", "steps per run, 0: no cap",
       Ref<std::uint64_t>{&At<&Config::train, &TrainConfig::max_total_steps>}},
      {"train.convergence_window", "episodes",
       Ref<int>{&At<&Config::train, &TrainConfig::convergence_window>, R::kPositive}},
      {"train.suite", "generated training courses gen:N:SEED, or empty",
       Ref<std::string>{&At<&Config::train, &TrainConfig::suite>}},
      {"train.map_weight", "share of episodes on the --map worlds when train.suite is set",
       Ref<double>{&At<&Config::train, &TrainConfig::map_weight>, R::kProbability}},
      {"train.fallback", "none|nearest, for states never visited",
       Choice{[](const Config& c) { return std::string(FallbackName(c.train.fallback)); },
              [](Config& c, const std::string& v) { c.train.fallback = ParseFallback(v); },
              "none or nearest"}},
      {"validate.every", "episodes between validation checks, 0: off",
       Ref<int>{&At<&Config::train, &TrainConfig::validation, &ValidationConfig::every>,
                R::kNonNegative}},
      {"validate.patience", "checks in a row passing every course to stop",
       Ref<int>{&At<&Config::train, &TrainConfig::validation, &ValidationConfig::patience>,
                R::kPositive}},
      {"validate.suite", "validation courses gen:N:SEED",
       Ref<std::string>{&At<&Config::train, &TrainConfig::validation, &ValidationConfig::suite>}},
  };
}

// The robot, its task and the physics.
std::vector<Row> EnvRows() {
  using R = Range;
  return {
      {"env.spawn", "origin|starts|random",
       Choice{[](const Config& c) { return std::string(SpawnModeName(c.env.spawn)); },
              [](Config& c, const std::string& v) { c.env.spawn = ParseSpawnMode(v); },
              "origin, starts or random"}},
      {"env.collision_distance", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::collision_distance>, R::kNonNegative}},
      {"env.spawn_clearance", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::spawn_clearance>, R::kNonNegative}},
      {"env.start_jitter", "m, uniform +- on x and y of a start pose",
       Ref<double>{&At<&Config::env, &EnvConfig::start_jitter>, R::kNonNegative}},
      {"env.start_jitter_yaw", "rad, uniform +- on the yaw of a start pose",
       Ref<double>{&At<&Config::env, &EnvConfig::start_jitter_yaw>, R::kNonNegative}},
      {"env.v_noise", "fraction, Gaussian stddev of the commanded speed",
       Ref<double>{&At<&Config::env, &EnvConfig::v_noise>, R::kNonNegative}},
      {"env.w_noise", "rad/s, Gaussian stddev added to the commanded turn rate",
       Ref<double>{&At<&Config::env, &EnvConfig::w_noise>, R::kNonNegative}},
      {"world.robot_radius", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::world, &WorldConfig::robot_radius>, R::kPositive}},
      {"world.robot_density", "kg/m^2",
       Ref<double>{&At<&Config::env, &EnvConfig::world, &WorldConfig::robot_density>,
                   R::kPositive}},
      {"world.control_period", "s",
       Ref<double>{&At<&Config::env, &EnvConfig::world, &WorldConfig::control_period>,
                   R::kPositive}},
      {"world.substeps", "Box2D steps per control period",
       Ref<int>{&At<&Config::env, &EnvConfig::world, &WorldConfig::substeps>, R::kPositive}},
      {"world.velocity_iterations", "iterations",
       Ref<int>{&At<&Config::env, &EnvConfig::world, &WorldConfig::velocity_iterations>,
                R::kPositive}},
      {"world.position_iterations", "iterations",
       Ref<int>{&At<&Config::env, &EnvConfig::world, &WorldConfig::position_iterations>,
                R::kPositive}},
  };
}

// The LiDAR, perception, reward, actions and the wall index.
std::vector<Row> SensorRows() {
  using R = Range;
  return {
      {"lidar.num_beams", "beams",
       Ref<int>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::num_beams>, R::kPositive}},
      {"lidar.angle_min", "rad",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::angle_min>}},
      {"lidar.angle_increment", "rad",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::angle_increment>,
                   R::kPositive}},
      {"lidar.range_min", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::range_min>, R::kNonNegative}},
      {"lidar.range_max", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::range_max>, R::kPositive}},
      {"lidar.noise_stddev", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::noise_stddev>,
                   R::kNonNegative}},
      {"lidar.dropout", "probability that a beam reports no return",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::dropout>, R::kProbability}},
      {"lidar.dropout_value", "inf|zero, what a dropped beam reads",
       Choice{
           [](const Config& c) { return std::string(DropoutValueName(c.env.lidar.dropout_value)); },
           [](Config& c, const std::string& v) {
             c.env.lidar.dropout_value = ParseDropoutValue(v);
           },
           "inf or zero"}},
      {"perception.front_from", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::front_from>}},
      {"perception.front_to", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::front_to>}},
      {"perception.front_right_from", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::front_right_from>}},
      {"perception.front_right_to", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::front_right_to>}},
      {"perception.right_from", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::right_from>}},
      {"perception.right_to", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::right_to>}},
      {"perception.close_below", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::close_below>,
                   R::kPositive}},
      {"perception.far_above", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::far_above>,
                   R::kPositive}},
      {"perception.fit_from", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::fit_from>}},
      {"perception.fit_to", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::fit_to>}},
      {"perception.fit_max_range", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::fit_max_range>,
                   R::kPositive}},
      {"perception.fit_min_points", "points",
       Ref<int>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::fit_min_points>,
                R::kPositive}},
      {"perception.aligned_within", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::aligned_within>,
                   R::kPositive}},
      {"reward.good_aligned", "reward units",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::good_aligned>}},
      {"reward.close", "reward units",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::close>}},
      {"reward.follow_step", "reward units per step",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::follow_step>}},
      {"reward.collision", "reward units",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::collision>}},
      {"actions.linear", "m/s, three values",
       Ref<Triple>{&At<&Config::env, &EnvConfig::actions, &ActionSet::linear>}},
      {"actions.angular", "rad/s, three values",
       Ref<Triple>{&At<&Config::env, &EnvConfig::actions, &ActionSet::angular>}},
  };
}

std::vector<Row> IndexRows() {
  using R = Range;
  return {
      {"index.leaf_size", "surfaces per leaf of the LiDAR's tree",
       Ref<int>{&At<&Config::index, &WallIndexConfig::leaf_size>, R::kPositive}},
      {"index.clearance_margin", "m, exact clearance up to this distance",
       Ref<double>{&At<&Config::index, &WallIndexConfig::clearance_margin>, R::kPositive}},
      {"index.visible_sets_from", "surfaces; visible sets for maps this big, 0: off",
       Ref<int>{&At<&Config::index, &WallIndexConfig::visible_sets_from>, R::kNonNegative}},
      {"index.visible_set_cell", "m, cell side of the visible sets, 0: from the map's area",
       Ref<double>{&At<&Config::index, &WallIndexConfig::visible_set_cell>, R::kNonNegative}},
      {"index.visible_set_range", "m, the longest lidar.range_max the sets serve",
       Ref<double>{&At<&Config::index, &WallIndexConfig::visible_set_range>, R::kPositive}},
  };
}

// Every field, in the order of --list-keys and config.yaml. Built once.
const std::vector<Row>& Rows() {
  static const std::vector<Row> rows = [] {
    std::vector<Row> all;
    for (const auto& part : {TrainRows(), EnvRows(), SensorRows(), IndexRows()}) {
      all.insert(all.end(), part.begin(), part.end());
    }
    return all;
  }();
  return rows;
}

// Levenshtein distance, for suggesting the key a typo meant.
size_t EditDistance(const std::string& a, const std::string& b) {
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

const Row* FindRow(const std::string& key) {
  for (const Row& r : Rows()) {
    if (key == r.key) return &r;
  }
  return nullptr;
}

// ", did you mean 'train.alpha'?" for a key within a few edits of a known one, else "".
std::string ClosestKeyHint(const std::string& key) {
  const Row* best = nullptr;
  size_t best_d = 4;  // more edits than this is not a typo
  for (const Row& r : Rows()) {
    const size_t d = EditDistance(key, r.key);
    if (d < best_d) {
      best_d = d;
      best = &r;
    }
  }
  return best == nullptr ? "" : std::string(", did you mean '") + best->key + "'?";
}

void CheckRange(double v, Range range, const std::string& where, const std::string& key) {
  const char* expected = nullptr;
  if (range == Range::kPositive && !(v > 0)) expected = "a positive value";
  if (range == Range::kNonNegative && !(v >= 0)) expected = "a non-negative value";
  if (range == Range::kProbability && !(v >= 0 && v <= 1)) expected = "a value in [0, 1]";
  if (expected != nullptr) {
    throw InputError(where, key + ": expected " + expected + ", got " + FormatDouble(v));
  }
}

// Writes one parsed value through its typed reference.
struct Setter {
  Config& config;
  const std::string& key;
  const std::string& value;
  const std::string& where;

  void operator()(const Ref<double>& r) const {
    const double v = ParseFinite(value, where, key);
    CheckRange(v, r.range, where, key);
    r.get(config) = v;
  }
  void operator()(const Ref<int>& r) const {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || errno != 0 || v < -1000000000L || v > 1000000000L) {
      throw InputError(where, key + ": expected an integer, got '" + value + "'");
    }
    CheckRange(static_cast<double>(v), r.range, where, key);
    r.get(config) = static_cast<int>(v);
  }
  void operator()(const Ref<std::uint64_t>& r) const {
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || value[0] == '-' || errno != 0) {
      throw InputError(where, key + ": expected a non-negative integer, got '" + value + "'");
    }
    r.get(config) = v;
  }
  void operator()(const Ref<Triple>& r) const {
    std::string list = value;
    if (!list.empty() && list.front() == '[' && list.back() == ']') {
      list = list.substr(1, list.size() - 2);
    }
    std::vector<double> v;
    for (const std::string& item : Split(list, ','))
      v.push_back(ParseFinite(Trim(item), where, key));
    if (v.size() != 3) {
      throw InputError(where,
                       key + ": expected three comma-separated numbers, got '" + value + "'");
    }
    r.get(config) = {v[0], v[1], v[2]};
  }
  void operator()(const Ref<std::string>& r) const { r.get(config) = value; }
  void operator()(const Choice& c) const {
    try {
      c.set(config, value);
    } catch (const InputError& e) {
      throw InputError(where, key + ": expected " + c.expected + ", got '" + value + "'");
    }
  }
};

// The text form of one value.
struct Getter {
  Config& config;
  std::string operator()(const Ref<double>& r) const { return FormatDouble(r.get(config)); }
  std::string operator()(const Ref<int>& r) const { return std::to_string(r.get(config)); }
  std::string operator()(const Ref<std::uint64_t>& r) const {
    return std::to_string(r.get(config));
  }
  std::string operator()(const Ref<Triple>& r) const {
    const Triple& t = r.get(config);
    return "[" + FormatDouble(t[0]) + ", " + FormatDouble(t[1]) + ", " + FormatDouble(t[2]) + "]";
  }
  std::string operator()(const Ref<std::string>& r) const {
    return r.get(config).empty() ? "\"\"" : r.get(config);
  }
  std::string operator()(const Choice& c) const { return c.get(config); }
};

}  // namespace

std::vector<ConfigField> ConfigFields() {
  Config c;
  std::vector<ConfigField> out;
  for (const Row& r : Rows()) out.push_back({r.key, r.units, std::visit(Getter{c}, r.target)});
  return out;
}

std::vector<std::string> PresetNames() { return {"report", "default"}; }

void ApplyPreset(Config& config, const std::string& name, const std::string& where) {
  if (name == "report") {
    config = Config{};
    return;
  }
  if (name != "default") {
    throw InputError(where, "expected a preset name (report or default), got '" + name + "'");
  }
  // The default recipe (README "Training recipes"): the report's state, action and reward
  // definitions, trained on generated courses with validation-based selection.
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
  c.train.validation.suite = "gen:18:200000";
  c.env.spawn = SpawnMode::kStarts;
  c.env.start_jitter = 0.15;
  c.env.start_jitter_yaw = 0.3;
  config = c;
}

Config ResolveConfig(const ConfigSources& sources) {
  Config config;
  ApplyPreset(config, sources.preset);
  if (!sources.file.empty()) LoadConfigFile(config, sources.file);
  if (sources.seed) config.train.seed = *sources.seed;
  if (sources.max_episodes) config.train.max_episodes = *sources.max_episodes;
  if (!sources.spawn.empty()) SetConfigValue(config, "env.spawn", sources.spawn, "--spawn");
  for (const auto& s : sources.sets) ApplySetting(config, s);
  ValidateConfig(config);
  return config;
}

void SetConfigValue(Config& config, const std::string& key, const std::string& raw,
                    const std::string& where) {
  const Row* row = FindRow(key);
  if (row == nullptr) {
    throw InputError(where, "unknown key '" + key + "'" + ClosestKeyHint(key) +
                                " (wallfollow-train --list-keys lists them)");
  }
  const std::string value = Trim(raw);
  std::visit(Setter{config, key, value, where}, row->target);
}

std::string GetConfigValue(const Config& config, const std::string& key) {
  const Row* row = FindRow(key);
  if (row == nullptr) throw InputError(key, "a configuration key");
  Config copy = config;
  return std::visit(Getter{copy}, row->target);
}

void ApplySetting(Config& config, const std::string& assignment, const std::string& where) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(where, "expected key=value, got '" + assignment + "'");
  }
  SetConfigValue(config, Trim(assignment.substr(0, eq)), assignment.substr(eq + 1), where);
}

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

std::string ConfigToYaml(const Config& config) {
  Config copy = config;
  std::string out = "# wallfollow resolved configuration\n";
  std::string section;
  for (const Row& r : Rows()) {
    const std::string key = r.key;
    const std::string sec = key.substr(0, key.find('.'));
    if (sec != section) {
      out += sec + ":\n";
      section = sec;
    }
    out += "  " + key.substr(key.find('.') + 1) + ": " + std::visit(Getter{copy}, r.target) +
           "  # " + r.units + "\n";
  }
  return out;
}

namespace {

// Limits of what the simulator represents: Box2D works in float32 and our step counters in int.
void ValidateRanges(const Config& c) {
  const auto at_most = [](const char* key, double v, double max, const char* why) {
    if (!(v <= max)) {
      throw InputError("config", std::string(key) + ": expected at most " + FormatDouble(max) +
                                     " (" + why + "), got " + FormatDouble(v));
    }
  };
  const EnvConfig& e = c.env;
  at_most("world.robot_radius", e.world.robot_radius, 10, "meters");
  at_most("world.robot_density", e.world.robot_density, 1e6, "kg/m^2");
  at_most("world.control_period", e.world.control_period, 10, "seconds");
  at_most("world.velocity_iterations", e.world.velocity_iterations, 1000, "iterations");
  at_most("world.position_iterations", e.world.position_iterations, 1000, "iterations");
  for (double v : e.actions.linear) at_most("actions.linear", v, 10, "m/s");
  for (double w : e.actions.angular) at_most("actions.angular", std::abs(w), 10, "|rad/s|");
  at_most("lidar.range_max", e.lidar.range_max, 1000, "meters");
  at_most("lidar.noise_stddev", e.lidar.noise_stddev, 10, "meters");
  at_most("lidar.angle_increment", e.lidar.angle_increment, 2 * std::numbers::pi, "radians");
  at_most("lidar.angle_min", std::abs(e.lidar.angle_min), 2 * std::numbers::pi, "|radians|");
  at_most("env.collision_distance", e.collision_distance, c.index.clearance_margin,
          "index.clearance_margin, the distance up to which clearance is exact");
  at_most("env.spawn_clearance", e.spawn_clearance, 1000, "meters");
  at_most("env.start_jitter", e.start_jitter, 100, "meters");
  at_most("env.start_jitter_yaw", e.start_jitter_yaw, std::numbers::pi, "radians");
  at_most("env.v_noise", e.v_noise, 10, "fraction");
  at_most("env.w_noise", e.w_noise, 100, "rad/s");
  at_most("index.clearance_margin", c.index.clearance_margin, 100, "meters");
  at_most("index.leaf_size", c.index.leaf_size, 1024, "surfaces");
  at_most("index.visible_set_range", c.index.visible_set_range, 1000, "meters");
  if (c.index.visible_set_cell != 0 &&
      (c.index.visible_set_cell < 0.05 || c.index.visible_set_cell > 100)) {
    throw InputError("config",
                     "index.visible_set_cell: expected 0 (automatic) or from 0.05 to 100 meters, "
                     "got " +
                         FormatDouble(c.index.visible_set_cell));
  }
  at_most("perception.aligned_within", e.perception.aligned_within, 90, "degrees");
  at_most("perception.fit_min_points", e.perception.fit_min_points, e.lidar.num_beams,
          "lidar.num_beams");
  const PerceptionConfig& p = e.perception;
  const std::pair<const char*, std::pair<double, double>> sectors[] = {
      {"perception.front", {p.front_from, p.front_to}},
      {"perception.front_right", {p.front_right_from, p.front_right_to}},
      {"perception.right", {p.right_from, p.right_to}},
      {"perception.fit", {p.fit_from, p.fit_to}}};
  for (const auto& [name, s] : sectors) {
    if (!(s.first <= s.second) || s.first < -180 || s.second > 180) {
      throw InputError("config", std::string(name) + "_from/_to: expected -180 <= from <= to <= " +
                                     "180 degrees, got " + FormatDouble(s.first) + " and " +
                                     FormatDouble(s.second));
    }
  }
  at_most("train.max_steps", c.train.max_steps, 1e9, "steps");
  at_most("train.return_threshold", std::abs(c.train.return_threshold), 1e300, "reward units");
}

}  // namespace

void ValidateConfig(const Config& c) {
  const auto fail = [](const std::string& key, const std::string& what) {
    throw InputError("config", key + ": expected " + what);
  };
  if (!(c.env.lidar.range_min < c.env.lidar.range_max))
    fail("lidar.range_min", "less than lidar.range_max");
  if (!(c.env.perception.close_below <= c.env.perception.far_above)) {
    fail("perception.close_below", "at most perception.far_above");
  }
  if (c.env.lidar.num_beams > 100000) fail("lidar.num_beams", "at most 100000 beams");
  if (c.env.lidar.angle_increment < 1e-5) {
    fail("lidar.angle_increment", "at least 1e-5 radians");
  }
  if (c.env.world.substeps > 1000) fail("world.substeps", "at most 1000");
  for (double v : c.env.actions.linear) {
    if (v < 0) fail("actions.linear", "non-negative speeds");
  }
  if (c.env.world.control_period / c.env.world.substeps > 0.5) {
    fail("world.substeps", "a Box2D step of at most 0.5 s");
  }
  if (!(c.train.epsilon_min <= c.train.epsilon0)) {
    fail("train.epsilon_min", "at most train.epsilon0");
  }
  ValidateRanges(c);
}

}  // namespace wallfollow
