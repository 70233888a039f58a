#include <gtest/gtest.h>

#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/robot_profile.hpp>

namespace wallfollow {
namespace {

Config Resolved(const std::string& preset, const std::string& robot) {
  ConfigSources s;
  s.preset = preset;
  s.robot = robot;
  return ResolveConfig(s);
}

TEST(RobotProfile, TritonIsThePresetsOwnRobot) {
  for (const std::string& preset : PresetNames()) {
    EXPECT_EQ(ConfigToYaml(Resolved(preset, "triton")), ConfigToYaml(Resolved(preset, "")))
        << preset;
    EXPECT_EQ(MatchingRobot(Resolved(preset, "")), "triton");
  }
}

TEST(RobotProfile, TurtleBotSetsItsBodySensorSpeedsAndBands) {
  const Config c = Resolved("default", "turtlebot3_burger");
  EXPECT_DOUBLE_EQ(c.env.world.robot_radius, 0.105);
  EXPECT_EQ(c.env.lidar.num_beams, 360);
  EXPECT_DOUBLE_EQ(c.env.lidar.range_min, 0.12);
  EXPECT_DOUBLE_EQ(c.env.lidar.range_max, 3.5);
  EXPECT_DOUBLE_EQ(c.env.actions.linear[0], 0.05);
  EXPECT_DOUBLE_EQ(c.env.actions.linear[2], 0.22);
  EXPECT_EQ(c.env.perception.close_below, 0.14);  // the default's band, scaled (to the um)
  EXPECT_DOUBLE_EQ(c.env.perception.far_above, 0.4);
  EXPECT_DOUBLE_EQ(c.env.collision_distance, 0.12);
  // The recipe's own lengths and its generated courses are scaled with it.
  const Config d = Resolved("default", "");
  EXPECT_DOUBLE_EQ(c.env.start_jitter, 0.4 * d.env.start_jitter);
  EXPECT_EQ(c.train.suite, "gen:90:100000:0.4");
  EXPECT_EQ(c.train.validation.suite, "gen:36:200000:0.4");
  EXPECT_EQ(MatchingRobot(c), "turtlebot3_burger");
}

TEST(RobotProfile, FileAndSetStillOverrideIt) {
  ConfigSources s;
  s.robot = "turtlebot3_burger";
  s.sets = {"perception.far_above=0.5"};
  const Config c = ResolveConfig(s);
  EXPECT_DOUBLE_EQ(c.env.perception.far_above, 0.5);
  // The bands are the recipe's: still the TurtleBot, whose PD reference keeps its own bands.
  EXPECT_EQ(MatchingRobot(c), "turtlebot3_burger");
  EXPECT_DOUBLE_EQ(ProfileBands(c).far_above, 0.4);
  s.sets = {"world.robot_radius=0.12"};
  EXPECT_EQ(MatchingRobot(ResolveConfig(s)), "custom");
}

TEST(RobotProfile, ThePresetsOwnBandsAreScaledWithTheRobot) {
  const Config d = Resolved("default", "");
  const Config report = Resolved("report", "");
  ASSERT_NE(d.env.perception.close_below, report.env.perception.close_below);
  // The TurtleBot scales the default's band as it scales the report's (0.5 -> 0.2).
  const Config tb = Resolved("default", "turtlebot3_burger");
  EXPECT_NEAR(tb.env.perception.close_below, d.env.perception.close_below * 0.4, 1e-6);
  EXPECT_DOUBLE_EQ(tb.env.perception.far_above, 0.4);
  EXPECT_DOUBLE_EQ(Resolved("report", "turtlebot3_burger").env.perception.close_below, 0.2);
  // The PD reference's bands are the robot's whatever the recipe's.
  EXPECT_DOUBLE_EQ(ProfileBands(d).close_below, 0.5);
  EXPECT_DOUBLE_EQ(ProfileBands(tb).close_below, 0.2);
  EXPECT_DOUBLE_EQ(ProfileBands(tb).fit_max_range, 1.2);
}

TEST(RobotProfile, UnknownNamesAreRefusedWithTheChoices) {
  try {
    Resolved("default", "roomba");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("triton, turtlebot3_burger"), std::string::npos)
        << e.what();
  }
}

TEST(RobotProfile, SuiteSpecsScaleOnlyGeneratedUnscaledSuites) {
  EXPECT_EQ(ScaledSuiteSpec("gen:180", 0.4), "gen:180:900000:0.4");
  EXPECT_EQ(ScaledSuiteSpec("gen:180:5:0.5", 0.4), "gen:180:5:0.5");
  EXPECT_EQ(ScaledSuiteSpec("maps/", 0.4), "maps/");
  EXPECT_EQ(ScaledSuiteSpec("gen:180", 1.0), "gen:180");
  EXPECT_EQ(ScaledSuiteSpec("", 0.4), "");
}

}  // namespace
}  // namespace wallfollow
