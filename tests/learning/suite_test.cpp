#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <wallfollow/config.hpp>
#include <wallfollow/controller.hpp>
#include <wallfollow/course_gen.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/repair.hpp>
#include <wallfollow/robot_profile.hpp>
#include <wallfollow/suite.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

TEST(CourseGen, IsDeterministicAndEveryCourseIsSolvable) {
  for (int f = 0; f < kNumCourseFamilies; ++f) {
    for (std::uint64_t seed : {900000ull, 4242ull}) {
      const GeneratedCourse a = GenerateCourse(f, seed), b = GenerateCourse(f, seed);
      EXPECT_EQ(a.yaml, b.yaml) << a.name;
      EXPECT_EQ(a.gray, b.gray) << a.name;
      EXPECT_TRUE(a.solved) << a.name << " after " << a.attempts << " drafts";
      EXPECT_EQ(a.family, kCourseFamilies[f]);
      const Map m = CourseMap(a);
      ASSERT_EQ(m.tasks.size(), 1u);
      EXPECT_EQ(m.tasks[0].name, a.name);
    }
    EXPECT_NE(GenerateCourse(f, 1).yaml, GenerateCourse(f, 2).yaml) << kCourseFamilies[f];
  }
}

TEST(CourseGen, WrittenFilesLoadAsTheSameMap) {
  testing::TempDir dir;
  for (int f = 0; f <= kBuildingFamilyIndex; ++f) {
    const GeneratedCourse c = GenerateCourse(f, 77);
    const Map written = LoadMap(WriteCourse(c, dir.path().string()));
    const Map memory = CourseMap(c);
    EXPECT_EQ(written.surfaces.size(), memory.surfaces.size()) << c.name;
    EXPECT_EQ(written.boxes.size(), memory.boxes.size()) << c.name;
    EXPECT_EQ(written.circles.size(), memory.circles.size()) << c.name;
    EXPECT_DOUBLE_EQ(written.tasks[0].goal.center.x, memory.tasks[0].goal.center.x) << c.name;
    // A building course keeps the map it imported when drawn: the same as its files give.
    ASSERT_EQ(written.tasks.size(), memory.tasks.size()) << c.name;
    ASSERT_EQ(written.starts.size(), memory.starts.size()) << c.name;
    for (size_t k = 0; k < written.tasks.size(); ++k) {
      EXPECT_EQ(written.tasks[k].name, memory.tasks[k].name);
      EXPECT_EQ(written.tasks[k].start.yaw, memory.tasks[k].start.yaw);
      EXPECT_EQ(written.tasks[k].goal.center.y, memory.tasks[k].goal.center.y);
      EXPECT_EQ(written.tasks[k].time_limit, memory.tasks[k].time_limit);
      EXPECT_EQ(written.starts[k].x, memory.starts[k].x);
    }
    for (size_t k = 0; k < written.surfaces.size() && k < memory.surfaces.size(); ++k) {
      EXPECT_EQ(written.surfaces[k].a.x, memory.surfaces[k].a.x) << c.name;
      EXPECT_EQ(written.surfaces[k].b.y, memory.surfaces[k].b.y) << c.name;
    }
    EXPECT_EQ(written.lower.x, memory.lower.x) << c.name;
    EXPECT_EQ(written.upper.y, memory.upper.y) << c.name;
  }
}

TEST(CourseGen, ReferenceControllerFailsWhenTheGoalIsMoved) {
  // The solvability check can fail: a goal moved into the wall's far side is not reached.
  GeneratedCourse c = GenerateCourse(2, 5);  // a wall end
  Map m = CourseMap(c);
  m.tasks[0].goal.center = {-2.5, -3.0};
  const WallIndex index(m);
  Env env(index, EnvConfig{});
  const TaskResult r = EvaluateTask(env, PdController(), m.tasks[0], 0, false);
  EXPECT_FALSE(r.success);
}

