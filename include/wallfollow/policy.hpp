#pragma once

#include <string>
#include <utility>
#include <vector>
#include <wallfollow/config.hpp>
#include <wallfollow/qtable.hpp>

namespace wallfollow {

// A policy artefact: a Q-table together with the settings it was trained with, so that whoever
// runs it (wallfollow-eval, the Python TableController, the ROS nodes) perceives and acts as the
// trainer did. Written by wallfollow-train as policy.json beside qtable.csv and qtable.npy;
// docs/policy.md describes the format.
struct Policy {
  QTable q;
  std::string robot;  // the matching robot profile (MatchingRobot), or "custom"; informational
  // PolicyKeys() with their values, in ConfigToYaml's text form.
  std::vector<std::pair<std::string, std::string>> settings;
  std::string source;  // the file it was read from ("" when made in memory)
};

constexpr const char* kPolicyFileName = "policy.json";
constexpr const char* kPolicyFormat = "wallfollow-policy";
constexpr int kPolicyVersion = 1;

// The configuration fields a table depends on: the robot's body and control period, the
// collision distance, the LiDAR layout, perception (sectors and bands) and the actions.
std::vector<std::string> PolicyKeys();

// The policy of table `q` trained with `config`.
Policy MakePolicy(const QTable& q, const Config& config);

// policy.json: format, version, robot, settings, the state and action names in index order and
// the table (one row of 9 values per state, exact round trip).
std::string PolicyToJson(const Policy& policy);

// Parses policy.json, checking the format, every setting (type and range), the state and action
// names against the settings and the table's shape (81 x 9). Throws InputError naming the file
// and the field.
Policy ParsePolicyJson(const std::string& text, const std::string& source);
Policy LoadPolicy(const std::string& path);

// The path of policy.json in the folder of `table_path`, or "" if there is none.
std::string PolicyBeside(const std::string& table_path);

// Sets the policy's fields in `config`. `given` are the fields the user's own settings set
// (GivenConfigKeys of --robot, --config and --set): one of them whose value in `config` is not
// the policy's is refused, naming it, since the table was not trained for it, even when the value
// is the preset's (--robot triton for a TurtleBot3 policy). Throws InputError.
void ApplyPolicy(const Policy& policy, Config& config, const std::vector<std::string>& given);

// Refuses (InputError naming the policy file and the field) a policy whose settings are not those
// of `config`: a table to train on from (--init-qtable) must have been trained for the same robot,
// LiDAR, perception and actions.
void CheckPolicyMatches(const Policy& policy, const Config& config, const std::string& use);

}  // namespace wallfollow
