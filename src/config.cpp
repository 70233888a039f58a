#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>

namespace wallfollow {
namespace {

enum class Range { kAny, kPositive, kNonNegative, kProbability };

struct Field {
  const char* key;
  const char* units;
  // Exactly one of these points into the Config.
  double* d = nullptr;
  int* i = nullptr;
  std::uint64_t* u = nullptr;
  SpawnMode* spawn = nullptr;
  std::array<double, 3>* triple = nullptr;
  Range range = Range::kAny;
};

std::vector<Field> Fields(Config& c) {
  EnvConfig& e = c.env;
  TrainConfig& t = c.train;
  using R = Range;
  return {
      {"train.seed", "integer", nullptr, nullptr, &t.seed},
      {"train.alpha", "learning rate", &t.learner.alpha, nullptr, nullptr, nullptr, nullptr,
       R::kProbability},
      {"train.gamma", "discount", &t.learner.gamma, nullptr, nullptr, nullptr, nullptr,
       R::kProbability},
      {"train.epsilon0", "probability", &t.epsilon0, nullptr, nullptr, nullptr, nullptr,
       R::kProbability},
      {"train.beta", "decay per episode", &t.beta, nullptr, nullptr, nullptr, nullptr,
       R::kProbability},
      {"train.return_threshold", "reward units", &t.return_threshold},
      {"train.max_steps", "steps", nullptr, &t.max_steps, nullptr, nullptr, nullptr, R::kPositive},
      {"train.max_episodes", "episodes", nullptr, &t.max_episodes, nullptr, nullptr, nullptr,
       R::kPositive},
      {"train.convergence_window", "episodes", nullptr, &t.convergence_window, nullptr, nullptr,
       nullptr, R::kPositive},
      {"env.spawn", "origin|starts|random", nullptr, nullptr, nullptr, &e.spawn},
      {"env.collision_distance", "m", &e.collision_distance, nullptr, nullptr, nullptr, nullptr,
       R::kNonNegative},
      {"env.spawn_clearance", "m", &e.spawn_clearance, nullptr, nullptr, nullptr, nullptr,
       R::kNonNegative},
      {"world.robot_radius", "m", &e.world.robot_radius, nullptr, nullptr, nullptr, nullptr,
       R::kPositive},
      {"world.robot_density", "kg/m^2", &e.world.robot_density, nullptr, nullptr, nullptr, nullptr,
       R::kPositive},
      {"world.control_period", "s", &e.world.control_period, nullptr, nullptr, nullptr, nullptr,
       R::kPositive},
      {"world.substeps", "Box2D steps per control period", nullptr, &e.world.substeps, nullptr,
       nullptr, nullptr, R::kPositive},
      {"world.velocity_iterations", "iterations", nullptr, &e.world.velocity_iterations, nullptr,
       nullptr, nullptr, R::kPositive},
      {"world.position_iterations", "iterations", nullptr, &e.world.position_iterations, nullptr,
       nullptr, nullptr, R::kPositive},
      {"lidar.num_beams", "beams", nullptr, &e.lidar.num_beams, nullptr, nullptr, nullptr,
       R::kPositive},
      {"lidar.angle_min", "rad", &e.lidar.angle_min},
      {"lidar.angle_increment", "rad", &e.lidar.angle_increment, nullptr, nullptr, nullptr, nullptr,
       R::kPositive},
      {"lidar.range_min", "m", &e.lidar.range_min, nullptr, nullptr, nullptr, nullptr,
       R::kNonNegative},
      {"lidar.range_max", "m", &e.lidar.range_max, nullptr, nullptr, nullptr, nullptr,
       R::kPositive},
      {"lidar.noise_stddev", "m", &e.lidar.noise_stddev, nullptr, nullptr, nullptr, nullptr,
       R::kNonNegative},
      {"perception.front_from", "deg", &e.perception.front_from},
      {"perception.front_to", "deg", &e.perception.front_to},
      {"perception.front_right_from", "deg", &e.perception.front_right_from},
      {"perception.front_right_to", "deg", &e.perception.front_right_to},
      {"perception.right_from", "deg", &e.perception.right_from},
      {"perception.right_to", "deg", &e.perception.right_to},
      {"perception.close_below", "m", &e.perception.close_below, nullptr, nullptr, nullptr, nullptr,
       R::kPositive},
      {"perception.far_above", "m", &e.perception.far_above, nullptr, nullptr, nullptr, nullptr,
       R::kPositive},
      {"perception.fit_from", "deg", &e.perception.fit_from},
      {"perception.fit_to", "deg", &e.perception.fit_to},
      {"perception.fit_max_range", "m", &e.perception.fit_max_range, nullptr, nullptr, nullptr,
       nullptr, R::kPositive},
      {"perception.fit_min_points", "points", nullptr, &e.perception.fit_min_points, nullptr,
       nullptr, nullptr, R::kPositive},
      {"perception.aligned_within", "deg", &e.perception.aligned_within, nullptr, nullptr, nullptr,
       nullptr, R::kPositive},
      {"reward.good_aligned", "reward units", &e.reward.good_aligned},
      {"reward.close", "reward units", &e.reward.close},
      {"reward.follow_step", "reward units per step", &e.reward.follow_step},
      {"reward.collision", "reward units", &e.reward.collision},
      {"actions.linear", "m/s, three values", nullptr, nullptr, nullptr, nullptr,
       &e.actions.linear},
      {"actions.angular", "rad/s, three values", nullptr, nullptr, nullptr, nullptr,
       &e.actions.angular},
  };
}

double ParseDouble(const std::string& text, const std::string& where, const std::string& key) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) {
    throw InputError(where, key + ": expected a finite number, got '" + text + "'");
  }
  return v;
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

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

}  // namespace

