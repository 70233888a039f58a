#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <wallfollow/perception.hpp>

namespace wallfollow {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// How far outside a sector's bounds a beam still belongs to it: 1 % of a beam step, at least
// 1e-4 degrees. A sensor_msgs/LaserScan carries angle_min and angle_increment as float32, which
// moves a beam by up to ~4e-5 degrees (a full turn's rounding); a bound that falls on a beam must
// select it all the same, and no beam between two bounds moves by a step.
// A clockwise LiDAR (negative angle_increment) has the same tolerance as a counter-clockwise one.
double SectorTolerance(const LidarConfig& lidar) {
  return std::max(0.01 * std::abs(lidar.angle_increment) / kDegToRad, 1e-4);
}

// Beam i's angle in degrees, wrapped to (-180, 180] (within the tolerance).
double BeamDegrees(const LidarConfig& lidar, int i, double tol) {
  const double a = std::remainder((lidar.angle_min + i * lidar.angle_increment) / kDegToRad, 360.0);
  return a <= -180.0 + tol ? a + 360.0 : a;
}

// Beams whose angle lies in [from, to] (within the tolerance).
std::vector<int> BeamsIn(const LidarConfig& lidar, double from_deg, double to_deg) {
  const double tol = SectorTolerance(lidar);
  std::vector<int> out;
  for (int i = 0; i < lidar.num_beams; ++i) {
    const double a = BeamDegrees(lidar, i, tol);
    if (a >= from_deg - tol && a <= to_deg + tol) out.push_back(i);
  }
  return out;
}

// The scan beam nearest direction `angle` (radians), or -1 when no beam lies within half a step
// (a scan narrower than a full turn); the nearer of two (a scan whose last beam repeats its
// first), the lower index on a tie.
int NearestBeam(const LidarConfig& scan, double angle) {
  int best = -1;
  double best_err = 0;
  for (int turns = -2; turns <= 2; ++turns) {
    const double d = (angle + turns * 2 * std::numbers::pi - scan.angle_min) / scan.angle_increment;
    const double k = std::floor(d + 0.5);
    const double err = std::abs(d - k);
    if (k < 0 || k >= scan.num_beams) continue;
    const int i = static_cast<int>(k);
    if (best < 0 || err < best_err || (err == best_err && i < best)) {
      best = i;
      best_err = err;
    }
  }
  return best;
}

// The scan beams that the trained layout's beams `trained_beams` read (-1: none).
std::vector<int> ScanBeams(const LidarConfig& trained, const LidarConfig& scan,
                           const std::vector<int>& trained_beams) {
  std::vector<int> out;
  for (int i : trained_beams) {
    out.push_back(NearestBeam(scan, trained.angle_min + i * trained.angle_increment));
  }
  return out;
}

// Readings a beam treats as no return: beyond range_max (a driver's "nothing there" value; REP
// 117 would send +infinity).
float NoReturnAbove(const LidarConfig& lidar) {
  return std::isnan(lidar.range_max) ? std::numeric_limits<float>::infinity()
                                     : static_cast<float>(lidar.range_max);
}

// The smallest valid reading; readings below range_min or above range_max and NaN are ignored
// (the comparisons are false for NaN).
double MinOver(std::span<const float> scan, const std::vector<int>& beams, float range_min,
               float range_max) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float m = kInf;
  for (int i : beams) {
    const float v = i >= 0 ? scan[i] : kInf;
    m = std::min(m, v >= range_min && v <= range_max ? v : kInf);
  }
  return m;
}

// MinOver over the consecutive beams [0, count) of `r`, eight at a time: the same minimum,
// except that of equal readings another may be kept, which only a zero's sign could tell
// (SectorMin reads a zero again in order).
[[gnu::target_clones("avx2", "default")]] float MinRun(const float* r, int count, float range_min,
                                                       float range_max) {
  using Float8 = float __attribute__((vector_size(32)));
  constexpr float kInf = std::numeric_limits<float>::infinity();
  Float8 m = Float8{} + kInf;
  int k = 0;
  for (; k + 8 <= count; k += 8) {
    Float8 v;
    std::memcpy(&v, r + k, sizeof v);
    m = (v >= range_min) & (v <= range_max) & (v < m) ? v : m;
  }
  float best = kInf;
  for (int j = 0; j < 8; ++j) best = m[j] < best ? m[j] : best;
  for (; k < count; ++k) {
    const float v = r[k];
    if (v >= range_min && v <= range_max && v < best) best = v;
  }
  return best;
}