TEST(CourseGen, BuildingCoursesAreTurnedGridsWithSeveralSolvableTasks) {
  const GeneratedCourse a = GenerateCourse(kBuildingFamilyIndex, 300000);
  EXPECT_EQ(a.yaml, GenerateCourse(kBuildingFamilyIndex, 300000).yaml);
  EXPECT_EQ(a.gray, GenerateCourse(kBuildingFamilyIndex, 300000).gray);
  EXPECT_NE(a.gray, GenerateCourse(kBuildingFamilyIndex, 300001).gray);
  EXPECT_EQ(a.family, kBuildingFamily);
  EXPECT_EQ(a.name, "building-300000");
  EXPECT_TRUE(a.solved);
  const Map m = CourseMap(a);
  ASSERT_GE(m.tasks.size(), 2u);
  EXPECT_EQ(m.starts.size(), m.tasks.size());
  EXPECT_EQ(m.tasks[0].name, "building-300000-0");
  // Every task is one the PD controller drives to its goal.
  const WallIndex index(m);
  Env env(index, EnvConfig{});
  for (const Task& t : m.tasks) {
    EXPECT_TRUE(EvaluateTask(env, PdController(), t, 0, false).success) << t.name;
  }
  // Turned: the walls' surfaces are not all parallel to the grid (a staircase simplified).
  const bool slanted = std::any_of(m.surfaces.begin(), m.surfaces.end(), [](const Surface& s) {
    const double dx = std::abs(s.b.x - s.a.x), dy = std::abs(s.b.y - s.a.y);
    return std::min(dx, dy) > 0.2;
  });
  EXPECT_TRUE(slanted);
}

TEST(PdConfigFor, TheReportsRobotGetsTheReportsController) {
  const PdConfig a = PdConfigFor(PerceptionConfig{}, ActionSet{}), b;
  for (auto [x, y] : {std::pair{a.target, b.target},
                      {a.kp, b.kp},
                      {a.kd, b.kd},
                      {a.cruise, b.cruise},
                      {a.slow, b.slow},
                      {a.front_guard, b.front_guard},
                      {a.slow_over, b.slow_over},
                      {a.lost_above, b.lost_above},
                      {a.search_radius, b.search_radius},
                      {a.w_max, b.w_max},
                      {a.v_min, b.v_min},
                      {a.v_max, b.v_max}}) {
    EXPECT_EQ(x, y);  // bit for bit: the report's evaluations do not move
  }
}

TEST(PdConfigFor, ScaledForATurtleBot3ItPassesItsWorld) {
  Config config;
  ApplyRobot(config, "turtlebot3_burger");
  const PdConfig pd = PdConfigFor(config.env.perception, config.env.actions);
  EXPECT_DOUBLE_EQ(pd.target, 0.3);
  EXPECT_DOUBLE_EQ(pd.v_max, 0.22);
  const Map m = LoadMap(testing::SourcePath("maps/turtlebot3_world.yaml"));
  const WallIndex index(m, config.index);
  Env env(index, config.env);
  const TaskResult scaled = EvaluateTask(env, PdController(pd), m.tasks[0], 0, false);
  EXPECT_TRUE(scaled.success) << (scaled.collided ? "collided" : "timed out");
  EXPECT_LE(scaled.mean_speed_mps(), 0.22 + 1e-9);
  // The Triton's gains and distances (0.75 m from the wall, at up to 0.8 m/s) do not.
  const TaskResult triton = EvaluateTask(env, PdController(), m.tasks[0], 0, false);
  EXPECT_FALSE(triton.success);
}

TEST(Evaluate, SpeedAndTimeToGoalComparedWithTheReference) {
  const GeneratedCourse c = GenerateCourse(0, 900000);  // an inside corner
  const Map m = CourseMap(c);
  const WallIndex index(m);
  Env env(index, EnvConfig{});
  const TaskResult pd = EvaluateTask(env, PdController(), m.tasks[0], 0, false);
  ASSERT_TRUE(pd.success);
  EXPECT_DOUBLE_EQ(pd.mean_speed_mps(), pd.distance_m / pd.sim_time_s);
  EXPECT_GT(pd.mean_speed_mps(), 0.2 - 1e-9);
  EXPECT_LE(pd.mean_speed_mps(), 0.8 + 1e-9);
  EXPECT_DOUBLE_EQ(pd.time_to_goal_s(), pd.sim_time_s);
  // Always the slowest action, straight on: slower, and it never turns at the corner.
  const TaskResult slow = EvaluateTask(
      env,
      [](const Observation&) {
        return Command{0.2, 0.0};
      },
      m.tasks[0], 0, false);
  EXPECT_FALSE(slow.success);
  EXPECT_LT(slow.time_to_goal_s(), 0);
  EXPECT_EQ(CompareSpeed({slow}, {pd}).both_passed, 0);
  const SpeedComparison same = CompareSpeed({pd, pd}, {pd, pd});
  EXPECT_EQ(same.both_passed, 2);
  EXPECT_DOUBLE_EQ(same.ratio(), 1.0);
  EXPECT_DOUBLE_EQ(same.time_sum, 2 * pd.sim_time_s);
  const std::vector<TaskResult> one{pd}, ref{pd};
  const std::string json = EvalJson(one, false, &ref);
  EXPECT_NE(json.find("\"speed_ratio\": 1.0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"time_to_goal_s\""), std::string::npos);
}

