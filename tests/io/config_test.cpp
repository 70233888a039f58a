#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

using testing::ErrorOf;

TEST(Config, DefaultsAreTableTwo) {
  const Config c;
  EXPECT_DOUBLE_EQ(c.train.learner.alpha, 0.2);
  EXPECT_DOUBLE_EQ(c.train.learner.gamma, 0.9);
  EXPECT_DOUBLE_EQ(c.train.epsilon0, 0.9);
  EXPECT_DOUBLE_EQ(c.train.beta, 0.985);
  EXPECT_DOUBLE_EQ(c.train.return_threshold, 50000);
  EXPECT_EQ(c.train.max_steps, 50000);
  EXPECT_EQ(c.train.max_episodes, 3000);
}

TEST(Config, SetParsesEveryKind) {
  Config c;
  ApplySetting(c, "train.alpha=0.35");
  ApplySetting(c, "world.substeps=4");
  ApplySetting(c, "env.spawn=origin");
  ApplySetting(c, "actions.linear=0.1,0.3,0.6");
  ApplySetting(c, "train.seed=12345678901");
  EXPECT_DOUBLE_EQ(c.train.learner.alpha, 0.35);
  EXPECT_EQ(c.env.world.substeps, 4);
  EXPECT_EQ(c.env.spawn, SpawnMode::kOrigin);
  EXPECT_DOUBLE_EQ(c.env.actions.linear[2], 0.6);
  EXPECT_EQ(c.train.seed, 12345678901ull);
}

TEST(Config, AKeySetTwiceOrAValueInAnotherNotationIsRefused) {
  ConfigSources s;
  s.sets = {"train.alpha=0.1", "train.alpha =0.2"};
  EXPECT_EQ(ErrorOf([&] { ResolveConfig(s); }),
            "--set: train.alpha: each key once, but it is given again ('train.alpha =0.2')");
  Config c;
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "train.alpha=0x0.8p0"); }).find("finite number"),
            std::string::npos);
  // " -5" would wrap to 2^64 - 5 as a seed.
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "train.seed= -5"); }).find("non-negative integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "train.max_episodes=1e3"); }).find("an integer"),
            std::string::npos);
  ApplySetting(c, "train.alpha= 0.3 ");
  EXPECT_DOUBLE_EQ(c.train.learner.alpha, 0.3);
}

// The repair holds a case per course and draw and a ring of window states: 1e9 draws ended in
// std::bad_alloc, a window of 1e9 steps took 1.9 GB.
TEST(Config, TheRepairsCountsThatAllocateAreBounded) {
  for (const auto& [set, message] : std::vector<std::pair<std::string, std::string>>{
           {"train.repair_draws=1001", "train.repair_draws: expected at most 1000 runs per course"},
           {"train.repair_window=100001", "train.repair_window: expected at most 100000 steps"}}) {
    Config c;
    ApplySetting(c, set);
    EXPECT_NE(ErrorOf([&] { ValidateConfig(c); }).find(message), std::string::npos) << set;
  }
  Config c;
  ApplySetting(c, "train.repair_draws=1000");
  ApplySetting(c, "train.repair_window=100000");
  EXPECT_NO_THROW(ValidateConfig(c));
}

TEST(Config, RejectsUnknownKeysAndNonsenseValues) {
  Config c;
  EXPECT_EQ(
      ErrorOf([&] { ApplySetting(c, "train.alfa=0.3"); }),
      "--set: unknown key 'train.alfa', did you mean 'train.alpha'? (wallfollow-train --list-keys "
      "lists them)");
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "train.alpha=nan"); }).find("finite number"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "train.alpha=1.5"); }).find("[0, 1]"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "lidar.range_max=-1"); }).find("positive"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "world.substeps=2.5"); }).find("integer"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf([&] { ApplySetting(c, "env.spawn=anywhere"); }).find("origin, starts or random"),
      std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "alpha"); }).find("key=value"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "actions.linear=1,2"); }).find("three"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(c.train.learner.alpha, 0.2);
}

