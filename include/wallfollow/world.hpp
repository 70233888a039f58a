#pragma once

#include <memory>
#include <wallfollow/map.hpp>

class b2World;
class b2Body;

namespace wallfollow {

// The rigid-body simulation: Box2D with the map's static walls and one dynamic circular robot.
struct WorldConfig {
  double robot_radius = 0.10;   // meters, Triton's base
  double robot_density = 20.0;  // kg/m^2 (mass only matters in contacts)
  double control_period = 0.1;  // seconds per Step()
  int substeps = 1;             // Box2D steps per control period (README "Sub-steps")
  int velocity_iterations = 8;  // Box2D solver iterations
  int position_iterations = 3;  // Box2D solver iterations
};

// Owns the b2World. The robot is driven by direct velocity control, as the Gazebo planar-move
// plugin does: every sub-step sets its linear velocity along the current heading and its angular
// velocity, then advances Box2D.
class World {
 public:
  // `map` must outlive the World.
  World(const Map& map, const WorldConfig& config);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Places a fresh robot body at `pose` with zero velocity. A fresh body makes every episode
  // independent of what the previous one did (no contact or warm-start history).
  void Reset(const Pose& pose);

  // Applies (v, w) for one control period. v in m/s along the heading, w in rad/s. `clearance`
  // (meters) is a lower bound on the distance from the robot's centre to every wall now, if the
  // caller knows one: while |v| times the period stays short of it less the robot's radius and
  // Box2D's skin and slop, no wall can be met within the period, and Box2D's continuous
  // collision (a time of impact against every wall fixture near the robot, each sub-step: a fifth
  // of a step on a map of thousands of small boxes) is skipped. It would move nothing: the pose is
  // the same bit for bit.
  void Step(double v, double w, double clearance = 0.0);

  Pose pose() const;
  // Whether Box2D reports a touching contact between the robot and any wall.
  bool InContact() const;

  const WorldConfig& config() const { return config_; }
  // Non-owning access for tests that cast against the same geometry.
  const b2World& b2() const { return *world_; }

 private:
  WorldConfig config_;
  std::unique_ptr<b2World> world_;
  b2Body* walls_ = nullptr;  // non-owning; owned by world_
  b2Body* robot_ = nullptr;  // non-owning; owned by world_
};

}  // namespace wallfollow