TEST(Suite, GenSpecsParseAndRejectNonsense) {
  EXPECT_EQ(ParseGenSpec("gen:12", "x")->count, 12);
  EXPECT_EQ(ParseGenSpec("gen:12", "x")->first_seed, 900000u);
  EXPECT_EQ(ParseGenSpec("gen:3:7", "x")->first_seed, 7u);
  EXPECT_DOUBLE_EQ(ParseGenSpec("gen:3:7", "x")->scale, 1.0);
  EXPECT_DOUBLE_EQ(ParseGenSpec("gen:3:7:0.4", "x")->scale, 0.4);
  EXPECT_FALSE(ParseGenSpec("maps/", "x").has_value());
  for (const char* bad : {"gen:", "gen:0", "gen:x", "gen:3:-1", "gen:3:4:0", "gen:3:4:x",
                          "gen:3:4:500", "gen:3:4:0.5:1", "gen:1000001"}) {
    EXPECT_THROW(ParseGenSpec(bad, "x"), InputError) << bad;
  }
}

TEST(Suite, BuildingSpecsAndSuitesJoinedByPlusLoadInOrder) {
  EXPECT_EQ(ParseGenSpec("bld:3:7", "x")->family, kBuildingFamilyIndex);
  EXPECT_EQ(ParseGenSpec("gen:3:7", "x")->family, -1);
  EXPECT_THROW(ParseGenSpec("bld:0", "x"), InputError);
  EXPECT_TRUE(IsGeneratedSuite("gen:2:5+bld:1:9", "x"));
  EXPECT_FALSE(IsGeneratedSuite("gen:2:5+maps", "x"));
  const Suite s = Suite::Load("gen:2:5+bld:1:300000", "x");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.map(0).name, "inside_corner-5");
  EXPECT_EQ(s.map(1).name, "outside_corner-6");
  EXPECT_EQ(s.map(2).name, "building-300000");
  for (const char* bad : {"gen:2:5+", "gen:2:5++bld:1", "gen:2:5+maps", "bld:1+gen:x"}) {
    EXPECT_THROW(Suite::Load(bad, "x"), InputError) << bad;
  }
  // A robot's scale goes to every part.
  EXPECT_EQ(ScaledSuiteSpec("gen:2:5+bld:1:9", 0.5), "gen:2:5:0.5+bld:1:9:0.5");
  // An empty part stays, to be refused where the suite is loaded.
  EXPECT_EQ(ScaledSuiteSpec("+gen:2:5", 0.5), "+gen:2:5:0.5");
}

TEST(Suite, AGenSpecWhoseSeedsWouldWrapAroundOrWithAnEmptyPartIsRefused) {
  // Course k has seed SEED + k: gen:2:2^64-1 would give its second course seed 0.
  EXPECT_EQ(ParseGenSpec("gen:1:18446744073709551615", "x")->first_seed, 18446744073709551615u);
  EXPECT_EQ(ParseGenSpec("gen:2:18446744073709551614", "x")->count, 2);
  for (const char* bad : {"gen:2:18446744073709551615", "gen:3:18446744073709551614",
                          "gen:1:", "gen:1:5:", "gen:1::1"}) {
    EXPECT_THROW(ParseGenSpec(bad, "x"), InputError) << bad;
  }
}

TEST(Suite, TwoMapsWithATaskOfOneNameOrAnEmptyEntryAreRefused) {
  // Results, run.json, runs.csv and sweep.json are keyed by task name: two u_turn tasks could not
  // be told apart (eval.json listed both, the summaries folded them into one).
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  std::filesystem::copy_file(testing::SourcePath("maps/u_turn.yaml"), dir / "a/m.yaml");
  std::filesystem::copy_file(testing::SourcePath("maps/u_turn.yaml"), dir / "b/m.yaml");
  const std::string error = testing::ErrorOf(
      [&] { Suite::Load(dir / "a/m.yaml" + "," + dir / "b/m.yaml", "--eval-maps"); });
  EXPECT_EQ(error.rfind("--eval-maps: " + dir / "b/m.yaml" + ": task 'u_turn' is also a task of " +
                            dir / "a/m.yaml",
                        0),
            0u)
      << error;
  EXPECT_NE(testing::ErrorOf([&] {
              Suite::Load(dir / "a/m.yaml" + ",,", "--suite");
            }).find("without empty entries"),
            std::string::npos);
  EXPECT_NE(testing::ErrorOf([&] {
              Suite::Load(dir / "a/m.yaml" + ",", "--suite");
            }).find("without empty entries"),
            std::string::npos);
  EXPECT_EQ(Suite::Load(dir / "a/m.yaml", "--suite").size(), 1u);
}

