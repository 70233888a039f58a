#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/policy.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

using testing::ErrorOf;

QTable Numbered() {
  QTable q;
  for (size_t i = 0; i < q.values.size(); ++i) q.values[i] = 0.1 * static_cast<double>(i) - 7;
  return q;
}

Config TurtleBot() {
  ConfigSources s;
  s.robot = "turtlebot3_burger";
  return ResolveConfig(s);
}

// The JSON of a policy, edited by `edit`, parsed back.
Policy Edited(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(PolicyToJson(MakePolicy(Numbered(), Config{})));
  edit(j);
  return ParsePolicyJson(j.dump(), "p.json");
}

TEST(Policy, RoundTripsTheTableAndSettingsExactly) {
  const Policy p = MakePolicy(Numbered(), TurtleBot());
  EXPECT_EQ(p.robot, "turtlebot3_burger");
  const Policy back = ParsePolicyJson(PolicyToJson(p), "p.json");
  EXPECT_EQ(back.q.values, p.q.values);
  EXPECT_EQ(back.settings, p.settings);
  EXPECT_EQ(back.robot, p.robot);
}

TEST(Policy, ApplyingItGivesTheTrainingSettings) {
  const Policy p = MakePolicy(Numbered(), TurtleBot());
  Config c;  // the report preset
  ApplyPolicy(p, c, {});
  for (const std::string& key : PolicyKeys()) {
    EXPECT_EQ(GetConfigValue(c, key), GetConfigValue(TurtleBot(), key)) << key;
  }
}

TEST(Policy, ContradictingSettingsAreRefusedAndAgreeingOnesKept) {
  const Policy p = MakePolicy(Numbered(), TurtleBot());
  Config user;
  ApplySetting(user, "perception.close_below=0.3");
  const std::string e = ErrorOf([&] { ApplyPolicy(p, user, {"perception.close_below"}); });
  // The default recipe's band (0.35 m) scaled for the TurtleBot.
  EXPECT_NE(e.find("perception.close_below: the table was trained with 0.14"), std::string::npos)
      << e;
  Config agreeing;
  ApplySetting(agreeing, "perception.close_below=0.14");
  ApplySetting(agreeing, "lidar.noise_stddev=0.02");  // not a policy setting: kept
  ApplyPolicy(p, agreeing, {"perception.close_below", "lidar.noise_stddev"});
  EXPECT_DOUBLE_EQ(agreeing.env.lidar.noise_stddev, 0.02);
  EXPECT_DOUBLE_EQ(agreeing.env.perception.far_above, 0.4);
}

TEST(Policy, ASettingGivenAtThePresetsValueStillContradictsTheTable) {
  // A TurtleBot3 table evaluated with --robot triton, or --set perception.far_above=1: the values
  // are the preset's own, but the user gave them, and the table was not trained with them.
  const Policy p = MakePolicy(Numbered(), TurtleBot());
  ConfigSources robot;
  robot.preset = "report";
  robot.robot = "triton";
  Config c = ResolveConfig(robot);
  EXPECT_NE(ErrorOf([&] { ApplyPolicy(p, c, GivenConfigKeys(robot)); }).find("trained with"),
            std::string::npos);
  ConfigSources set;
  set.preset = "report";
  set.sets = {"perception.far_above=1"};
  c = ResolveConfig(set);
  EXPECT_NE(ErrorOf([&] {
              ApplyPolicy(p, c, GivenConfigKeys(set));
            }).find("perception.far_above: the table was trained with 0.4"),
            std::string::npos);
  // Not given: the policy's values are applied.
  c = ResolveConfig(ConfigSources{});
  ApplyPolicy(p, c, GivenConfigKeys(ConfigSources{}));
  EXPECT_DOUBLE_EQ(c.env.perception.far_above, 0.4);
}

TEST(Policy, AStartingTableMustHaveBeenTrainedWithTheRunsSettings) {
  const Policy p = MakePolicy(Numbered(), TurtleBot());
  EXPECT_NO_THROW(CheckPolicyMatches(p, TurtleBot(), "this run trains with"));
  EXPECT_NE(ErrorOf([&] {
              CheckPolicyMatches(p, Config{}, "this run trains with");
            }).find("but this run trains with"),
            std::string::npos);
}

