// wallfollow-bench: the census of a scan's candidates (which give a return, and why the others
// do not).
#include <cmath>
#include <span>
#include <wallfollow/lidar.hpp>

#include "bench.hpp"

namespace wallfollow::bench {
namespace {

constexpr double kPi = std::numbers::pi;

// Whether a surface from `r` (relative to the sensor) along `e`, world frame, faces the sensor
// within range_max, and whether some beam of a sensor with yaw `yaw` points into its window.
struct Facing {
  bool facing = false, beam = false;
};
Facing FacingAndBeam(const LidarConfig& lc, double yaw, double rx, double ry, double ex,
                     double ey) {
  Facing f;
  const double cross = rx * ey - ry * ex;
  f.facing = cross > 0 && cross * cross <= lc.range_max * lc.range_max * (ex * ex + ey * ey);
  if (!f.facing) return f;
  const double turn = 2 * kPi;
  double lo = std::remainder(std::atan2(ry, rx) - yaw - lc.angle_min, turn);
  if (lo < 0) lo += turn;
  double hi = std::atan2(ry + ey, rx + ex) - yaw - lc.angle_min;
  hi = lo + std::remainder(hi - lo, turn);
  if (hi < lo) hi += turn;
  const auto period = static_cast<long long>(std::llround(turn / lc.angle_increment));
  for (auto k = static_cast<long long>(std::ceil(lo / lc.angle_increment));
       k <= static_cast<long long>(std::floor(hi / lc.angle_increment)) && !f.beam; ++k) {
    f.beam = k % period < lc.num_beams;
  }
  return f;
}

}  // namespace

Visibility Census(const WallIndex& index, Lidar& lidar, const std::vector<Pose>& poses) {
  constexpr std::size_t kMaxCandidates = 4096;
  const std::vector<std::int32_t> all = index.AllItems();
  const LidarConfig& lc = lidar.config();
  std::vector<float> full(lc.num_beams), alone(lc.num_beams);
  Visibility v;
  v.hits.resize(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    const Pose& p = poses[k];
    std::span<const std::int32_t> candidates = all;
    const std::int32_t *first = nullptr, *last = nullptr;
    if (lc.range_max <= index.visible_set_range() &&
        index.VisibleFrom({p.x, p.y}, lc.range_min, first, last)) {
      candidates = {first, last};
    }
    if (candidates.size() > kMaxCandidates) return {};
    v.candidates += static_cast<double>(candidates.size());
    lidar.Scan(p, full);
    for (const std::int32_t item : candidates) {
      lidar.ScanOnly(p, {&item, 1}, alone);
      bool hit = false;
      for (int i = 0; i < lc.num_beams && !hit; ++i) {
        hit = std::isfinite(full[i]) && alone[i] == full[i];
      }
      if (hit) {
        v.hits[k].push_back(item);
        continue;
      }
      Facing f{true, true};
      if (item >= 0) {
        const WallIndex::Edge& g = index.edges()[static_cast<std::size_t>(item)];
        f = FacingAndBeam(lc, p.yaw, g.a.x - p.x, g.a.y - p.y, g.e.x, g.e.y);
      }
      (!f.facing ? v.facing_away : !f.beam ? v.between_beams : v.hidden) += 1;
    }
  }
  const auto n = static_cast<double>(poses.size());
  v.candidates /= n;
  v.facing_away /= n;
  v.between_beams /= n;
  v.hidden /= n;
  return v;
}

}  // namespace wallfollow::bench
