#include <gtest/gtest.h>

#include <cmath>
#include <wallfollow/config.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/start_suggest.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/wall_index.hpp>
#include <wallfollow/world_tally.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

EpisodeRecord Episode(int world, Outcome outcome, double ret) {
  EpisodeRecord e;
  e.world = world;
  e.outcome = outcome;
  e.episode_return = ret;
  return e;
}

TEST(WorldTally, AMapWhoseLateEpisodesCollideFarMoreThanTheGeneratedCoursesIsWarnedAbout) {
  WorldTally map;
  map.name = "olin";
  map.late_episodes = 20;
  map.late_collisions = 18;
  WorldTally generated;
  generated.generated = true;
  generated.late_episodes = 100;
  generated.late_collisions = 35;
  const auto w = WarnCollidingWorlds({map, generated});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("olin: 18 of its 20 episodes in the second half of training collided (the "
                       "generated courses: 35%)",
                       0),
            0u)
      << w[0];
  EXPECT_NE(w[0].find("or give it starts:"), std::string::npos) << w[0];
  // A map with starts has them: the warning points at them and at the PD controller instead.
  map.has_starts = true;
  const auto with_starts = WarnCollidingWorlds({map, generated});
  ASSERT_EQ(with_starts.size(), 1u);
  EXPECT_EQ(with_starts[0].find("give it starts"), std::string::npos) << with_starts[0];
  EXPECT_NE(with_starts[0].find("its starts (wallfollow-map --out draws them"), std::string::npos)
      << with_starts[0];
  map.has_starts = false;
  // Without generated courses there is nothing to compare with (the report's recipe collides in
  // nearly every episode), and where they collide about as often the map is not the problem.
  EXPECT_TRUE(WarnCollidingWorlds({map}).empty());
  generated.late_collisions = 70;
  EXPECT_TRUE(WarnCollidingWorlds({map, generated}).empty());
  generated.late_collisions = 35;
  map.late_collisions = 17;  // 85%: hard, but learning
  EXPECT_TRUE(WarnCollidingWorlds({map, generated}).empty());
  map.late_episodes = 9;  // too few to say
  map.late_collisions = 9;
  EXPECT_TRUE(WarnCollidingWorlds({map, generated}).empty());
}

TEST(WorldTally, AMapWhoseTasksTheKeptTableFailsGetsAHintNamingItsFiles) {
  WorldTally passes;
  passes.name = "lab";
  passes.tasks_total = passes.tasks_passed = 2;
  WorldTally fails;
  fails.name = "office";
  fails.tasks_total = 5;
  fails.tasks_passed = 1;
  WorldTally generated;
  generated.generated = true;
  const std::vector<std::string> paths = {"lab.yaml", "office.yaml"};
  const auto h =
      HintFailedTasks({passes, fails, generated}, paths, "r/qtable.npy", "r/eval", false);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0],
            "office: the kept table fails 4 of its 5 tasks; wallfollow-eval --qtable r/qtable.npy "
            "--map office.yaml --out r/eval draws its runs; --validate-on-map also chooses the "
            "table on them");
  // Once the tasks chose the table, the next thing to try is another seed.
  const auto v = HintFailedTasks({passes, fails, generated}, paths, "r/qtable.npy", "r/eval", true);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("another --seed"), std::string::npos) << v[0];
  EXPECT_EQ(v[0].find("--validate-on-map"), std::string::npos) << v[0];
  // Every task passed, or a map without tasks: nothing to say.
  fails.tasks_passed = 5;
  WorldTally no_tasks;
  no_tasks.name = "bare";
  EXPECT_TRUE(HintFailedTasks({no_tasks, fails}, paths, "q", "e", false).empty());
}

TEST(WorldTally, ARandomSpawnRegionThatIsTinyIsWarnedAbout) {
  // A corridor 1.3 m wide between walls 0.1 m thick: 0.6 m from both leaves nearly nothing.
  Suite maps;
  maps.Add(
      ParseMap("name: narrow\nwalls:\n  - points: [[0, 0], [20, 0]]\n"
               "  - points: [[0, 1.3], [20, 1.3]]\n",
               "narrow.yaml"));
  maps.Add(ParseMap("name: room\nwalls:\n  - points: [[0, 0], [6, 0], [6, 6], [0, 6], [0, 0]]\n",
                    "room.yaml"));
  EnvConfig env;
  const SpawnRegion narrow = MeasureSpawnRegion(maps.index(0), env);
  EXPECT_GT(narrow.free_area, 20 * (1.2 - 2 * env.collision_distance));
  EXPECT_LT(narrow.spawn_area, 1.0);
  const SpawnRegion room = MeasureSpawnRegion(maps.index(1), env);
  EXPECT_NEAR(room.spawn_area, (5.9 - 1.2) * (5.9 - 1.2), 0.5);
  const auto w = WarnTinySpawnRegions(maps, env);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("narrow: episodes spawn at random 0.6 m or more from every wall", 0), 0u)
      << w[0];
  // With starts the spawn region does not matter.
  env.spawn = SpawnMode::kStarts;
  Suite with_starts;
  with_starts.Add(
      ParseMap("walls:\n  - points: [[0, 0], [20, 0]]\n  - points: [[0, 1.3], "
               "[20, 1.3]]\nstarts:\n  - [1, 0.65, 0]\n",
               "s.yaml"));
  EXPECT_TRUE(WarnTinySpawnRegions(with_starts, env).empty());
}