TEST(Evaluate, KeysOfAResultAreUniqueAcrossSets) {
  // --eval-noisy runs the courses again as another set: its results are keyed "set/name".
  std::vector<TaskResult> r(3);
  r[0].name = "u_turn";
  r[0].set = "courses";
  r[1].name = "straight";
  r[1].set = "courses";
  r[2].name = "u_turn";
  r[2].set = "courses_noisy";
  EXPECT_EQ(EvalKey(r, 0), "u_turn");
  EXPECT_EQ(EvalKey(r, 1), "straight");
  EXPECT_EQ(EvalKey(r, 2), "courses_noisy/u_turn");
}

TEST(Suite, PreparingStopsEarlyOnceTheStopFlagIsSet) {
  TrainConfig train;
  train.suite = "gen:2000:1";
  const std::atomic<bool> stop{true};
  const auto worlds = PrepareTraining({}, train, {}, &stop);
  EXPECT_LT(worlds->generated.size(), 2000u);
}

TEST(Suite, AScaledSuiteHoldsTheSameCoursesScaled) {
  const Suite plain = Suite::Load("gen:9:100", "x");
  const Suite small = Suite::Load("gen:9:100:0.4", "x");
  ASSERT_EQ(small.size(), plain.size());
  for (size_t k = 0; k < plain.size(); ++k) {
    const Map& a = plain.map(k);
    const Map& b = small.map(k);
    ASSERT_EQ(b.surfaces.size(), a.surfaces.size());
    EXPECT_DOUBLE_EQ(b.surfaces.front().a.x, 0.4 * a.surfaces.front().a.x);
    EXPECT_DOUBLE_EQ(b.upper.y, 0.4 * a.upper.y);
    ASSERT_EQ(b.tasks.size(), 1u);
    EXPECT_DOUBLE_EQ(b.tasks[0].start.y, 0.4 * a.tasks[0].start.y);
    EXPECT_DOUBLE_EQ(b.tasks[0].goal.radius, 0.4 * a.tasks[0].goal.radius);
    EXPECT_DOUBLE_EQ(b.tasks[0].time_limit, a.tasks[0].time_limit);
  }
}

TEST(Suite, ScorecardCountsFamiliesAndCollisions) {
  std::vector<TaskResult> r(3);
  const auto set = [&](int k, const char* family, bool success, bool collided, int steps) {
    r[k].family = family;
    r[k].success = success;
    r[k].collided = collided;
    r[k].steps = steps;
  };
  set(0, "pillar", true, false, 100);
  set(1, "pillar", false, true, 50);
  set(2, "zigzag", true, false, 850);
  const Scorecard s = Score(r);
  EXPECT_EQ(s.all.passed, 2);
  EXPECT_DOUBLE_EQ(s.families.at("pillar").rate(), 0.5);
  EXPECT_EQ(s.worst_family, "pillar");
  EXPECT_DOUBLE_EQ(s.collisions_per_10k_steps(), 10.0);
}

// A small, fast version of the default recipe.
Config SmallRecipe() {
  Config c;
  ApplyPreset(c, "default");
  c.train.suite = "gen:9:100000";
  c.train.validation.suite = "gen:9:200000";
  c.train.validation.every = 10;
  c.train.max_total_steps = 30000;
  // The report's Close band: the tests below need a table of 30,000 steps that fails some of the
  // nine validation courses, which with the default's 0.35 m band passes them all.
  c.env.perception.close_below = 0.5;
  return c;
}

TEST(Suite, ValidationUsesOnlyGeneratedCoursesApartFromTraining) {
  Config c = SmallRecipe();
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  ASSERT_EQ(worlds->validation.size(), 9u);
  for (size_t k = 0; k < worlds->validation.size(); ++k) {
    const std::string name = worlds->validation.map(k).name;
    const auto seed = std::stoull(name.substr(name.find('-') + 1));
    EXPECT_GE(seed, 200000u) << name;
    EXPECT_LT(seed, 200009u) << name;
  }
  EXPECT_EQ(worlds->worlds.indices.size(), 10u);  // largemaze and nine training courses
  // Building courses may join it; evaluation maps cannot.
  c.train.validation.suite = "gen:2:200000+bld:1:400000";
  EXPECT_EQ(PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index)
                ->validation.size(),
            3u);
  c.train.validation.suite = "gen:2:200000+" + testing::SourcePath("maps");
  EXPECT_THROW(PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index),
               InputError);
  // Evaluation maps cannot be made the validation set.
  c.train.validation.suite = testing::SourcePath("maps");
  EXPECT_THROW(PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index),
               InputError);
}

