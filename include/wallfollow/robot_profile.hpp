#pragma once

#include <string>
#include <utility>
#include <vector>
#include <wallfollow/config.hpp>

namespace wallfollow {

// A robot the simulator can stand in for: its body, LiDAR, speeds, and the distance bands and
// collision distance that suit its size. A profile is applied over a preset (ConfigSources::robot)
// and under a configuration file and --set.
struct RobotProfile {
  std::string name;         // "triton", "turtlebot3_burger"
  std::string description;  // one line, for --help and the docs
  // Factor on the recipe's lengths that are not the robot's own (start jitter, spawn clearance)
  // and on the generated training and validation courses (gen:N:SEED:SCALE): 1 for the report's
  // robot.
  double length_scale = 1.0;
  // "key", "value" in ConfigToYaml's text form: the fields the profile sets outright.
  std::vector<std::pair<std::string, std::string>> settings;
  // The shipped courses (maps/<name>.yaml) that wallfollow-train --eval runs it on.
  std::vector<std::string> courses;
  std::string map;  // the shipped map wallfollow-train trains it on without --map
};

// Every profile, the report's Triton first.
const std::vector<RobotProfile>& RobotProfiles();
// The names of RobotProfiles(), in order.
std::vector<std::string> RobotNames();
// The profile called `name`. Throws InputError naming `where` for an unknown name.
const RobotProfile& FindRobot(const std::string& name, const std::string& where = "--robot");

// Applies profile `name` to `config` (a preset's): scales the recipe's lengths and generated
// suites by its length_scale, then sets its fields; a distance band that the preset sets to other
// than the report's is scaled as the profile scales the report's (the Triton keeps it). Throws
// InputError naming `where`.
void ApplyRobot(Config& config, const std::string& name, const std::string& where = "--robot");

// The suite spec `spec` with its generated courses scaled by `scale`: "gen:N" becomes
// "gen:N:900000:0.4"; a spec that is not generated, or already has a scale, or scale 1, is
// returned as it is.
std::string ScaledSuiteSpec(const std::string& spec, double scale);

// The name of the first profile whose fields all equal `config`'s, or "custom". The distance
// bands (perception.close_below, far_above, fit_max_range) are the recipe's and are not compared:
// the default recipe's bands are not the report's.
std::string MatchingRobot(const Config& config);

// `config`'s perception with the distance bands of its robot's profile (the report's, scaled to
// the robot) in place of the recipe's; a custom robot's own. The PD reference follows these, so
// that it is the same controller whatever bands a table was trained with.
PerceptionConfig ProfileBands(const Config& config);

}  // namespace wallfollow
