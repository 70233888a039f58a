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
  std::string name;        // the map's name, or "generated courses"
  bool generated = false;  // the generated training courses (train.suite)
  int first_world = 0;     // the EnvSet world indices it covers: [first_world, end_world)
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

}  // namespace wallfollow