TEST(Suite, RecipeRunKeepsTheBestCheckAndDoesNotDependOnThreads) {
  const Config c = SmallRecipe();
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  const TrainResult serial = TrainOn(*worlds, c.env, c.train, 1, 1, {});
  ASSERT_FALSE(serial.checks.empty());
  ASSERT_GE(serial.kept_check, 0);
  for (const auto& check : serial.checks) {
    EXPECT_LE(check.score.passed, serial.checks[serial.kept_check].score.passed);
  }
  EXPECT_FALSE(serial.stop_reason.empty());
  const TrainResult one = TrainOn(*worlds, c.env, c.train, 3, 1, {});
  const TrainResult two = TrainOn(*worlds, c.env, c.train, 3, 2, {});
  EXPECT_EQ(one.q.values, two.q.values);
  EXPECT_EQ(one.kept_check, two.kept_check);
  // Batches of one are the serial algorithm, validation included.
  const TrainResult batch1 = TrainOn(*worlds, c.env, c.train, 1, 2, {});
  EXPECT_EQ(batch1.q.values, serial.q.values);
}

TEST(Repair, ABrokenStateOfTheRuleTableIsRepairedAndTheTableKeepsItsValues) {
  Suite suite;
  suite.Add(LoadMap(testing::SourcePath("maps/inside_corner.yaml")));
  const EnvConfig env;  // the report's, noise-free
  const Task& task = suite.map(0).tasks[0];
  Env e(suite.index(0), env);
  QTable rule;
  for (int s = 0; s < kNumStates; ++s) {
    for (int a = 0; a < kNumActions; ++a) rule.at(s, a) = a == RuleAction(s) ? 1.0 : -0.1 * a;
  }
  ASSERT_TRUE(EvaluateTask(e, rule, task).success);
  // Break the rule in the state visited last that makes the run fail.
  std::vector<int> visited;
  const Controller record = [&](const Observation& o) {
    visited.push_back(o.state());
    const int a = rule.Greedy(o.state());
    return Command{env.actions.v(a), env.actions.w(a)};
  };
  EvaluateTask(e, record, task, 0, false);
  QTable broken = rule;
  int state = -1;
  for (auto it = visited.rbegin(); it != visited.rend() && state < 0; ++it) {
    for (int a = 0; a < kNumActions && state < 0; ++a) {
      QTable t = rule;
      std::swap(t.at(*it, a), t.at(*it, RuleAction(*it)));
      if (!EvaluateTask(e, t, task).success) {
        broken = t;
        state = *it;
      }
    }
  }
  ASSERT_GE(state, 0);
  const std::vector<RepairCase> cases = {{&suite.index(0), task, 7}};
  RepairConfig c;
  c.budget = 20000;
  c.window = 1000;
  QTable repaired = broken;
  const RepairResult r = RepairTable(repaired, cases, env, c);
  EXPECT_TRUE(r.ran);
  EXPECT_EQ(r.passed_before, 0);
  EXPECT_EQ(r.passed_after, 1);
  ASSERT_FALSE(r.changes.empty());
  EXPECT_LE(r.steps, static_cast<std::int64_t>(c.budget) + 1000);
  EXPECT_TRUE(EvaluateTask(e, repaired, task).success);
  // Each changed row holds its old values, swapped: still a Q-table, whose argmax is the repair.
  for (int s = 0; s < kNumStates; ++s) {
    std::vector<double> before(&broken.values[s * kNumActions],
                               &broken.values[s * kNumActions + 9]);
    std::vector<double> after(&repaired.values[s * kNumActions],
                              &repaired.values[s * kNumActions + 9]);
    std::sort(before.begin(), before.end());
    std::sort(after.begin(), after.end());
    EXPECT_EQ(before, after) << StateName(s);
  }
  for (const RepairChange& ch : r.changes) EXPECT_EQ(repaired.Greedy(ch.state), ch.to);
  // Deterministic; and a budget of 0 changes nothing.
  QTable again = broken;
  RepairTable(again, cases, env, c);
  EXPECT_EQ(again.values, repaired.values);
  c.budget = 0;
  QTable off = broken;
  EXPECT_FALSE(RepairTable(off, cases, env, c).ran);
  EXPECT_EQ(off.values, broken.values);
}

