#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>
#include <wallfollow/controller.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/qtable.hpp>

namespace wallfollow {

// One greedy (epsilon = 0) run of a policy on a task.
struct TaskResult {
  std::string name;
  std::string family;    // the course family ("inside_corner", ...); the name for hand-made maps
  std::string set;       // which evaluation set it belongs to ("courses", "suite"), if any
  bool success = false;  // reached the goal before the time limit without a collision
  bool collided = false;
  bool reached_goal = false;
  int steps = 0;
  double sim_time_s = 0;                 // simulated seconds
  double distance_m = 0;                 // path length
  double mean_abs_distance_error_m = 0;  // mean |right-sector minimum - target_distance| over steps
  double good_fraction = 0;              // fraction of steps whose right sector is Good
  std::vector<Pose> trajectory;          // the start pose, then one pose per step

  // m/s, the mean forward speed: path length over simulated time (0 for a run of no steps).
  double mean_speed_mps() const { return sim_time_s > 0 ? distance_m / sim_time_s : 0.0; }
  // Simulated seconds to the goal, or a negative value when the goal was not reached.
  double time_to_goal_s() const { return success ? sim_time_s : -1.0; }
};

// A policy's speed against a reference's (the PD controller) on the same tasks, over the tasks
// that both pass: the ratio of their summed mean forward speeds (1: as fast).
struct SpeedComparison {
  int both_passed = 0;       // tasks both runs passed
  double speed_sum = 0;      // m/s, the policy's mean speeds summed over those tasks
  double reference_sum = 0;  // m/s, the reference's, over the same tasks
  double time_sum = 0;       // simulated seconds to the goal, the policy's, over those tasks
  double reference_time_sum = 0;
  double ratio() const { return reference_sum > 0 ? speed_sum / reference_sum : 0.0; }
};
// Compares results task by task; `policy` and `reference` must hold the same tasks in order.
SpeedComparison CompareSpeed(const std::vector<TaskResult>& policy,
                             const std::vector<TaskResult>& reference);

// The distance the wall follower should keep, meters: the middle of the Good band (0.75 m for the
// report's bands of 0.5 and 1.0 m).
constexpr double TargetWallDistance(const PerceptionConfig& p) {
  return (p.close_below + p.far_above) / 2;
}

// What drives the robot in an evaluation: a command for each observation.
using Controller = std::function<Command(const Observation&)>;

// The greedy policy of a Q-table as a controller. `q` must outlive it.
Controller GreedyController(const QTable& q, const ActionSet& actions);
// The classical PD wall follower as a controller.
Controller PdController(const PdConfig& config = {});

// Called once after the reset (with a null step) and after every step of an evaluation, with the
// environment and the command about to be / just applied (for animations and logs).
using StepObserver = std::function<void(const Env&, const Command&, const StepResult*)>;

// Runs `controller` on `task` in `env` (whose map the task belongs to). `seed` seeds the sensor
// and actuation noise, if any. Keeps the trajectory only if `keep_trajectory`.
TaskResult EvaluateTask(Env& env, const Controller& controller, const Task& task,
                        std::uint64_t seed = 0, bool keep_trajectory = true,
                        const StepObserver& observer = nullptr);
// The greedy policy of `q` on `task`.
TaskResult EvaluateTask(Env& env, const QTable& q, const Task& task, std::uint64_t seed = 0);

// Evaluates every task and returns the results in order; task k uses DeriveSeed(seed, k).
std::vector<TaskResult> EvaluateAll(Env& env, const QTable& q, const std::vector<Task>& tasks,
                                    std::uint64_t seed = 0);

// Pass counts of one group of tasks.
struct PassCount {
  int passed = 0;
  int total = 0;
  double rate() const { return total > 0 ? static_cast<double>(passed) / total : 0.0; }
};

// A scorecard of evaluation results: overall, per family, collisions and errors.
struct Scorecard {
  PassCount all;
  std::map<std::string, PassCount> families;
  int collisions = 0;
  std::int64_t steps = 0;
  double mean_abs_distance_error_m = 0;  // mean over tasks
  std::string worst_family;              // lowest pass rate (first in name order on ties)
  double collisions_per_10k_steps() const {
    return steps > 0 ? 1e4 * collisions / static_cast<double>(steps) : 0.0;
  }
};
Scorecard Score(const std::vector<TaskResult>& results);

// The key of results[k] in summaries (run.json, runs.csv, sweep.json): its name, or "set/name"
// when an earlier result has the same name (--eval-noisy runs the courses again as another set).
std::string EvalKey(const std::vector<TaskResult>& results, size_t k);

// The evaluation JSON of wallfollow-eval: every task, and with `families` the scorecard. With
// `reference` (the PD controller's results on the same tasks, in order) each task also holds the
// reference's outcome, speed and time, and the whole the speed comparison.
std::string EvalJson(const std::vector<TaskResult>& results, bool families = false,
                     const std::vector<TaskResult>* reference = nullptr);

// The family of a task name: the part before the first '-' ("u_turn-200004" -> "u_turn").
std::string FamilyOf(const std::string& task_name);

}  // namespace wallfollow