std::vector<ConfigField> ConfigFields() {
  Config c;
  std::vector<ConfigField> out;
  for (const Field& f : Fields(c)) out.push_back({f.key, f.units});
  return out;
}

void SetConfigValue(Config& config, const std::string& key, const std::string& raw,
                    const std::string& where) {
  const std::string value = Trim(raw);
  for (const Field& f : Fields(config)) {
    if (key != f.key) continue;
    if (f.d != nullptr) {
      const double v = ParseDouble(value, where, key);
      CheckRange(v, f.range, where, key);
      *f.d = v;
    } else if (f.i != nullptr) {
      char* end = nullptr;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || v < -1000000000L || v > 1000000000L) {
        throw InputError(where, key + ": expected an integer, got '" + value + "'");
      }
      CheckRange(static_cast<double>(v), f.range, where, key);
      *f.i = static_cast<int>(v);
    } else if (f.u != nullptr) {
      char* end = nullptr;
      const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || value[0] == '-') {
        throw InputError(where, key + ": expected a non-negative integer, got '" + value + "'");
      }
      *f.u = v;
    } else if (f.spawn != nullptr) {
      try {
        *f.spawn = ParseSpawnMode(value);
      } catch (const InputError&) {
        throw InputError(where, key + ": expected origin, starts or random, got '" + value + "'");
      }
    } else if (f.triple != nullptr) {
      std::string list = value;
      if (!list.empty() && list.front() == '[' && list.back() == ']')
        list = list.substr(1, list.size() - 2);
      std::istringstream ss(list);
      std::string item;
      std::vector<double> v;
      while (std::getline(ss, item, ',')) v.push_back(ParseDouble(Trim(item), where, key));
      if (v.size() != 3) {
        throw InputError(where,
                         key + ": expected three comma-separated numbers, got '" + value + "'");
      }
      *f.triple = {v[0], v[1], v[2]};
    }
    return;
  }
  throw InputError(where, "unknown key '" + key + "' (see wallfollow-train --help for the keys)");
}

void ApplySetting(Config& config, const std::string& assignment, const std::string& where) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(where, "expected key=value, got '" + assignment + "'");
  }
  SetConfigValue(config, Trim(assignment.substr(0, eq)), assignment.substr(eq + 1), where);
}

void ParseConfigYaml(Config& config, const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line + 1, "malformed YAML (" + e.msg + ")");
  }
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
      } else {
        throw InputError(where, key + ": expected a value");
      }
      SetConfigValue(config, key, value, where);
    }
  }
}

void LoadConfigFile(Config& config, const std::string& path) {
  ParseConfigYaml(config, ReadFile(path), path);
}

std::string ConfigToYaml(const Config& config) {
  Config copy = config;
  std::string out = "# wallfollow resolved configuration\n";
  std::string section;
  for (const Field& f : Fields(copy)) {
    const std::string key = f.key;
    const std::string sec = key.substr(0, key.find('.'));
    if (sec != section) {
      out += sec + ":\n";
      section = sec;
    }
    out += "  " + key.substr(key.find('.') + 1) + ": ";
    if (f.d != nullptr) out += FormatDouble(*f.d);
    if (f.i != nullptr) out += std::to_string(*f.i);
    if (f.u != nullptr) out += std::to_string(*f.u);
    if (f.spawn != nullptr) out += SpawnModeName(*f.spawn);
    if (f.triple != nullptr) {
      out += "[" + FormatDouble((*f.triple)[0]) + ", " + FormatDouble((*f.triple)[1]) + ", " +
             FormatDouble((*f.triple)[2]) + "]";
    }
    out += "  # " + std::string(f.units) + "\n";
  }
  return out;
}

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
  if (c.env.world.substeps > 1000) fail("world.substeps", "at most 1000");
  for (double v : c.env.actions.linear) {
    if (v < 0) fail("actions.linear", "non-negative speeds");
  }
  if (c.env.world.control_period / c.env.world.substeps > 0.5) {
    fail("world.substeps", "a Box2D step of at most 0.5 s");
  }
}

}  // namespace wallfollow