TEST(Repair, ARecipeRunRepairsOnItsTrainingCoursesOnly) {
  Config c = SmallRecipe();
  c.train.max_total_steps = 10000;
  c.train.repair.budget = 20000;
  c.train.repair.draws = 2;
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  const TrainResult a = TrainOn(*worlds, c.env, c.train, 1, 1, {});
  ASSERT_TRUE(a.repair.ran);
  EXPECT_EQ(a.repair.cases, 2 * static_cast<int>(worlds->generated.size()));  // not largemaze
  EXPECT_GE(a.repair.passed_after, a.repair.passed_before);
  // The same with the checks on a second thread, and on the validation courses too.
  c.train.repair.on = RepairSuite::kBoth;
  const TrainResult b = TrainOn(*worlds, c.env, c.train, 1, 2, {});
  EXPECT_EQ(b.repair.cases,
            2 * static_cast<int>(worlds->generated.size() + worlds->validation.size()));
  EXPECT_EQ(b.kept_check, a.kept_check);  // the same training, thread count aside
  EXPECT_GE(b.repair.passed_after, b.repair.passed_before);
}

TEST(Suite, EveryEpisodeDrawsItsWorldFromItsSeed) {
  const Config c = SmallRecipe();
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  const TrainResult r = TrainOn(*worlds, c.env, c.train, 1, 1, {});
  int on_map = 0;
  for (const auto& e : r.episodes) on_map += e.world == 0 ? 1 : 0;
  // map_weight 0.2 of the episodes on largemaze, the rest spread over the training courses.
  EXPECT_GT(on_map, 0);
  EXPECT_LT(on_map, static_cast<int>(r.episodes.size()) / 2);
}

TEST(Suite, ValidationStopsOnceATableCannotReachTheBest) {
  const Config c = SmallRecipe();
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  SuiteValidator validator(worlds->validation, c.env, 1);
  QTable zeros;  // action 0 everywhere: slow right turns, which fail most courses
  const ValidationScore full = validator.Check(zeros, 0, 0);
  ASSERT_TRUE(full.complete);
  ASSERT_LT(full.passed, full.total);
  // Needing every course, it stops at the first failure; the count so far is a lower bound.
  const ValidationScore cut = validator.Check(zeros, 0, full.total);
  EXPECT_FALSE(cut.complete);
  EXPECT_EQ(cut.total, full.total);
  EXPECT_LE(cut.passed, full.passed);
  // Needing what it reaches, it runs to the end.
  EXPECT_TRUE(validator.Check(zeros, 0, full.passed).complete);
}

bool SameScore(const ValidationScore& a, const ValidationScore& b) {
  return a.passed == b.passed && a.total == b.total && a.quality == b.quality &&
         a.complete == b.complete;
}

TEST(Suite, SpeedQualityIsTheMeanForwardSpeedWithFailedCoursesAtZero) {
  const Config c = SmallRecipe();
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  const QTable q = TrainOn(*worlds, c.env, c.train, 1, 1, {}).q;
  const ValidationScore good = SuiteValidator(worlds->validation, c.env, 1).Check(q, 0, 0);
  const ValidationScore speed =
      SuiteValidator(worlds->validation, c.env, 1, ValidationQuality::kSpeed).Check(q, 0, 0);
  ASSERT_GT(good.passed, 0);
  ASSERT_LT(good.passed, good.total);  // a failed course, to show it counts 0
  EXPECT_EQ(speed.passed, good.passed);
  double sum = 0;
  for (const TaskResult& r :
       EvaluateSuite(worlds->validation, c.env, GreedyController(q, c.env.actions), 1)) {
    sum += r.success ? r.mean_speed_mps() : 0.0;
  }
  EXPECT_NEAR(speed.quality, sum / speed.total, 1e-12);
  EXPECT_NE(speed.quality, good.quality);
}

TEST(Suite, ValidationNoiseRunsOnlyTheChecksWithNoisyRanges) {
  Config c = SmallRecipe();
  c.train.max_total_steps = 8000;
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  const TrainResult clean = TrainOn(*worlds, c.env, c.train, 1, 1, {});
  c.train.validation.noise_stddev = 0.05;
  c.train.validation.dropout = 0.2;
  const TrainResult noisy = TrainOn(*worlds, c.env, c.train, 1, 1, {});
  ASSERT_FALSE(noisy.checks.empty());
  // The first check's table is the same (training itself is noise-free); its score is not.
  bool differs = false;
  for (size_t k = 0; k < std::min(clean.checks.size(), noisy.checks.size()); ++k) {
    differs = differs || !SameScore(clean.checks[k].score, noisy.checks[k].score);
  }
  EXPECT_TRUE(differs);
  // Seeded per check: the same run with the checks overlapped on a second thread.
  const TrainResult overlapped = TrainOn(*worlds, c.env, c.train, 1, 2, {});
  EXPECT_EQ(overlapped.q.values, noisy.q.values);
  EXPECT_EQ(overlapped.kept_check, noisy.kept_check);
}

