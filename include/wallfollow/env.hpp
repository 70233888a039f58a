#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>
#include <wallfollow/lidar.hpp>
#include <wallfollow/perception.hpp>
#include <wallfollow/reward.hpp>
#include <wallfollow/rng.hpp>
#include <wallfollow/spaces.hpp>
#include <wallfollow/wall_index.hpp>
#include <wallfollow/world.hpp>

namespace wallfollow {

// Where a training episode starts.
enum class SpawnMode {
  kOrigin,  // the map's first start pose
  kStarts,  // uniformly one of the map's start poses (kRandom on a map without any)
  kRandom,  // a uniform free pose at least spawn_clearance from walls, uniform yaw
};

SpawnMode ParseSpawnMode(const std::string& name);  // throws InputError
const char* SpawnModeName(SpawnMode mode);

// Everything about the simulated robot and its task.
struct EnvConfig {
  WorldConfig world;
  LidarConfig lidar;
  PerceptionConfig perception;
  RewardConfig reward;
  ActionSet actions;
  double collision_distance = 0.3;       // meters from the robot's centre to a wall surface
  SpawnMode spawn = SpawnMode::kRandom;  // see README "Spawn modes" for why
  double spawn_clearance = 0.6;          // meters, for SpawnMode::kRandom
  double start_jitter = 0.0;             // meters, uniform +- on x and y of a start pose (0: off)
  double start_jitter_yaw = 0.0;         // radians, uniform +- on its yaw (0: off)
  double v_noise = 0.0;                  // fraction, Gaussian stddev of the commanded speed
  double w_noise = 0.0;                  // rad/s, Gaussian stddev added to the turn rate
};

// The outcome of one control step.
struct StepResult {
  const Observation* observation = nullptr;  // valid until the next Reset or Step
  double reward = 0;
  bool collided = false;  // terminal
  int streak = 0;         // consecutive wall-following steps, this one included
};

// The simulator behind Reset(rng) / Step(action). It knows nothing about learning. One Env per
// thread; the WallIndex (and its Map) are shared read-only and must outlive it.
class Env {
 public:
  Env(const WallIndex& index, const EnvConfig& config);

  // Starts an episode at a pose drawn by the spawn mode. Throws InputError if the map has no
  // start poses for kOrigin or no free pose for a random spawn.
  const Observation& Reset(Rng& rng);
  // Starts an episode at `pose`; `noise_seed` seeds the range noise.
  const Observation& ResetTo(const Pose& pose, std::uint64_t noise_seed = 0);

  // Applies action 0..8 for one control period. Allocation-free.
  StepResult Step(int action) {
    return StepCommand(config_.actions.v(action), config_.actions.w(action));
  }
  // Applies any command (v m/s, w rad/s) for one control period, for controllers that are not a
  // table. Actuation noise, if configured, is added. Allocation-free.
  StepResult StepCommand(double v, double w);

  Pose pose() const { return world_.pose(); }
  std::span<const float> scan() const { return {scan_.data(), scan_.size()}; }
  const Observation& observation() const { return observation_; }
  int steps() const { return steps_; }
  const EnvConfig& config() const { return config_; }
  const Map& map() const { return index_.map(); }

  // Draws a free pose as SpawnMode::kRandom does (for tests and tools): uniform over the points
  // at least spawn_clearance from every wall, uniform yaw. On a map imported from an occupancy
  // grid the points are drawn in the clearance cells that can hold one (a SLAM image is mostly
  // unknown: olin_ac109's uniform draw over the image took 2,500 tries a spawn); elsewhere over
  // the map's bounds, as always.
  Pose RandomFreePose(Rng& rng) const;
  // Whether a robot centred at `p` counts as collided.
  bool Collides(Vec2 p) const;

 private:
  void Observe();
  Pose Jitter(const Pose& pose, Rng& rng) const;

  const WallIndex& index_;
  EnvConfig config_;
  World world_;
  Lidar lidar_;
  Perception perception_;
  std::vector<float> scan_;
  Observation observation_;
  Rng noise_;
  int steps_ = 0;
  int streak_ = 0;
  // Meters: a lower bound on the robot's clearance now (collision_distance when it does not
  // collide, else 0), which lets World::Step skip Box2D's continuous collision.
  double clearance_bound_ = 0.0;
  // Grid maps: the clearance cells a random spawn is drawn in (WallIndex::CellsNotBelow).
  std::vector<std::int32_t> spawn_cells_;
};

}  // namespace wallfollow