TEST(Config, YamlFileNamesTheLineOfABadValue) {
  Config c;
  const std::string e =
      ErrorOf([&] { ParseConfigYaml(c, "train:\n  alpha: 0.3\n  gamma: lots\n", "run.yaml"); });
  EXPECT_EQ(e, "run.yaml:3: train.gamma: expected a finite number, got 'lots'");
  EXPECT_DOUBLE_EQ(c.train.learner.alpha, 0.3);
}

TEST(Config, AnOutOfRangeValueOfAConfigFileIsNamedByTheFileAndLine) {
  // Range checks run once every source is applied: a value the file gave is named by the file
  // and the key's line (not "config"; the line was missing), one --set gave by --set.
  testing::TempDir dir;
  std::ofstream(dir / "c.yaml") << "lidar:\n  num_beams: 1000000000\n";
  ConfigSources s;
  s.file = dir / "c.yaml";
  EXPECT_EQ(ErrorOf([&] { ResolveConfig(s); }).rfind(dir / "c.yaml" + ":2: lidar.num_beams: ", 0),
            0u)
      << ErrorOf([&] { ResolveConfig(s); });
  std::ofstream(dir / "c.yaml") << "train:\n  alpha: 0.3\nperception:\n  front_from: 400\n";
  EXPECT_EQ(
      ErrorOf([&] { ResolveConfig(s); }).rfind(dir / "c.yaml" + ":4: perception.front_from/_to", 0),
      0u);
  std::ofstream(dir / "c.yaml") << "train:\n  suite: gen:abc\n";
  EXPECT_EQ(ErrorOf([&] {
              ResolveConfig(s);
            }).rfind(dir / "c.yaml" + ":2: train.suite: expected gen:", 0),
            0u);
  // An error found after the configuration is resolved (a train.suite folder, read as training
  // starts) is named so too.
  std::ofstream(dir / "c.yaml") << "train:\n  alpha: 0.3\n  suite: 5\n";
  EXPECT_STREQ(NamedByConfigFile(s, InputError("train.suite", "5: a readable file")).what(),
               (dir / "c.yaml" + ":3: train.suite: 5: a readable file").c_str());
  s.sets = {"train.suite=gen:0"};
  EXPECT_EQ(ErrorOf([&] { ResolveConfig(s); }).rfind("train.suite: ", 0), 0u);
  EXPECT_STREQ(NamedByConfigFile(s, InputError("train.suite", "5: a readable file")).what(),
               "train.suite: 5: a readable file");
}

TEST(Config, DuplicateKeysAndAliasesAreRefusedWithTheirLine) {
  Config c;
  EXPECT_EQ(
      ErrorOf([&] { ParseConfigYaml(c, "train:\n  alpha: 0.3\n  alpha: 0.4\n", "run.yaml"); }),
      "run.yaml:3: each key once in a mapping, but 'alpha' is given again");
  EXPECT_EQ(ErrorOf([&] {
              ParseConfigYaml(c, "train:\n  alpha: 0.3\nenv: {}\ntrain:\n  gamma: 0.5\n",
                              "run.yaml");
            }),
            "run.yaml:4: each key once in a mapping, but 'train' is given again");
  // The same key in two sections is two keys.
  EXPECT_NO_THROW(ParseConfigYaml(c, "train:\n  seed: 3\nvalidate:\n  suite: x\n", "ok.yaml"));
  // Aliases would let a small file expand without bound (the "billion laughs").
  std::string laughs = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char k = 'b'; k <= 'j'; ++k) {
    laughs += std::string(1, k) + ": &" + k + " [*" + static_cast<char>(k - 1) + ", *" +
              static_cast<char>(k - 1) + "]\n";
  }
  EXPECT_NE(
      ErrorOf([&] { ParseConfigYaml(c, laughs, "l.yaml"); }).find("l.yaml:2: no YAML aliases"),
      std::string::npos);
}