TEST(Suite, ValidationRecallsRunsWhoseGreedyActionsDidNotChange) {
  const Config c = SmallRecipe();
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  const QTable q = TrainOn(*worlds, c.env, c.train, 1, 1, {}).q;
  SuiteValidator validator(worlds->validation, c.env, 1);
  const ValidationScore first = validator.Check(q, 0, 0);
  ASSERT_EQ(validator.runs(), 9);
  ASSERT_GT(first.passed, 0);
  // The same table again (another check, so another noise seed, which no noise makes moot):
  // every run is recalled, with the same score bit for bit.
  EXPECT_TRUE(SameScore(validator.Check(q, 1, 0), first));
  EXPECT_EQ(validator.runs(), 9);
  EXPECT_EQ(validator.recalled(), 9);
  // One state's greedy action changed at a time: only the runs through it are simulated again,
  // and the score is what a validator that never saw the first table gives.
  std::int64_t recalled = validator.recalled();
  for (int s = 0; s < kNumStates; ++s) {
    QTable changed = q;
    changed.at(s, (q.Greedy(s) + 1) % kNumActions) = q.MaxValue(s) + 1;
    const ValidationScore again = validator.Check(changed, 2 + s, 0);
    EXPECT_TRUE(SameScore(again, SuiteValidator(worlds->validation, c.env, 1).Check(changed, 0, 0)))
        << "state " << s;
  }
  EXPECT_GT(validator.recalled(), recalled);
  EXPECT_GT(validator.runs(), 9);
  // Every greedy action changed: nothing is recalled.
  QTable other = q;
  for (int s = 0; s < kNumStates; ++s) {
    other.at(s, (q.Greedy(s) + 1) % kNumActions) = q.MaxValue(s) + 1;
  }
  recalled = validator.recalled();
  EXPECT_TRUE(SameScore(validator.Check(other, 100, 0),
                        SuiteValidator(worlds->validation, c.env, 1).Check(other, 0, 0)));
  EXPECT_EQ(validator.recalled(), recalled);
  // With range noise a run depends on its check's noise seed: none is recalled.
  EnvConfig noisy = c.env;
  noisy.lidar.noise_stddev = 0.02;
  SuiteValidator fresh(worlds->validation, noisy, 1);
  fresh.Check(q, 0, 0);
  fresh.Check(q, 1, 0);
  EXPECT_EQ(fresh.recalled(), 0);
  EXPECT_EQ(fresh.runs(), 18);
}

// Every hook call of a run, in order, folded into one hash (the tables and poses bit for bit).
class CallLog : public TrainHooks {
 public:
  void OnEpisodeBegin(int episode, int world) override { Mix(1, episode, world); }
  void OnStep(const Pose& pose, int state) override {
    Mix(2, state, 0);
    Bits(pose.x);
    Bits(pose.y);
  }
  void OnEpisode(const EpisodeRecord& r, const QTable& q) override {
    Mix(3, r.episode, r.steps);
    for (double v : q.values) Bits(v);
  }
  void OnValidation(const ValidationCheck& c, bool kept) override {
    Mix(4, c.episode, c.score.passed * 2 + (kept ? 1 : 0));
    Bits(c.score.quality);
  }
  std::uint64_t hash = 1469598103934665603ull;
  std::int64_t calls = 0;

 private:
  void Mix(int kind, int a, int b) {
    ++calls;
    for (std::int64_t v : {std::int64_t{kind}, std::int64_t{a}, std::int64_t{b}}) Word(v);
  }
  void Bits(double v) {
    std::int64_t w = 0;
    std::memcpy(&w, &v, sizeof w);
    Word(w);
  }
  void Word(std::int64_t v) { hash = (hash ^ static_cast<std::uint64_t>(v)) * 1099511628211ull; }
};

// Validation overlapped on a second thread (TrainOn with two threads) gives the serial run's
// result and hook calls bit for bit: when the run ends at the step budget, and when a check stops
// it (the episodes trained while that check ran are undone).
TEST(Suite, ValidationRunsTheLastFailuresFirstAndKeepsCompleteScores) {
  const Config c = SmallRecipe();
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  const QTable q = TrainOn(*worlds, c.env, c.train, 1, 1, {}).q;
  const std::vector<TaskResult> results =
      EvaluateSuite(worlds->validation, c.env, GreedyController(q, c.env.actions), 1);
  const auto first_failure =
      std::find_if(results.begin(), results.end(), [](const TaskResult& r) { return !r.success; });
  ASSERT_NE(first_failure, results.end());
  ASSERT_NE(first_failure, results.begin());  // suite order would run a pass first
  SuiteValidator validator(worlds->validation, c.env, 1);
  const ValidationScore full = validator.Check(q, 0, 0);
  ASSERT_TRUE(full.complete);
  // Needing every course, the next check runs a course that failed first and stops there.
  const std::int64_t before = validator.runs() + validator.recalled();
  const ValidationScore cut = validator.Check(q, 1, full.total);
  EXPECT_FALSE(cut.complete);
  EXPECT_EQ(cut.passed, 0);
  EXPECT_EQ(validator.runs() + validator.recalled(), before + 1);
  // In another order a complete check gives the score of a validator with no history.
  EXPECT_TRUE(SameScore(validator.Check(q, 2, 0), full));
  EnvConfig noisy = c.env;
  noisy.lidar.noise_stddev = 0.02;
  SuiteValidator fresh(worlds->validation, noisy, 1), used(worlds->validation, noisy, 1);
  used.Check(q, 0, 0);
  used.Check(q, 1, full.total);
  EXPECT_TRUE(SameScore(used.Check(q, 2, 0), fresh.Check(q, 2, 0)));
}

