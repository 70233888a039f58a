#pragma once

#include <span>
#include <string>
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
  // For scans of another layout than the one trained with (a real LaserScan's: another start
  // angle, turning direction, number of beams, range limits): each beam of the trained layout's
  // sectors reads the scan's beam nearest its direction, at the trained beam's angle, so a scan
  // with a beam in every trained direction (360 beams from -pi, 720 at half degrees, clockwise,
  // float32 angles) reads the trained layout's readings bit for bit. Readings are judged by the
  // scan's range_min and range_max. Perception(config, lidar) is Perception(config, lidar, lidar).
  Perception(const PerceptionConfig& config, const LidarConfig& trained, const LidarConfig& scan);

  // Allocation-free. Readings below the LiDAR's range_min, above its range_max, NaN and
  // -infinity count as no return, as REP 117 says of invalid measurements; +infinity is no
  // return.
  Observation Perceive(std::span<const float> scan) const;

  DistanceBin Bin(double range) const;
  const PerceptionConfig& config() const { return config_; }

 private:
  // A sector's beams as runs of consecutive scan beams (a scan of the trained layout), in the
  // sector's order; empty when a beam has no scan beam. Read without an index per beam.
  struct Run {
    int first = 0, count = 0;  // scan beams [first, first + count)
    int at = 0;                // the run's first beam in the sector's order
  };
  static std::vector<Run> Runs(const std::vector<int>& beams);
  double SectorMin(std::span<const float> scan, const std::vector<int>& beams,
                   const std::vector<Run>& runs) const;

  PerceptionConfig config_;
  std::vector<int> front_, front_right_, right_, fit_;  // scan beam of each sector beam (-1: none)
  std::vector<Run> front_runs_, front_right_runs_, right_runs_, fit_runs_;
  std::vector<double> fit_cos_, fit_sin_;
  double aligned_ = 0;   // radians
  float range_min_ = 0;  // meters; nearer readings (0, NaN) are invalid (REP 117)
  float range_max_ = 0;  // meters; farther readings are no return
};

// Why scans of layout `scan` (a real LaserScan's: its beams, range_min and range_max) cannot give
// the states a table trained with `config` and the LiDAR `trained` would for the same surroundings,
// or "" when they can: range_max not above range_min, range_max below far_above or fit_max_range
// (nearer walls would read as no return), or a trained sector beam with no scan beam within half
// a step of its direction (a scan narrower than 360 degrees).
std::string ScanLayoutProblem(const PerceptionConfig& config, const LidarConfig& trained,
                              const LidarConfig& scan);

// The first sector of `config` (front, front_right, right, the orientation fit) that holds no beam
// of `lidar`, as "right (-105 to -75 degrees)", or "" when each holds one. A sector without a beam
// reads no wall whatever the surroundings (10 beams over 10 degrees, say): its state is constant.
std::string EmptySector(const PerceptionConfig& config, const LidarConfig& lidar);

}  // namespace wallfollow