TEST(Policy, AnUnknownFieldANumberBeyondADoubleOrALayoutWithoutBeamsInASectorIsRefused) {
  const auto error = [](const std::function<void(nlohmann::json&)>& edit) {
    return ErrorOf([&] { Edited(edit); });
  };
  EXPECT_NE(error([](nlohmann::json& j) { j["comment"] = "hi"; }).find("p.json: comment"),
            std::string::npos);
  // 10 beams over 10 degrees: the right sectors never read a wall.
  EXPECT_NE(error([](nlohmann::json& j) {
              j["settings"]["lidar.num_beams"] = 10;
            }).find("p.json: settings: lidar.num_beams/angle_min/angle_increment"),
            std::string::npos);
  EXPECT_NE(error([](nlohmann::json& j) {
              j["settings"]["lidar.range_max"] = 0.5;
            }).find("p.json: settings: lidar.range_max"),
            std::string::npos);
  std::string text = PolicyToJson(MakePolicy(Numbered(), Config{}));
  text.insert(text.find("\"qtable\": [\n    [") + 17, "1e400, ");
  EXPECT_NE(ErrorOf([&] { ParsePolicyJson(text, "p.json"); }).find("p.json: a JSON policy file"),
            std::string::npos);
}

TEST(Policy, AShapeThatDoesNotFitTheSettingsIsRefused) {
  EXPECT_NE(ErrorOf([] { Edited([](auto& j) { j["qtable"].erase(80); }); })
                .find("qtable: expected 81 rows (one per state) of 9 values (one per action), "
                      "found 80 rows"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              Edited([](auto& j) { j["qtable"][3].erase(8); });
            }).find("found row 3 with 8 values"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { Edited([](auto& j) { j["qtable"][3][2] = "x"; }); }).find("qtable[3][2]"),
            std::string::npos);
  // Actions renamed by other speeds than the settings' are another table's.
  EXPECT_NE(ErrorOf([] {
              Edited([](auto& j) { j["settings"]["actions.linear"] = {0.05, 0.13, 0.22}; });
            }).find("actions[0]: expected 'v0.05_w-0.785'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              Edited([](auto& j) { j["states"].erase(0); });
            }).find("states: expected 81 state names, found 80"),
            std::string::npos);
}

TEST(Policy, MalformedFilesNameTheField) {
  EXPECT_NE(ErrorOf([] { ParsePolicyJson("{", "p.json"); }).find("p.json: a JSON policy file"),
            std::string::npos);
  // nlohmann would keep the last of two keys silently.
  EXPECT_EQ(ErrorOf([] { ParsePolicyJson("{\"format\": 1, \"format\": 2}", "p.json"); }),
            "p.json: each key once in a JSON object, but 'format' is given again");
  // An escaped NUL ended the text in C++: "tri\u0000ton" was the robot triton.
  EXPECT_NE(ErrorOf([] {
              ParsePolicyJson("{\"robot\": \"tri\\u0000ton\"}", "p.json");
            }).find("p.json: a JSON policy file (a NUL character"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParsePolicyJson("{\"a\\u0000\": 1}", "p.json"); }).find("NUL"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ParsePolicyJson("{\"format\": \"x\"}", "p.json");
            }).find("\"format\": \"wallfollow-policy\""),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { Edited([](auto& j) { j["version"] = 2; }); }).find("version: expected 1"),
            std::string::npos);
  // 1.0 == 1 to nlohmann and to Python; the Python loader refuses it, so this one does too.
  EXPECT_NE(
      ErrorOf([] { Edited([](auto& j) { j["version"] = 1.0; }); }).find("version: expected 1"),
      std::string::npos);
  EXPECT_NE(ErrorOf([] {
              Edited([](auto& j) { j["settings"].erase("lidar.range_min"); });
            }).find("settings.lidar.range_min: missing"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              Edited([](auto& j) { j["settings"]["train.alpha"] = 0.3; });
            }).find("settings.train.alpha: not a policy setting"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              Edited([](auto& j) { j["settings"]["lidar.range_min"] = "near"; });
            }).find("settings.lidar.range_min: expected a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              Edited([](auto& j) { j["settings"]["lidar.range_max"] = -1; });
            }).find("lidar.range_max"),
            std::string::npos);
}

}  // namespace
}  // namespace wallfollow