// The orientation fit's sums over consecutive beams, in their order (Perceive's loop).
struct FitSums {
  double sxx = 0, sx = 0, sxy = 0, sy = 0;
  int n = 0;
};

// Adds beams [0, count) of `r`, directions c[k] and s[k], to `f` as Perceive's loop does, bit for
// bit: four beams' points at a time, each beam's terms then added in order as one vector
// (sxx, sx, sxy, sy) of the four sums.
[[gnu::target_clones("avx2", "default")]] void AddFitRun(const float* r, const double* c,
                                                         const double* s, int count,
                                                         double max_range, float range_min,
                                                         float range_max, FitSums& f) {
  using Float4 = float __attribute__((vector_size(16)));
  using Double4 = double __attribute__((vector_size(32)));
  using Mask4 = long long __attribute__((vector_size(32)));
  const double lo = range_min, hi = range_max;
  Double4 sums = {f.sxx, f.sx, f.sxy, f.sy};
  Mask4 near_lanes = {};
  int k = 0;
  for (; k + 4 <= count; k += 4) {
    Float4 rf;
    Double4 cv, sv;
    std::memcpy(&rf, r + k, sizeof rf);
    std::memcpy(&cv, c + k, sizeof cv);
    std::memcpy(&sv, s + k, sizeof sv);
    const Double4 v = __builtin_convertvector(rf, Double4);
    const Mask4 near = (v < max_range) & (v >= lo) & (v <= hi);
    const Double4 x = near ? v * cv : Double4{}, y = near ? v * sv : Double4{};
    const Double4 xx = x * x, xy = x * y;
    near_lanes -= near;  // a near lane is -1
    // Beam j's terms (xx_j, x_j, xy_j, y_j): the four vectors transposed.
    const Double4 t0 = __builtin_shufflevector(xx, x, 0, 4, 2, 6);
    const Double4 t1 = __builtin_shufflevector(xx, x, 1, 5, 3, 7);
    const Double4 t2 = __builtin_shufflevector(xy, y, 0, 4, 2, 6);
    const Double4 t3 = __builtin_shufflevector(xy, y, 1, 5, 3, 7);
    sums += __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
    sums += __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    sums += __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    sums += __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
  }
  double sxx = sums[0], sx = sums[1], sxy = sums[2], sy = sums[3];
  int n = f.n + static_cast<int>(near_lanes[0] + near_lanes[1] + near_lanes[2] + near_lanes[3]);
  for (; k < count; ++k) {
    const double v = r[k];
    const bool near = v < max_range && v >= lo && v <= hi;
    const double x = near ? v * c[k] : 0.0, y = near ? v * s[k] : 0.0;
    sxx += x * x;
    sx += x;
    sxy += x * y;
    sy += y;
    n += near ? 1 : 0;
  }
  f = {sxx, sx, sxy, sy, n};
}

// The four sectors the perception reads, with the names its messages give them; the fit
// sector's name is the caller's.
struct Sector {
  const char* name;
  double from, to;  // degrees
};
std::array<Sector, 4> Sectors(const PerceptionConfig& config, const char* fit_name) {
  return {{{"front", config.front_from, config.front_to},
           {"front_right", config.front_right_from, config.front_right_to},
           {"right", config.right_from, config.right_to},
           {fit_name, config.fit_from, config.fit_to}}};
}

}  // namespace

Perception::Perception(const PerceptionConfig& config, const LidarConfig& lidar)
    : Perception(config, lidar, lidar) {}

