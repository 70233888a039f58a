// wallfollow-bench: our LiDAR against Box2D's ray cast, per scan, and what a scan touches.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <wallfollow/error.hpp>
#include <wallfollow/reference_caster.hpp>
#include <wallfollow/world.hpp>

#include "bench.hpp"

namespace wallfollow::bench {
namespace {

constexpr double kPi = std::numbers::pi;

// Microseconds per item of the fastest of repeated calls of pass() over 0.2 s, `per_pass` items
// each: a pass takes milliseconds, so a burst of load on a shared machine spoils the passes it
// overlaps, not the whole repeat.
template <typename Pass>
double FastestPass(const Pass& pass, double per_pass) {
  double best = std::numeric_limits<double>::infinity();
  const auto t0 = Clock::now();
  do {
    const auto t1 = Clock::now();
    pass();
    best = std::min(best, Seconds(t1) * 1e6 / per_pass);
  } while (Seconds(t0) < 0.2);
  return best;
}

}  // namespace

std::vector<Pose> RandomPoses(const Map& map, int n) {
  Rng rng(99);
  std::vector<Pose> poses;
  // Bounded: a map with no point 0.3 m from its walls (a lone wall, whose bounds are the wall)
  // drew for ever.
  for (int tries = 0; static_cast<int>(poses.size()) < n && tries < 1000 * std::max(n, 1);
       ++tries) {
    const Pose p{rng.Uniform(map.lower.x, map.upper.x), rng.Uniform(map.lower.y, map.upper.y),
                 rng.Uniform(-kPi, kPi)};
    if (ClearanceBruteForce(map, {p.x, p.y}) >= 0.3) poses.push_back(p);
  }
  if (poses.empty()) {
    throw InputError(map.source.empty() ? map.name : map.source,
                     "a map with free space 0.3 m from every wall for the LiDAR's poses, found "
                     "none in " +
                         std::to_string(1000 * std::max(n, 1)) + " draws");
  }
  return poses;
}

std::vector<Pose> WallPoses(const WallIndex& index, int n) {
  const std::vector<WallIndex::Edge>& edges = index.edges();
  std::vector<double> cumulative;
  double total = 0;
  for (const WallIndex::Edge& g : edges) cumulative.push_back(total += std::hypot(g.e.x, g.e.y));
  Rng rng(98);
  std::vector<Pose> poses;
  // Bounded: a map without room beside its walls yields fewer poses.
  for (int tries = 0; static_cast<int>(poses.size()) < n && tries < 1000 * n && total > 0;
       ++tries) {
    const double at = rng.Uniform(0.0, total);
    const auto k = static_cast<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin());
    const WallIndex::Edge& g = edges[std::min(k, edges.size() - 1)];
    const double len = std::hypot(g.e.x, g.e.y), u = rng.Uniform(0.0, 1.0);
    const double d = rng.Uniform(0.5, 1.0);
    // Free space lies on the left of a -> b: the normal (-e.y, e.x) points into it.
    const Pose p{g.a.x + u * g.e.x - d * g.e.y / len, g.a.y + u * g.e.y + d * g.e.x / len,
                 std::atan2(g.e.y, g.e.x) + rng.Uniform(-0.3, 0.3)};
    // Inside the map's bounds, where training starts: a surface on the map's outer boundary
    // faces out of it, and poses beyond it (off the visible-set grid) are never visited.
    const Map& map = index.map();
    const bool inside =
        p.x >= map.lower.x && p.x < map.upper.x && p.y >= map.lower.y && p.y < map.upper.y;
    if (inside && index.Clearance({p.x, p.y}) >= 0.3) poses.push_back(p);
  }
  return poses;
}

void BenchLidar(const Scene& s, const WallIndex& index, const Config& config, const Options& o,
                nlohmann::json& out) {
  const auto poses = RandomPoses(s.map, o.poses);
  const LidarConfig& lc = config.env.lidar;
  const Agreement agreement = CompareWithBox2D(s.map, index, lc, poses);
  out["lidar_max_abs_diff_m"] = agreement.max_abs_diff;
  out["lidar_max_abs_diff_beyond_5deg_m"] = agreement.max_abs_diff_steep;
  out["lidar_max_abs_diff_to_exact_m"] = agreement.max_abs_diff_exact;
  Lidar lidar(index, lc);
  out["lidar_path"] = lidar.path();  // the cast chosen up front (Lidar::path)
  const World world(s.map, config.env.world);
  std::vector<float> ours(lc.num_beams), theirs(lc.num_beams);
  std::vector<double> ours_us, box2d_us;
  float sink = 0;
  const auto wall_poses = WallPoses(index, o.poses);
  std::vector<double> wall_us;
  const size_t n = std::max<size_t>(poses.size() / 4, 1);
  for (int r = 0; r < o.repeats; ++r) {
    ours_us.push_back(FastestPass(
        [&] {
          for (const auto& p : poses) lidar.Scan(p, ours);
          sink += ours[0];
        },
        static_cast<double>(poses.size())));
    if (!wall_poses.empty()) {
      wall_us.push_back(FastestPass(
          [&] {
            for (const auto& p : wall_poses) lidar.Scan(p, ours);
            sink += ours[0];
          },
          static_cast<double>(wall_poses.size())));
    }
    box2d_us.push_back(FastestPass(
        [&] {
          for (size_t k = 0; k < n; ++k) Box2DScan(world, poses[k], lc, theirs);
        },
        static_cast<double>(n)));
  }
  // The same scans from only the items each one hits: what a caster that knew them in advance
  // would cost with our kernels.
  const Visibility visibility = Census(index, lidar, poses);
  const auto& ideal = visibility.hits;
  if (!ideal.empty()) {
    double hit = 0;
    for (const auto& list : ideal) hit += static_cast<double>(list.size());
    // Why a scan's other candidates give no return.
    out["candidates_per_scan"] = visibility.candidates;
    out["candidates_facing_away_per_scan"] = visibility.facing_away;
    out["candidates_between_beams_per_scan"] = visibility.between_beams;
    out["candidates_hidden_per_scan"] = visibility.hidden;
    std::vector<double> ideal_us;
    for (int r = 0; r < o.repeats; ++r) {
      ideal_us.push_back(FastestPass(
          [&] {
            for (size_t k = 0; k < poses.size(); ++k) lidar.ScanOnly(poses[k], ideal[k], ours);
            sink += ours[0];
          },
          static_cast<double>(poses.size())));
    }
    out["hit_items_per_scan"] = hit / static_cast<double>(poses.size());
    out["ideal_lidar_us_per_scan"] = Fastest(ideal_us);
  }
  // What a scan touches, on average: tree nodes tested and surfaces or circles cast.
  double nodes = 0, items = 0;
  for (const auto& p : poses) {
    lidar.Scan(p, ours);
    nodes += lidar.last_work().nodes;
    items += lidar.last_work().items;
  }
  out["nodes_per_scan"] = nodes / static_cast<double>(poses.size());
  out["items_per_scan"] = items / static_cast<double>(poses.size());
  out["lidar_us_per_scan"] = Fastest(ours_us);
  // Along walls, as training scans: the robot follows a wall 0.5-1 m away.
  if (!wall_us.empty()) out["wall_lidar_us_per_scan"] = Fastest(wall_us);
  out["wall_poses"] = static_cast<int>(wall_poses.size());
  out["box2d_raycast_us_per_scan"] = Fastest(box2d_us);
  out["lidar_speedup"] = Fastest(box2d_us) / Fastest(ours_us);
  if (sink == 12345.0f) out["sink"] = sink;  // keeps the timed scans from being optimised away
}

}  // namespace wallfollow::bench
