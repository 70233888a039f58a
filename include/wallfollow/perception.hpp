#pragma once

#include <span>
#include <vector>
#include <wallfollow/lidar.hpp>
#include <wallfollow/spaces.hpp>

namespace wallfollow {

// How a scan becomes a state. Sector bounds are inclusive, in the robot frame (0 ahead, negative
// to the right).
struct PerceptionConfig {
  double front_from = -15.0;        // degrees
  double front_to = 15.0;           // degrees
  double front_right_from = -60.0;  // degrees
  double front_right_to = -30.0;    // degrees
  double right_from = -105.0;       // degrees
  double right_to = -75.0;          // degrees
  double close_below = 0.5;         // meters; a minimum below this is Close
  double far_above = 1.0;           // meters; a minimum above this is Far, otherwise Good
  double fit_from = -135.0;         // degrees, first beam of the orientation fit
  double fit_to = -45.0;            // degrees, last beam of the orientation fit
  double fit_max_range = 3.0;       // meters; only nearer returns enter the fit
  int fit_min_points = 5;           // fewer points than this read as aligned
  double aligned_within = 22.5;     // degrees; |phi| up to this is aligned (pi/8)
};

// What the robot perceives of one scan.
struct Observation {
  double front = 0;        // meters, sector minimum (+infinity: no return)
  double front_right = 0;  // meters
  double right = 0;        // meters
  double phi = 0;          // radians, orientation of the fitted right wall
  int fit_points = 0;      // returns used by the fit
  DistanceBin front_bin = DistanceBin::kFar;
  DistanceBin front_right_bin = DistanceBin::kFar;
  DistanceBin right_bin = DistanceBin::kFar;
  Orientation orientation = Orientation::kAligned;

  int state() const { return StateIndex(front_bin, front_right_bin, right_bin, orientation); }
};

// Sector minima and the orientation fit. The fit is least squares (Eigen) of y = m x + c over
// the fit beams' hit points in the robot frame (x forward, y left), and phi = atan(m):
//
//       x (ahead)                phi > 0: the wall comes closer ahead (heading into it):
//       ^                                  right_biased
//       |      \   <- wall       phi = 0:  the wall runs parallel to the heading: aligned
//  y <--+       \               phi < 0:  the wall falls away ahead (heading away from it):
//      robot                               left_biased
class Perception {
 public:
  Perception(const PerceptionConfig& config, const LidarConfig& lidar);

  // Allocation-free. Readings below the LiDAR's range_min and NaN count as no return, as REP 117
  // says of invalid measurements; +infinity is no return.
  Observation Perceive(std::span<const float> scan) const;

  DistanceBin Bin(double range) const;
  const PerceptionConfig& config() const { return config_; }

 private:
  PerceptionConfig config_;
  std::vector<int> front_, front_right_, right_, fit_;  // beam indices of each sector
  std::vector<double> fit_cos_, fit_sin_;
  double aligned_ = 0;   // radians
  float range_min_ = 0;  // meters; nearer readings (0, NaN) are invalid (REP 117)
};

}  // namespace wallfollow