// yaml-cpp converts UTF-16 and expands %TAG handles silently; neither is a wallfollow file.
TEST(Config, UtfSixteenNulBytesAndTagDirectivesAreRefusedInOneLine) {
  Config c;
  const std::string text = "train:\n  alpha: 0.3\n";
  std::string utf16 = "\xFF\xFE";
  for (char ch : text) utf16 += std::string{ch, '\0'};
  EXPECT_EQ(ErrorOf([&] { ParseConfigYaml(c, utf16, "w.yaml"); }),
            "w.yaml: UTF-8 text, but the file is UTF-16 or UTF-32 (convert it, e.g. iconv -f "
            "UTF-16 -t UTF-8)");
  EXPECT_EQ(
      ErrorOf([&] { ParseConfigYaml(c, utf16.substr(2), "w.yaml"); }).rfind("w.yaml: UTF-8", 0),
      0u);
  EXPECT_EQ(ErrorOf([&] {
              ParseConfigYaml(c, text + std::string(1, '\0'), "n.yaml");
            }).rfind("n.yaml:3: text without NUL bytes", 0),
            0u);
  EXPECT_EQ(
      ErrorOf([&] { ParseConfigYaml(c, "%TAG !e! tag:x.org,2000:\n---\n" + text, "t.yaml"); }),
      "t.yaml:1: no %TAG directive (tags mean nothing in a wallfollow file)");
  EXPECT_NO_THROW(ParseConfigYaml(c, "%YAML 1.2\n---\n" + text, "ok.yaml"));
}

// A trailing or doubled comma is an item left out, not a shorter list.
TEST(Config, ListsWithAnEmptyItemAndTheSuiteFormsInErrors) {
  ConfigSources s;
  for (const char* bad : {"actions.linear=0.2,0.5,0.8,", "actions.linear=[0.2,0.5,0.8,]",
                          "actions.linear=0.2,,0.5"}) {
    s.sets = {bad};
    EXPECT_NE(ErrorOf([&] { ResolveConfig(s); }).find("actions.linear: expected a finite number"),
              std::string::npos)
        << bad;
  }
  // In a file, a list is only for a three-value field, and each item is one number.
  Config c;
  EXPECT_EQ(ErrorOf([&] { ParseConfigYaml(c, "train:\n  alpha: [0.1]\n", "l.yaml"); }),
            "l.yaml:2: train.alpha: expected one value, not a list");
  for (const char* bad :
       {"[\"\", 0.2, 0.5, 0.8]", "[\"0.2,0.5\", 0.8]", "[[0.2, 0.5, 0.8]]", "[0.2, , 0.8]"}) {
    EXPECT_NE(ErrorOf([&] {
                ParseConfigYaml(c, std::string("actions:\n  linear: ") + bad, "l.yaml");
              }).rfind("l.yaml:2: actions.linear: expected", 0),
              std::string::npos)
        << bad;
  }
  EXPECT_NO_THROW(
      ParseConfigYaml(c, "actions:\n  linear:\n    - 0.1\n    - 0.4\n    - 0.7\n", "l.yaml"));
  EXPECT_DOUBLE_EQ(c.env.actions.linear[2], 0.7);
  s.sets = {"validate.suite=maps"};
  EXPECT_NE(ErrorOf([&] { ResolveConfig(s); }).find("bld:N[:SEED[:SCALE]], several joined by '+'"),
            std::string::npos);
}

TEST(Config, AQuoteTheFileEndsInsideIsRefusedWithItsLine) {
  Config c;
  // yaml-cpp would read both as closed at the end of the file: rule 'q' and a run that trains.
  EXPECT_EQ(ErrorOf([&] { ParseConfigYaml(c, "train:\n  rule: \"q\n", "run.yaml"); }),
            "run.yaml:2: a closing \" for the quoted value that starts here (the file ends "
            "inside it)");
  EXPECT_EQ(ErrorOf([&] {
              ParseConfigYaml(c, "train:\n  rule: 'q''\n", "run.yaml");
            }).rfind("run.yaml:2: a closing '", 0),
            0u);
  EXPECT_EQ(ErrorOf([&] {
              ParseConfigYaml(c, "\xEF\xBB\xBFtrain:\n  rule: \"q\\\"\n", "b.yaml");
            }).rfind("b.yaml:2: a closing \"", 0),
            0u);
  // Escaped and doubled quotes inside closed values, keys and flow mappings are fine.
  EXPECT_NO_THROW(ParseConfigYaml(c, "train:\n  rule: 'q'\n  \"seed\": 3\n", "ok.yaml"));
  EXPECT_NO_THROW(ParseConfigYaml(c, "\xEF\xBB\xBFtrain: {\"rule\": \"q\"}\n", "ok.yaml"));
}

