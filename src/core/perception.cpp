#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <wallfollow/perception.hpp>

namespace wallfollow {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// How far outside a sector's bounds a beam still belongs to it: 1 % of a beam step, at least
// 1e-4 degrees. A sensor_msgs/LaserScan carries angle_min and angle_increment as float32, which
// moves a beam by up to ~4e-5 degrees (a full turn's rounding); a bound that falls on a beam must
// select it all the same, and no beam between two bounds moves by a step.
double SectorTolerance(const LidarConfig& lidar) {
  return std::max(0.01 * lidar.angle_increment / kDegToRad, 1e-4);
}

// Beams whose angle, wrapped to (-180, 180] degrees, lies in [from, to] (within the tolerance).
std::vector<int> BeamsIn(const LidarConfig& lidar, double from_deg, double to_deg) {
  const double tol = SectorTolerance(lidar);
  std::vector<int> out;
  for (int i = 0; i < lidar.num_beams; ++i) {
    double a = (lidar.angle_min + i * lidar.angle_increment) / kDegToRad;
    a = std::remainder(a, 360.0);
    if (a <= -180.0 + tol) a += 360.0;
    if (a >= from_deg - tol && a <= to_deg + tol) out.push_back(i);
  }
  return out;
}

// The smallest valid reading; readings below range_min and NaN are ignored (the comparison is
// false for NaN).
double MinOver(std::span<const float> scan, const std::vector<int>& beams, float range_min) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float m = kInf;
  for (int i : beams) {
    const float v = scan[i];
    m = std::min(m, v >= range_min ? v : kInf);
  }
  return m;
}

}  // namespace

Perception::Perception(const PerceptionConfig& config, const LidarConfig& lidar)
    : config_(config),
      front_(BeamsIn(lidar, config.front_from, config.front_to)),
      front_right_(BeamsIn(lidar, config.front_right_from, config.front_right_to)),
      right_(BeamsIn(lidar, config.right_from, config.right_to)),
      fit_(BeamsIn(lidar, config.fit_from, config.fit_to)),
      aligned_(config.aligned_within * kDegToRad),
      range_min_(static_cast<float>(lidar.range_min)) {
  for (int i : fit_) {
    const double a = lidar.angle_min + i * lidar.angle_increment;
    fit_cos_.push_back(std::cos(a));
    fit_sin_.push_back(std::sin(a));
  }
}

DistanceBin Perception::Bin(double range) const {
  if (range < config_.close_below) return DistanceBin::kClose;
  if (range > config_.far_above) return DistanceBin::kFar;
  return DistanceBin::kGood;
}

Observation Perception::Perceive(std::span<const float> scan) const {
  Observation o;
  o.front = MinOver(scan, front_, range_min_);
  o.front_right = MinOver(scan, front_right_, range_min_);
  o.right = MinOver(scan, right_, range_min_);
  o.front_bin = Bin(o.front);
  o.front_right_bin = Bin(o.front_right);
  o.right_bin = Bin(o.right);

  // Normal equations of y = m x + c over the near returns.
  Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
  Eigen::Vector2d atb = Eigen::Vector2d::Zero();
  // Branch-free: far or missing returns add exact zeros, so the sums are those of the near ones.
  double sxx = 0, sx = 0, sxy = 0, sy = 0;
  int n = 0;
  for (size_t k = 0; k < fit_.size(); ++k) {
    const double r = scan[fit_[k]];
    const bool near = r < config_.fit_max_range && r >= range_min_;
    const double x = near ? r * fit_cos_[k] : 0.0, y = near ? r * fit_sin_[k] : 0.0;
    sxx += x * x;
    sx += x;
    sxy += x * y;
    sy += y;
    n += near ? 1 : 0;
  }
  ata(0, 0) = sxx;
  ata(0, 1) = sx;
  ata(1, 1) = static_cast<double>(n);
  atb(0) = sxy;
  atb(1) = sy;
  o.fit_points = n;
  if (n < config_.fit_min_points) {
    o.phi = 0.0;
    o.orientation = Orientation::kAligned;
    return o;
  }
  ata(1, 0) = ata(0, 1);
  const double spread = sxx - sx * sx / n;  // n * variance of x
  if (spread <= 1e-12 * std::max(1.0, ata(0, 0))) {
    // All points at one x: the wall is perpendicular to the heading.
    o.phi = std::numbers::pi / 2;
  } else {
    const Eigen::Vector2d mc = ata.ldlt().solve(atb);
    o.phi = std::atan(mc(0));
  }
  if (o.phi < -aligned_) {
    o.orientation = Orientation::kLeftBiased;
  } else if (o.phi > aligned_) {
    o.orientation = Orientation::kRightBiased;
  } else {
    o.orientation = Orientation::kAligned;
  }
  return o;
}

}  // namespace wallfollow