TEST(Suite, OverlappedValidationGivesTheSerialRun) {
  Config budget = SmallRecipe();
  Config validated = SmallRecipe();
  validated.train.validation.suite = "gen:2:200000";
  validated.train.validation.patience = 1;
  validated.train.validation.every = 5;
  for (const Config* c : {&budget, &validated}) {
    const auto worlds =
        PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c->train, c->index);
    CallLog serial_log, overlapped_log;
    TrainOptions serial_options, overlapped_options;
    serial_options.hooks = &serial_log;
    overlapped_options.hooks = &overlapped_log;
    const TrainResult serial = TrainOn(*worlds, c->env, c->train, 1, 1, serial_options);
    const TrainResult overlapped = TrainOn(*worlds, c->env, c->train, 1, 2, overlapped_options);
    const std::string why = c == &budget ? "max_total_steps" : "validated";
    ASSERT_EQ(serial.stop_reason, why);
    EXPECT_EQ(overlapped.stop_reason, serial.stop_reason);
    EXPECT_EQ(overlapped.q.values, serial.q.values);
    EXPECT_EQ(overlapped.visits, serial.visits);
    EXPECT_EQ(overlapped.unvisited, serial.unvisited);
    EXPECT_EQ(overlapped.total_steps, serial.total_steps);
    EXPECT_EQ(overlapped.simulated_steps, serial.simulated_steps);
    EXPECT_EQ(overlapped.converged_episode, serial.converged_episode);
    EXPECT_EQ(overlapped.kept_check, serial.kept_check);
    ASSERT_EQ(overlapped.episodes.size(), serial.episodes.size());
    for (size_t k = 0; k < serial.episodes.size(); ++k) {
      EXPECT_EQ(overlapped.episodes[k].episode_return, serial.episodes[k].episode_return) << k;
      EXPECT_EQ(overlapped.episodes[k].steps, serial.episodes[k].steps) << k;
    }
    ASSERT_EQ(overlapped.checks.size(), serial.checks.size());
    ASSERT_GE(serial.checks.size(), 2u) << why;
    for (size_t k = 0; k < serial.checks.size(); ++k) {
      EXPECT_EQ(overlapped.checks[k].episode, serial.checks[k].episode);
      EXPECT_TRUE(SameScore(overlapped.checks[k].score, serial.checks[k].score)) << k;
    }
    EXPECT_GT(serial_log.calls, serial.total_steps);
    EXPECT_EQ(overlapped_log.calls, serial_log.calls) << why;
    EXPECT_EQ(overlapped_log.hash, serial_log.hash) << why;
  }
}

TEST(Suite, FailureFocusDrawsFailingWorldsMoreOftenAndStaysDeterministic) {
  Config c = SmallRecipe();
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  const TrainResult plain = TrainOn(*worlds, c.env, c.train, 1, 1, {});
  c.train.focus = 50;
  const TrainResult focused = TrainOn(*worlds, c.env, c.train, 1, 1, {});
  EXPECT_EQ(focused.q.values, TrainOn(*worlds, c.env, c.train, 1, 1, {}).q.values);
  EXPECT_EQ(TrainOn(*worlds, c.env, c.train, 3, 1, {}).q.values,
            TrainOn(*worlds, c.env, c.train, 3, 2, {}).q.values);
  const auto collision_share = [](const TrainResult& r) {
    int n = 0;
    for (const auto& e : r.episodes) n += e.outcome == Outcome::kCollision ? 1 : 0;
    return static_cast<double>(n) / static_cast<double>(r.episodes.size());
  };
  // Drawing the worlds where episodes collide more often, more episodes collide.
  EXPECT_GT(collision_share(focused), collision_share(plain));
}

}  // namespace
}  // namespace wallfollow
