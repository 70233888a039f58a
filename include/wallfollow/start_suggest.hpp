#pragma once

#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/map.hpp>
#include <wallfollow/wall_index.hpp>

namespace wallfollow {

// A start pose found on a map for `wallfollow-map --suggest`: `distance` from a wall on the
// robot's right, heading along that wall, and, when the PD wall follower from there neither
// collides nor stays near the start, a task whose goal is where it got to.
struct SuggestedStart {
  Pose start;
  double clearance = 0;  // meters from the nearest wall (the one on the right)
  bool has_task = false;
  Circle goal;            // meters
  double time_limit = 0;  // simulated seconds
};

// Up to `count` starts spread over the free space of `index`'s map (each as far as possible from
// those already chosen), `distance` meters from a straight wall on the right that goes on for at
// least a metre ahead, with no other wall nearer. Deterministic.
// For a robot slower than the report's (config.actions), the goal is nearer in proportion: at
// least SuggestMinGoalGap(config) from the start (2 m for the Triton), its radius 0.5 m for the
// Triton and 0.25 m for a TurtleBot3 Burger.
std::vector<SuggestedStart> SuggestStarts(const WallIndex& index, const EnvConfig& config,
                                          int count, double distance);
// Meters from the start a suggested task's goal must be at least.
double SuggestMinGoalGap(const EnvConfig& config);

}  // namespace wallfollow