TEST(Config, ResolvedYamlRoundTrips) {
  Config c;
  ApplySetting(c, "train.alpha=0.123456789");
  ApplySetting(c, "lidar.noise_stddev=0.02");
  ApplySetting(c, "env.spawn=random");
  ApplySetting(c, "actions.angular=-1,0,1");
  Config back;
  ParseConfigYaml(back, ConfigToYaml(c), "resolved.yaml");
  EXPECT_EQ(ConfigToYaml(back), ConfigToYaml(c));
  EXPECT_DOUBLE_EQ(back.train.learner.alpha, 0.123456789);
  EXPECT_EQ(back.env.spawn, SpawnMode::kRandom);
  // A copy cut at any byte, at a line break too (a shorter valid YAML file), is refused with the
  // line it ends on; one written before the end line (the old first line) still loads.
  const std::string text = ConfigToYaml(c);
  for (size_t cut = 40; cut < text.size() - 2; cut += 7) {
    Config part;
    const std::string error =
        ErrorOf([&] { ParseConfigYaml(part, text.substr(0, cut), "r.yaml"); });
    EXPECT_EQ(error.rfind("r.yaml:", 0), 0u) << cut << ": " << error;
    EXPECT_NE(error.find("cut short"), std::string::npos) << cut << ": " << error;
  }
  const size_t break_at = text.find("\nlidar:") + 1;
  EXPECT_EQ(ErrorOf([&] { ParseConfigYaml(back, text.substr(0, break_at), "r.yaml"); })
                .rfind("r.yaml:" +
                           std::to_string(std::count(text.begin(), text.begin() + break_at, '\n')) +
                           ": its last line '# end'",
                       0),
            0u);
  const std::string old_file =
      "# wallfollow resolved configuration\ntrain:\n  alpha: 0.3  # learning rate\n";
  EXPECT_NO_THROW(ParseConfigYaml(back, old_file, "old.yaml"));
  EXPECT_DOUBLE_EQ(back.train.learner.alpha, 0.3);
}

TEST(Config, ValidateCatchesInconsistentRanges) {
  Config c;
  ApplySetting(c, "lidar.range_min=5");
  ApplySetting(c, "lidar.range_max=4");
  EXPECT_THROW(ValidateConfig(c), InputError);
}

TEST(Config, EligibilityTracesOnlyForQAndSarsa) {
  Config c;
  ApplySetting(c, "train.lambda=0.9");
  ApplySetting(c, "train.explore_starts=0.5");
  ApplySetting(c, "train.min_tries=10");
  ApplySetting(c, "train.alpha_start=1");
  ValidateConfig(c);
  ApplySetting(c, "train.rule=sarsa");
  ValidateConfig(c);
  ApplySetting(c, "train.rule=double_q");
  EXPECT_EQ(ErrorOf([&] { ValidateConfig(c); }),
            "config: train.lambda: expected 0 with train.rule double_q (eligibility traces are for "
            "q and sarsa)");
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "train.lambda=1.5"); }).find("[0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "train.min_tries=-1"); }).find("non-negative"),
            std::string::npos);
}

TEST(Config, ValidationTieBreakAndNoiseAreChecked) {
  Config c;
  EXPECT_EQ(c.train.validation.quality, ValidationQuality::kGood);
  ApplySetting(c, "validate.quality=speed");
  ApplySetting(c, "validate.noise_stddev=0.02");
  ApplySetting(c, "validate.dropout=0.05");
  EXPECT_EQ(c.train.validation.quality, ValidationQuality::kSpeed);
  EXPECT_EQ(c.train.validation.noise_stddev, 0.02);
  EXPECT_EQ(c.train.validation.dropout, 0.05);
  ValidateConfig(c);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "validate.quality=fast"); }).find("good or speed"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "validate.dropout=1.5"); }).find("[0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "validate.noise_stddev=-1"); }).find("non-negative"),
            std::string::npos);
}

