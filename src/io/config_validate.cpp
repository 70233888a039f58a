#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/perception.hpp>
#include <wallfollow/suite.hpp>

// Cross-field checks and the limits of what the simulator represents.
namespace wallfollow {

namespace {

// Limits of what the simulator represents: Box2D works in float32 and our step counters in int.
void ValidateRanges(const Config& c) {
  const auto at_most = [](const char* key, double v, double max, const char* why) {
    if (!(v <= max)) {
      throw InputError("config", std::string(key) + ": expected at most " + FormatDouble(max) +
                                     " (" + why + "), got " + FormatDouble(v));
    }
  };
  // Positive but vanishing values (1e-300) would read as 0 in Box2D's float32: a step of no time,
  // a robot of no size.
  const auto at_least = [](const char* key, double v, double min, const char* why) {
    if (!(v >= min)) {
      throw InputError("config", std::string(key) + ": expected at least " + FormatDouble(min) +
                                     " (" + why + "), got " + FormatDouble(v));
    }
  };
  const EnvConfig& e = c.env;
  at_least("world.robot_radius", e.world.robot_radius, 1e-3, "meters");
  at_least("world.control_period", e.world.control_period, 1e-4, "seconds");
  at_least("lidar.range_max", e.lidar.range_max, 1e-3, "meters");
  at_most("world.robot_radius", e.world.robot_radius, 10, "meters");
  at_most("world.robot_density", e.world.robot_density, 1e6, "kg/m^2");
  at_most("world.control_period", e.world.control_period, 10, "seconds");
  at_most("world.velocity_iterations", e.world.velocity_iterations, 1000, "iterations");
  at_most("world.position_iterations", e.world.position_iterations, 1000, "iterations");
  for (double v : e.actions.linear) at_most("actions.linear", v, 10, "m/s");
  for (double w : e.actions.angular) at_most("actions.angular", std::abs(w), 10, "|rad/s|");
  at_most("lidar.range_max", e.lidar.range_max, 1000, "meters");
  at_most("lidar.noise_stddev", e.lidar.noise_stddev, 10, "meters");
  at_most("lidar.angle_increment", e.lidar.angle_increment, 2 * std::numbers::pi, "radians");
  at_most("lidar.angle_min", std::abs(e.lidar.angle_min), 2 * std::numbers::pi, "|radians|");
  at_most("env.collision_distance", e.collision_distance, c.index.clearance_margin,
          "index.clearance_margin, the distance up to which clearance is exact");
  at_most("env.spawn_clearance", e.spawn_clearance, 1000, "meters");
  at_most("env.start_jitter", e.start_jitter, 100, "meters");
  at_most("env.start_jitter_yaw", e.start_jitter_yaw, std::numbers::pi, "radians");
  at_most("env.v_noise", e.v_noise, 10, "fraction");
  at_most("env.w_noise", e.w_noise, 100, "rad/s");
  at_most("index.clearance_margin", c.index.clearance_margin, 100, "meters");
  at_most("index.leaf_size", c.index.leaf_size, 1024, "surfaces");
  at_most("index.visible_set_range", c.index.visible_set_range, 1000, "meters");
  if (c.index.visible_set_cell != 0 &&
      (c.index.visible_set_cell < 0.05 || c.index.visible_set_cell > 100)) {
    throw InputError("config",
                     "index.visible_set_cell: expected 0 (automatic) or from 0.05 to 100 meters, "
                     "got " +
                         FormatDouble(c.index.visible_set_cell));
  }
  at_most("perception.aligned_within", e.perception.aligned_within, 90, "degrees");
  at_most("perception.fit_min_points", e.perception.fit_min_points, e.lidar.num_beams,
          "lidar.num_beams");
  const PerceptionConfig& p = e.perception;
  const std::pair<const char*, std::pair<double, double>> sectors[] = {
      {"perception.front", {p.front_from, p.front_to}},
      {"perception.front_right", {p.front_right_from, p.front_right_to}},
      {"perception.right", {p.right_from, p.right_to}},
      {"perception.fit", {p.fit_from, p.fit_to}}};
  for (const auto& [name, s] : sectors) {
    if (!(s.first <= s.second) || s.first < -180 || s.second > 180) {
      throw InputError("config", std::string(name) + "_from/_to: expected -180 <= from <= to <= " +
                                     "180 degrees, got " + FormatDouble(s.first) + " and " +
                                     FormatDouble(s.second));
    }
  }
  at_most("train.max_steps", c.train.max_steps, 1e9, "steps");
  at_most("train.return_threshold", std::abs(c.train.return_threshold), 1e300, "reward units");
}

}  // namespace

void ValidateConfig(const Config& c) {
  const auto fail = [](const std::string& key, const std::string& what) {
    throw InputError("config", key + ": expected " + what);
  };
  if (!(c.env.lidar.range_min < c.env.lidar.range_max))
    fail("lidar.range_min", "less than lidar.range_max");
  if (!(c.env.perception.close_below <= c.env.perception.far_above)) {
    fail("perception.close_below", "at most perception.far_above");
  }
  // Beyond range_max a reading is no return: a LiDAR that cannot reach far_above never tells a
  // Good wall from a Far one.
  if (!(c.env.lidar.range_max >= c.env.perception.far_above)) {
    fail("lidar.range_max", "at least perception.far_above (" +
                                FormatDouble(c.env.perception.far_above) + " m), got " +
                                FormatDouble(c.env.lidar.range_max));
  }
  if (c.env.lidar.num_beams > 100000) fail("lidar.num_beams", "at most 100000 beams");
  if (c.env.lidar.angle_increment < 1e-5) {
    fail("lidar.angle_increment", "at least 1e-5 radians");
  }
  if (c.env.world.substeps > 1000) fail("world.substeps", "at most 1000");
  // The repair holds a case per course and draw and a ring of window states: train.repair_draws
  // 1000000000 ended in std::bad_alloc, 1000000 ran for minutes making cases, and
  // train.repair_window 1000000000 took 1.9 GB.
  if (c.train.repair.draws > 1000) fail("train.repair_draws", "at most 1000 runs per course");
  if (c.train.repair.window > 100000) fail("train.repair_window", "at most 100000 steps");
  for (double v : c.env.actions.linear) {
    if (v < 0) fail("actions.linear", "non-negative speeds");
  }
  if (c.env.world.control_period / c.env.world.substeps > 0.5) {
    fail("world.control_period / world.substeps",
         "a Box2D step (control period over substeps) of at most 0.5 s, got " +
             FormatDouble(c.env.world.control_period) + " s over " +
             std::to_string(c.env.world.substeps));
  }
  if (c.train.learner.lambda > 0 && c.train.learner.rule != LearningRule::kQLearning &&
      c.train.learner.rule != LearningRule::kSarsa) {
    fail("train.lambda", "0 with train.rule " +
                             std::string(LearningRuleName(c.train.learner.rule)) +
                             " (eligibility traces are for q and sarsa)");
  }
  if (!(c.train.epsilon_min <= c.train.epsilon0)) {
    fail("train.epsilon_min", "at most train.epsilon0");
  }
  ValidateRanges(c);
  const std::string empty = EmptySector(c.env.perception, c.env.lidar);
  if (!empty.empty()) {
    fail("lidar.num_beams/angle_min/angle_increment",
         "a LiDAR with a beam in every perception sector, but the " + empty + " sector holds none");
  }
  // Checked whether or not validation runs (validate.every 0): a bad spec is not left to wait.
  if ((c.train.validation.every > 0 || !c.train.validation.suite.empty()) &&
      !IsGeneratedSuite(c.train.validation.suite, "validate.suite")) {
    fail("validate.suite",
         std::string(kGeneratedSuiteForms) + ", got '" + c.train.validation.suite + "'");
  }
  if (!c.train.suite.empty()) IsGeneratedSuite(c.train.suite, "train.suite");
}

}  // namespace wallfollow
