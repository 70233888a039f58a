#pragma once

#include <span>
#include <vector>
#include <wallfollow/lidar.hpp>
#include <wallfollow/map.hpp>
#include <wallfollow/wall_index.hpp>
#include <wallfollow/world.hpp>

namespace wallfollow {

// The reference our LiDAR is checked and timed against: one b2World::RayCast per beam with a
// closest-hit callback that ignores the robot (Flatland's method). Same conventions as Lidar::Scan
// (no return reads +infinity), without range_min and noise.
void Box2DScan(const World& world, const Pose& pose, const LidarConfig& config,
               std::span<float> out);

// A double-precision cast of every beam against the index's surfaces and circles (the tree walked
// with a slab test per node), with range_min and range_max as Lidar::Scan has them: the accuracy
// reference for both casters.
void ExactScan(const WallIndex& index, const Pose& pose, const LidarConfig& config,
               std::span<float> out);

// The sine of the angle between a beam of world angle `beam_angle` (radians) and the surface or
// circle of `index` (the surfaces it casts: merged, hidden ones dropped) that contains `hit`, or
// 0 when the hit is within 1 mm of a surface's end (a corner) or on nothing. Found through the
// index's tree. Used to leave grazing beams out of comparisons.
double IncidenceSine(const WallIndex& index, Vec2 hit, double beam_angle);

// How our LiDAR and Box2D's ray cast agree over `poses`: the largest |difference| over beams
// whose hit points, ours and Box2D's, are more than 1 degree from grazing and not at a corner.
struct Agreement {
  double max_abs_diff = 0;        // meters
  double max_abs_diff_steep = 0;  // meters, over beams more than 5 degrees from grazing
  double max_abs_diff_exact = 0;  // meters, ours against ExactScan over the same beams
  int compared = 0;               // beams compared
  int return_mismatches = 0;      // beams where exactly one caster has no return
};
Agreement CompareWithBox2D(const Map& map, const WallIndex& index, const LidarConfig& config,
                           const std::vector<Pose>& poses);

}  // namespace wallfollow
