#pragma once

#include <string>
#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/trainer.hpp>

namespace wallfollow {

// How training went on one kind of world: one --map, or all the generated training courses
// together. Episodes on a map that collide far more often than on the generated courses point at
// a hard map, bad starts or a wrong resolution.
struct WorldTally {
  std::string name;         // the map's name, or "generated courses"
  bool generated = false;   // the generated training courses (train.suite)
  bool has_starts = false;  // a map with starts: (where its episodes start, env.spawn starts)
  int first_world = 0;      // the EnvSet world indices it covers: [first_world, end_world)
  int end_world = 0;
  int episodes = 0;
  int collisions = 0;       // episodes that ended in a collision
  int late_episodes = 0;    // episodes in the second half of training
  int late_collisions = 0;  // ... that ended in a collision
  double mean_return = 0;   // reward units, over its episodes
  int tasks_total = 0;      // a map's tasks: how many ...
  int tasks_passed = 0;     // ... the kept table passes greedily (see ScoreMapTasks)

  bool Covers(int world) const { return world >= first_world && world < end_world; }
};

// One tally per --map of `worlds` (in order), then one for the generated courses if there are any.
std::vector<WorldTally> TallyWorlds(const TrainingWorlds& worlds,
                                    const std::vector<EpisodeRecord>& episodes);

// Runs `q` greedily on every task of each --map (as wallfollow-eval would) and fills the map
// tallies' tasks_total and tasks_passed.
void ScoreMapTasks(std::vector<WorldTally>& tallies, const TrainingWorlds& worlds,
                   const EnvConfig& config, const QTable& q);

// One line per tally: "slam_grid-5: 470 episodes, 54% collided (49% in the second half), mean
// return 1234; kept table passes 1/1 of its tasks".
std::vector<std::string> DescribeWorlds(const std::vector<WorldTally>& tallies);

// A warning for each --map whose episodes in the second half of training collided nearly always
// (kCollidingFraction of at least kCollidingEpisodes) while the generated courses' collided
// kCollidingMargin less often: the table learned little there, which the per-map line alone does
// not say. Empty if none, and without generated courses to compare with (the report's recipe
// collides in nearly every episode on any map).
std::vector<std::string> WarnCollidingWorlds(const std::vector<WorldTally>& tallies);
// A line for each --map whose tasks the kept table does not all pass, saying how to see its runs
// (wallfollow-eval with `qtable` on the map's file, from `map_paths`, the --map files in order,
// drawing into `eval_dir`) and, unless the tasks already chose the table (`validated_on_maps`),
// that --validate-on-map makes them do so. Empty when every map's tasks pass.
std::vector<std::string> HintFailedTasks(const std::vector<WorldTally>& tallies,
                                         const std::vector<std::string>& map_paths,
                                         const std::string& qtable, const std::string& eval_dir,
                                         bool validated_on_maps);
constexpr double kCollidingFraction = 0.9;
constexpr double kCollidingMargin = 0.3;
constexpr int kCollidingEpisodes = 10;

// Where a random spawn can put the robot on a map, against the free space it could drive in:
// square meters at least spawn_clearance from every wall, and more than collision_distance.
struct SpawnRegion {
  double spawn_area = 0;  // m^2
  double free_area = 0;   // m^2
};
// Sampled on a grid of at most kSpawnSamples points over the map's bounds (bounded in time); both
// 0 (not measured) when spawn_clearance is beyond the index's exact clearance margin.
SpawnRegion MeasureSpawnRegion(const WallIndex& index, const EnvConfig& config);
constexpr double kSpawnSamples = 40000;

// A warning for each --map that spawns at random (no starts, or env.spawn random) in a region
// smaller than kTinySpawnArea or kTinySpawnFraction of its free space: its episodes all begin in
// a few spots, mostly far from the walls to follow. Empty if none.
std::vector<std::string> WarnTinySpawnRegions(const Suite& maps, const EnvConfig& config);
constexpr double kTinySpawnArea = 1.0;       // m^2
constexpr double kTinySpawnFraction = 0.05;  // of the free area

}  // namespace wallfollow
