#include <cmath>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/robot_profile.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {

const std::vector<RobotProfile>& RobotProfiles() {
  // The Triton's values are the defaults of every config struct (the report's robot); they are
  // listed so that a profile says what it is. The TurtleBot3 Burger: ROBOTIS' published radius
  // (0.105 m) and speeds (up to 0.22 m/s), its LDS-01 (360 beams, 0.12-3.5 m), and the report's
  // bands and collision distance scaled by 0.4 (Good 0.2-0.4 m, collision 0.12 m): its
  // 5 m world has gaps of about half a meter between pillars and walls.
  static const std::vector<RobotProfile> profiles = {
      {"triton",
       "the report's robot: radius 0.1 m, 360-beam LiDAR 0.2-10 m, 0.2-0.8 m/s, Good band 0.5-1 m",
       1.0,
       {{"world.robot_radius", "0.1"},
        {"lidar.num_beams", "360"},
        {"lidar.angle_min", "0"},
        {"lidar.angle_increment", "0.017453292519943295"},
        {"lidar.range_min", "0.2"},
        {"lidar.range_max", "10"},
        {"perception.close_below", "0.5"},
        {"perception.far_above", "1"},
        {"perception.fit_max_range", "3"},
        {"env.collision_distance", "0.3"},
        {"actions.linear", "[0.2, 0.5, 0.8]"},
        {"actions.angular", "[-0.7853981633974483, 0, 0.7853981633974483]"}},
       {"straight", "inside_corner", "outside_corner", "i_turn", "u_turn", "largemaze"},
       "largemaze"},
      {"turtlebot3_burger",
       "ROBOTIS TurtleBot3 Burger: radius 0.105 m, LDS-01 360 beams 0.12-3.5 m, 0.05-0.22 m/s, "
       "Good band 0.2-0.4 m",
       0.4,
       {{"world.robot_radius", "0.105"},
        {"lidar.num_beams", "360"},
        {"lidar.angle_min", "0"},
        {"lidar.angle_increment", "0.017453292519943295"},
        {"lidar.range_min", "0.12"},
        {"lidar.range_max", "3.5"},
        {"perception.close_below", "0.2"},
        {"perception.far_above", "0.4"},
        {"perception.fit_max_range", "1.2"},
        {"env.collision_distance", "0.12"},
        {"actions.linear", "[0.05, 0.13, 0.22]"},
        {"actions.angular", "[-0.7853981633974483, 0, 0.7853981633974483]"}},
       {"turtlebot3_world"},
       "turtlebot3_world"},
  };
  return profiles;
}

std::vector<std::string> RobotNames() {
  std::vector<std::string> names;
  for (const auto& p : RobotProfiles()) names.push_back(p.name);
  return names;
}

const RobotProfile& FindRobot(const std::string& name, const std::string& where) {
  std::string names;
  for (const auto& p : RobotProfiles()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw InputError(where, "expected a robot profile (" + names + "), got '" + name + "'");
}

std::string ScaledSuiteSpec(const std::string& spec, double scale) {
  if (spec.find('+') != std::string::npos) {
    // Every part kept, an empty one too: "+gen:1" must stay refusable, not become "gen:1".
    std::string out;
    bool first = true;
    for (const std::string& part : Split(spec, '+', EmptyItems::kKeep)) {
      out += (first ? "" : "+") + ScaledSuiteSpec(part, scale);
      first = false;
    }
    return out;
  }
  const auto gen = ParseGenSpec(spec, "suite");
  if (!gen || scale == 1.0 || gen->scale != 1.0) return spec;
  return spec.substr(0, 4) + std::to_string(gen->count) + ":" + std::to_string(gen->first_seed) +
         ":" + FormatDouble(scale);
}

namespace {

// The profile fields that are the recipe's distance bands (a profile lists the report's, scaled
// to its size), not the robot's own body, sensor or speeds.
struct Band {
  const char* key;
  double PerceptionConfig::*field;
};
constexpr Band kBands[] = {{"perception.close_below", &PerceptionConfig::close_below},
                           {"perception.far_above", &PerceptionConfig::far_above},
                           {"perception.fit_max_range", &PerceptionConfig::fit_max_range}};

const Band* FindBand(const std::string& key) {
  for (const Band& b : kBands) {
    if (key == b.key) return &b;
  }
  return nullptr;
}

}  // namespace

void ApplyRobot(Config& config, const std::string& name, const std::string& where) {
  const RobotProfile& p = FindRobot(name, where);
  config.env.start_jitter *= p.length_scale;
  config.env.spawn_clearance *= p.length_scale;
  config.train.suite = ScaledSuiteSpec(config.train.suite, p.length_scale);
  config.train.validation.suite = ScaledSuiteSpec(config.train.validation.suite, p.length_scale);
  const PerceptionConfig report;
  for (const auto& [key, value] : p.settings) {
    const Band* band = FindBand(key);
    double* v = band != nullptr ? &(config.env.perception.*band->field) : nullptr;
    if (v != nullptr && *v != report.*band->field) {
      // A band of the preset's own (the default recipe's close_below) is scaled with the robot
      // as the profile scales the report's, to the micrometer (0.35 m: 0.14 m for the
      // TurtleBot, not 0.13999999999999999); unchanged by the Triton's.
      Config profile;
      SetConfigValue(profile, key, value, where + " " + name);
      const double scale = profile.env.perception.*band->field / report.*band->field;
      if (scale != 1.0) *v = std::round(*v * scale * 1e6) / 1e6;
      continue;
    }
    SetConfigValue(config, key, value, where + " " + name);
  }
}

std::string MatchingRobot(const Config& config) {
  for (const auto& p : RobotProfiles()) {
    bool all = true;
    for (const auto& [key, value] : p.settings) {
      if (FindBand(key) != nullptr) continue;  // the recipe's bands, not the robot's
      Config expected = config;
      SetConfigValue(expected, key, value, "robot");
      all = all && GetConfigValue(expected, key) == GetConfigValue(config, key);
    }
    if (all) return p.name;
  }
  return "custom";
}

PerceptionConfig ProfileBands(const Config& config) {
  PerceptionConfig out = config.env.perception;
  const std::string robot = MatchingRobot(config);
  if (robot == "custom") return out;
  Config profile;
  ApplyRobot(profile, robot, "robot");
  for (const Band& b : kBands) out.*b.field = profile.env.perception.*b.field;
  return out;
}

}  // namespace wallfollow