Perception::Perception(const PerceptionConfig& config, const LidarConfig& trained,
                       const LidarConfig& scan)
    : config_(config),
      front_(ScanBeams(trained, scan, BeamsIn(trained, config.front_from, config.front_to))),
      front_right_(ScanBeams(trained, scan,
                             BeamsIn(trained, config.front_right_from, config.front_right_to))),
      right_(ScanBeams(trained, scan, BeamsIn(trained, config.right_from, config.right_to))),
      fit_(ScanBeams(trained, scan, BeamsIn(trained, config.fit_from, config.fit_to))),
      front_runs_(Runs(front_)),
      front_right_runs_(Runs(front_right_)),
      right_runs_(Runs(right_)),
      fit_runs_(Runs(fit_)),
      aligned_(config.aligned_within * kDegToRad),
      range_min_(static_cast<float>(scan.range_min)),
      range_max_(NoReturnAbove(scan)) {
  // The fit places each reading at its trained beam's angle: a scan that has a beam there gives
  // the trained points bit for bit.
  for (int i : BeamsIn(trained, config.fit_from, config.fit_to)) {
    const double a = trained.angle_min + i * trained.angle_increment;
    fit_cos_.push_back(std::cos(a));
    fit_sin_.push_back(std::sin(a));
  }
}

DistanceBin Perception::Bin(double range) const {
  if (range < config_.close_below) return DistanceBin::kClose;
  if (range > config_.far_above) return DistanceBin::kFar;
  return DistanceBin::kGood;
}

std::vector<Perception::Run> Perception::Runs(const std::vector<int>& beams) {
  std::vector<Run> runs;
  for (size_t k = 0; k < beams.size(); ++k) {
    if (beams[k] < 0) return {};
    if (!runs.empty() && beams[k] == runs.back().first + runs.back().count) {
      ++runs.back().count;
    } else {
      runs.push_back({beams[k], 1, static_cast<int>(k)});
    }
  }
  return runs;
}

double Perception::SectorMin(std::span<const float> scan, const std::vector<int>& beams,
                             const std::vector<Run>& runs) const {
  if (runs.empty()) return MinOver(scan, beams, range_min_, range_max_);
  float m = std::numeric_limits<float>::infinity();
  for (const Run& run : runs) {
    m = std::min(m, MinRun(scan.data() + run.first, run.count, range_min_, range_max_));
  }
  // Of a +0 and a -0 reading (with range_min 0) MinOver keeps the first.
  return m == 0.0f ? MinOver(scan, beams, range_min_, range_max_) : m;
}

