#include <algorithm>
#include <cassert>
#include <cmath>
#include <wallfollow/env.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {
namespace {
constexpr int kMaxSpawnTries = 100000;
constexpr int kMaxJitterTries = 16;
}  // namespace

SpawnMode ParseSpawnMode(const std::string& name) {
  if (name == "origin") return SpawnMode::kOrigin;
  if (name == "starts") return SpawnMode::kStarts;
  if (name == "random") return SpawnMode::kRandom;
  throw InputError("spawn", "one of origin, starts, random; got '" + name + "'");
}

const char* SpawnModeName(SpawnMode mode) {
  switch (mode) {
    case SpawnMode::kOrigin:
      return "origin";
    case SpawnMode::kStarts:
      return "starts";
    case SpawnMode::kRandom:
      return "random";
  }
  return "?";
}

Env::Env(const WallIndex& index, const EnvConfig& config)
    : index_(index),
      config_(config),
      world_(index.map(), config.world),
      lidar_(index, config.lidar),
      perception_(config.perception, config.lidar),
      scan_(config.lidar.num_beams) {
  if (index.map().import.width > 0) spawn_cells_ = index.CellsNotBelow(config.spawn_clearance);
}

bool Env::Collides(Vec2 p) const {
  // Most steps are far enough from every wall for the cell's bound to say so (the same decision).
  return index_.ClearanceLess(p, config_.collision_distance);
}

Pose Env::RandomFreePose(Rng& rng) const {
  const Map& m = index_.map();
  const bool by_cell = m.import.width > 0;
  const double side = index_.clearance_cell();
  for (int k = 0; k < kMaxSpawnTries && (!by_cell || !spawn_cells_.empty()); ++k) {
    Vec2 p;
    if (by_cell) {
      // Uniform in a uniform cell (all of one size) is uniform over the cells; a point beyond
      // the bounds (the grid's last row and column reach past them) is drawn again.
      const Vec2 c = index_.ClearanceCellCorner(
          spawn_cells_[rng.Below(static_cast<std::uint32_t>(spawn_cells_.size()))]);
      p = {c.x + side * rng.Uniform(), c.y + side * rng.Uniform()};
      if (p.x < m.lower.x || p.y < m.lower.y || p.x >= m.upper.x || p.y >= m.upper.y) continue;
    } else {
      p = {rng.Uniform(m.lower.x, m.upper.x), rng.Uniform(m.lower.y, m.upper.y)};
    }
    const double yaw = rng.Uniform(-std::numbers::pi, std::numbers::pi);
    // A yawed grid map's bounding box holds corners outside its image: no map there.
    if (!InArea(m, p)) continue;
    // The index is exact below its margin, which decides ">= spawn_clearance" exactly when the
    // clearance asked for is within the margin: one look-up of the clearance cell, whose bounds
    // reject most tries next to the walls of a map with little free space without a distance
    // (the same decision, so the same draws and poses).
    if (config_.spawn_clearance <= index_.clearance_margin()) {
      if (!index_.ClearanceLess(p, config_.spawn_clearance)) return {p.x, p.y, yaw};
      continue;
    }
    if (index_.ClearanceBelow(p, config_.spawn_clearance)) continue;
    if (ClearanceBruteForce(m, p) >= config_.spawn_clearance) return {p.x, p.y, yaw};
  }
  throw InputError(m.source, "a map with free space at least " +
                                 FormatRounded(config_.spawn_clearance) +
                                 " m from every wall for random spawns");
}

Pose Env::Jitter(const Pose& pose, Rng& rng) const {
  if (config_.start_jitter <= 0.0 && config_.start_jitter_yaw <= 0.0) return pose;
  const double j = config_.start_jitter, jy = config_.start_jitter_yaw;
  // A jittered pose that would collide is drawn again; the start itself is known to be free.
  for (int k = 0; k < kMaxJitterTries; ++k) {
    const Pose p{pose.x + rng.Uniform(-j, j), pose.y + rng.Uniform(-j, j),
                 pose.yaw + rng.Uniform(-jy, jy)};
    if (!Collides({p.x, p.y})) return p;
  }
  return pose;
}

const Observation& Env::Reset(Rng& rng) {
  const Map& m = index_.map();
  Pose pose;
  // A map without start poses (a SLAM map, say) spawns at random under kStarts too.
  if (config_.spawn == SpawnMode::kRandom ||
      (config_.spawn == SpawnMode::kStarts && m.starts.empty())) {
    pose = RandomFreePose(rng);
  } else {
    if (m.starts.empty()) {
      throw InputError(m.source, std::string("starts: at least one start pose for spawn mode ") +
                                     SpawnModeName(config_.spawn));
    }
    pose = config_.spawn == SpawnMode::kOrigin
               ? m.starts.front()
               : m.starts[rng.Below(static_cast<std::uint32_t>(m.starts.size()))];
    pose = Jitter(pose, rng);
  }
  return ResetTo(pose, rng.Next());
}

const Observation& Env::ResetTo(const Pose& pose, std::uint64_t noise_seed) {
  world_.Reset(pose);
  clearance_bound_ = Collides({pose.x, pose.y}) ? 0.0 : config_.collision_distance;
  noise_.Seed(noise_seed);
  steps_ = 0;
  streak_ = 0;
  Observe();
  return observation_;
}

void Env::Observe() {
  lidar_.Scan(world_.pose(), scan_, &noise_);
  observation_ = perception_.Perceive(scan_);
}

StepResult Env::StepCommand(double v, double w) {
  const double commanded = v;
  if (config_.v_noise > 0.0) v *= std::max(0.0, 1.0 + config_.v_noise * noise_.Normal());
  if (config_.w_noise > 0.0) w += config_.w_noise * noise_.Normal();
  world_.Step(v, w, clearance_bound_);
  ++steps_;
  Observe();
  const Pose p = world_.pose();
  const bool collided = Collides({p.x, p.y}) || world_.InContact();
  // Exactly what Collides() certified: at least collision_distance from every wall, else no bound.
  clearance_bound_ = collided ? 0.0 : config_.collision_distance;
  streak_ = NextStreak(observation_, streak_);
  StepResult r;
  r.observation = &observation_;
  r.collided = collided;
  r.streak = streak_;
  r.reward = Reward(config_.reward, observation_, streak_, collided, commanded);
  return r;
}

}  // namespace wallfollow