TEST(WorldTally, CountsEpisodesCollisionsAndReturnsPerMapAndForTheGeneratedCourses) {
  Config c;
  ApplyPreset(c, "default");
  c.train.suite = "gen:3:100000";
  const auto worlds =
      PrepareTraining({testing::SourcePath("maps/largemaze.yaml")}, c.train, c.index);
  // Worlds 1..3 are the generated courses; the second half starts at episode 3.
  const std::vector<EpisodeRecord> episodes = {
      Episode(0, Outcome::kCollision, -100), Episode(2, Outcome::kTruncated, 50),
      Episode(0, Outcome::kThreshold, 300),  Episode(0, Outcome::kCollision, -200),
      Episode(3, Outcome::kCollision, -50),  Episode(1, Outcome::kMaxSteps, 100)};
  const auto t = TallyWorlds(*worlds, episodes);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].name, "largemaze");
  EXPECT_FALSE(t[0].generated);
  EXPECT_TRUE(t[0].has_starts);  // largemaze has starts:
  EXPECT_EQ(t[0].episodes, 3);
  EXPECT_EQ(t[0].collisions, 2);
  EXPECT_EQ(t[0].late_episodes, 1);
  EXPECT_EQ(t[0].late_collisions, 1);
  EXPECT_DOUBLE_EQ(t[0].mean_return, 0.0);
  EXPECT_TRUE(t[1].generated);
  EXPECT_EQ(t[1].end_world - t[1].first_world, 3);
  EXPECT_EQ(t[1].episodes, 3);
  EXPECT_EQ(t[1].collisions, 1);
  EXPECT_DOUBLE_EQ(t[1].mean_return, 100.0 / 3);
  const auto lines = DescribeWorlds(t);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "largemaze: 3 episodes, 67% collided (100% in the second half), mean return 0");
}

TEST(WorldTally, ScoresTheKeptTableOnEachMapsTasks) {
  Config c;
  ApplyPreset(c, "default");
  c.train.suite = "";
  const auto worlds = PrepareTraining({testing::SourcePath("maps/u_turn.yaml")}, c.train, c.index);
  auto t = TallyWorlds(*worlds, {});
  ScoreMapTasks(t, *worlds, c.env, QTable{});  // an all-zero table always picks action 0
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].tasks_total, 1);
  EXPECT_EQ(t[0].tasks_passed, 0);
}

TEST(StartSuggest, StartsHaveTheWallOnTheRightAtTheDistanceAndHeadAlongIt) {
  const Map map = ParseMap(R"(
walls:
  - points: [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]]
)",
                           "box");
  const WallIndex index(map);
  const auto found = SuggestStarts(index, EnvConfig{}, 6, 0.75);
  ASSERT_EQ(found.size(), 6u);
  for (const SuggestedStart& s : found) {
    EXPECT_NEAR(s.clearance, 0.75, 0.05);
    // 0.75 m to the right of the heading is the wall; to the left the nearest wall is farther.
    const double rx = std::sin(s.start.yaw), ry = -std::cos(s.start.yaw);
    EXPECT_LT(ClearanceBruteForce(map, {s.start.x + 0.75 * rx, s.start.y + 0.75 * ry}), 0.1);
    EXPECT_GT(ClearanceBruteForce(map, {s.start.x - 0.75 * rx, s.start.y - 0.75 * ry}), 0.8);
    // Ahead the wall goes on at the same distance.
    const Vec2 ahead{s.start.x + std::cos(s.start.yaw), s.start.y + std::sin(s.start.yaw)};
    EXPECT_NEAR(index.Clearance(ahead), 0.75, 0.2);
    EXPECT_TRUE(s.has_task);  // the PD controller follows a square room without trouble
  }
  for (size_t a = 0; a < found.size(); ++a) {
    for (size_t b = a + 1; b < found.size(); ++b) {
      EXPECT_GT(
          std::hypot(found[a].start.x - found[b].start.x, found[a].start.y - found[b].start.y),
          1.0);
    }
  }
  const auto again = SuggestStarts(index, EnvConfig{}, 6, 0.75);
  EXPECT_DOUBLE_EQ(again[3].start.x, found[3].start.x);
}

}  // namespace
}  // namespace wallfollow