TEST(Config, FrontPenaltyAndStreakCapAreNonNegative) {
  Config c;
  ApplySetting(c, "reward.front_penalty=300");
  ApplySetting(c, "reward.streak_cap=20");
  ValidateConfig(c);
  EXPECT_EQ(c.env.reward.front_penalty, 300);
  EXPECT_EQ(c.env.reward.streak_cap, 20);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "reward.front_penalty=-1"); }).find("non-negative"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(c, "reward.streak_cap=-3"); }).find("non-negative"),
            std::string::npos);
}

TEST(Config, ValidateRefusesWhatTheSimulatorCannotRepresent) {
  for (const char* bad :
       {"world.robot_density=1e300", "actions.angular=1e300,0,-1e300", "env.collision_distance=2",
        "perception.right_to=-110", "perception.front_to=200", "lidar.range_max=1e9",
        "lidar.angle_increment=1e-300", "index.visible_set_cell=0.01",
        // Positive, but nothing in float32: a step of no time, a robot of no size.
        "world.control_period=1e-300", "world.robot_radius=1e-9", "lidar.range_max=1e-300"}) {
    Config c;
    ApplySetting(c, bad);
    EXPECT_THROW(ValidateConfig(c), InputError) << bad;
  }
  Config ok;
  ApplyPreset(ok, "default");
  EXPECT_NO_THROW(ValidateConfig(ok));
}

TEST(Config, ALidarLayoutEveryPerceptionReadsAndSuiteSpecsAreCheckedWhenSet) {
  const auto error = [](const std::vector<std::string>& sets) {
    ConfigSources s;
    s.preset = "report";
    s.sets = sets;
    return ErrorOf([&] { ResolveConfig(s); });
  };
  EXPECT_NE(error({"lidar.num_beams=10"}).find("the front_right (-60 to -30 degrees) sector"),
            std::string::npos);
  EXPECT_NE(error({"lidar.angle_increment=0.0001"}).find("holds none"), std::string::npos);
  EXPECT_NE(error({"lidar.range_max=0.5"}).find("lidar.range_max: expected at least"),
            std::string::npos);
  // Named whether or not validation runs (the report preset has validate.every 0).
  EXPECT_NE(error({"validate.suite=gen:27:18446744073709551615"}).find("validate.suite"),
            std::string::npos);
  EXPECT_NE(error({"train.suite=gen:2:18446744073709551615"}).find("train.suite"),
            std::string::npos);
  EXPECT_NE(error({"world.control_period=5"}).find("world.control_period / world.substeps"),
            std::string::npos);
  EXPECT_EQ(error({"lidar.num_beams=720", "lidar.angle_increment=0.00872664625997165"}), "");
}

TEST(Config, GivenKeysAreThoseTheSourcesSet) {
  testing::TempDir dir;
  std::ofstream(dir / "c.yaml") << "train:\n  alpha: 0.3\nlidar:\n  range_max: 8\n";
  ConfigSources s;
  s.file = dir / "c.yaml";
  s.sets = {"perception.far_above=1.2"};
  s.seed = 3;
  const auto keys = GivenConfigKeys(s);
  for (const char* k : {"train.alpha", "lidar.range_max", "perception.far_above", "train.seed"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  }
  EXPECT_EQ(std::find(keys.begin(), keys.end(), "perception.close_below"), keys.end());
  s.robot = "triton";  // naming a robot decides every field a profile sets
  const auto with_robot = GivenConfigKeys(s);
  EXPECT_NE(std::find(with_robot.begin(), with_robot.end(), "perception.close_below"),
            with_robot.end());
}

}  // namespace
}  // namespace wallfollow