Observation Perception::Perceive(std::span<const float> scan) const {
  Observation o;
  o.front = SectorMin(scan, front_, front_runs_);
  o.front_right = SectorMin(scan, front_right_, front_right_runs_);
  o.right = SectorMin(scan, right_, right_runs_);
  o.front_bin = Bin(o.front);
  o.front_right_bin = Bin(o.front_right);
  o.right_bin = Bin(o.right);

  // Normal equations of y = m x + c over the near returns.
  Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
  Eigen::Vector2d atb = Eigen::Vector2d::Zero();
  // Branch-free: far or missing returns add exact zeros, so the sums are those of the near ones.
  FitSums f;
  if (!fit_runs_.empty()) {
    for (const Run& run : fit_runs_) {
      AddFitRun(scan.data() + run.first, fit_cos_.data() + run.at, fit_sin_.data() + run.at,
                run.count, config_.fit_max_range, range_min_, range_max_, f);
    }
  } else {
    for (size_t k = 0; k < fit_.size(); ++k) {
      const double r = fit_[k] >= 0 ? scan[fit_[k]] : std::numeric_limits<double>::infinity();
      const bool near = r < config_.fit_max_range && r >= range_min_ && r <= range_max_;
      const double x = near ? r * fit_cos_[k] : 0.0, y = near ? r * fit_sin_[k] : 0.0;
      f.sxx += x * x;
      f.sx += x;
      f.sxy += x * y;
      f.sy += y;
      f.n += near ? 1 : 0;
    }
  }
  const double sxx = f.sxx, sx = f.sx, sxy = f.sxy, sy = f.sy;
  const int n = f.n;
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

std::string ScanLayoutProblem(const PerceptionConfig& config, const LidarConfig& trained,
                              const LidarConfig& scan) {
  char buf[200];
  if (!(scan.range_max > scan.range_min)) {
    std::snprintf(buf, sizeof buf, "range_max %g m is not above range_min %g m", scan.range_max,
                  scan.range_min);
    return buf;
  }
  // Nearer than this, the trained LiDAR saw what this one reads as no return.
  const double needed = std::max(config.far_above, config.fit_max_range);
  if (scan.range_max < needed) {
    std::snprintf(buf, sizeof buf,
                  "range_max %g m is below the %g m the table's perception reads (far_above %g m, "
                  "fit_max_range %g m)",
                  scan.range_max, needed, config.far_above, config.fit_max_range);
    return buf;
  }
  // Beams over more than one turn (an angle_increment of 2 pi: every beam straight ahead) were
  // each "within half a step" of any direction, and the robot drove by them.
  const double step = std::abs(scan.angle_increment);
  const double span = step * (scan.num_beams - 1);
  if (scan.num_beams > 1 && span > 2 * std::numbers::pi + step / 2) {
    std::snprintf(buf, sizeof buf,
                  "beams over %g degrees, more than one turn (%d beams %g degrees apart)",
                  span / kDegToRad, scan.num_beams, step / kDegToRad);
    return buf;
  }
  for (const auto& sector : Sectors(config, "orientation fit")) {
    const double tol = SectorTolerance(trained);
    for (int i : BeamsIn(trained, sector.from, sector.to)) {
      if (NearestBeam(scan, trained.angle_min + i * trained.angle_increment) < 0) {
        std::snprintf(buf, sizeof buf,
                      "no beam within half a step of %g degrees: the scan does not cover the %s "
                      "sector (%g to %g degrees)",
                      BeamDegrees(trained, i, tol), sector.name, sector.from, sector.to);
        return buf;
      }
    }
  }
  return "";
}

std::string EmptySector(const PerceptionConfig& config, const LidarConfig& lidar) {
  const double tol = SectorTolerance(lidar);
  for (const auto& sector : Sectors(config, "fit")) {
    // In each turn the beams' angles pass through, the beams next to the sector's lower bound: a
    // sector holds a beam exactly when one of them lies in it (as BeamsIn decides), without a
    // pass over every beam. Beams span at most num_beams turns.
    bool found = false;
    const double span = (lidar.num_beams - 1) * lidar.angle_increment;
    const double first = std::min(lidar.angle_min, lidar.angle_min + span);
    const double last = std::max(lidar.angle_min, lidar.angle_min + span);
    const auto lowest = static_cast<long long>(std::floor(first / (2 * std::numbers::pi))) - 1;
    const auto highest = static_cast<long long>(std::ceil(last / (2 * std::numbers::pi))) + 1;
    for (long long turn = lowest; turn <= highest && !found; ++turn) {
      const double base = static_cast<double>(turn) * 2 * std::numbers::pi - lidar.angle_min;
      const double a = (base + (sector.from - tol) * kDegToRad) / lidar.angle_increment;
      const double b = (base + (sector.to + tol) * kDegToRad) / lidar.angle_increment;
      const double lo = std::min(a, b), hi = std::max(a, b);
      if (hi < -1 || lo > lidar.num_beams) continue;
      const long long k = std::max<long long>(0, static_cast<long long>(std::ceil(lo)));
      for (long long i = k - 1; i <= k + 1 && !found; ++i) {
        if (i < 0 || i >= lidar.num_beams) continue;
        const double deg = BeamDegrees(lidar, static_cast<int>(i), tol);
        found = deg >= sector.from - tol && deg <= sector.to + tol;
      }
    }
    if (!found) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s (%g to %g degrees)", sector.name, sector.from, sector.to);
      return buf;
    }
  }
  return "";
}

}  // namespace wallfollow
