#pragma once

#include <string>
#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/qtable.hpp>

namespace wallfollow {

// One greedy (epsilon = 0) run of a policy on a task.
struct TaskResult {
  std::string name;
  bool success = false;  // reached the goal before the time limit without a collision
  bool collided = false;
  bool reached_goal = false;
  int steps = 0;
  double sim_time_s = 0;                 // simulated seconds
  double distance_m = 0;                 // path length
  double mean_abs_distance_error_m = 0;  // mean |right-sector minimum - target_distance| over steps
  double good_fraction = 0;              // fraction of steps whose right sector is Good
  std::vector<Pose> trajectory;          // the start pose, then one pose per step
};

// The distance the wall follower should keep, meters: the middle of the Good band.
constexpr double kTargetWallDistance = 0.75;

// Runs the greedy policy of `q` on `task` in `env` (whose map the task belongs to). `seed` seeds
// the range noise, if any.
TaskResult EvaluateTask(Env& env, const QTable& q, const Task& task, std::uint64_t seed = 0);

// Evaluates every task and returns the results in order.
std::vector<TaskResult> EvaluateAll(Env& env, const QTable& q, const std::vector<Task>& tasks,
                                    std::uint64_t seed = 0);

}  // namespace wallfollow
