// wallfollow-bench: our LiDAR against Box2D's ray cast, per scan, and what a scan touches.
#include <cmath>
#include <limits>
#include <numbers>
#include <wallfollow/reference_caster.hpp>
#include <wallfollow/world.hpp>

#include "bench.hpp"

namespace wallfollow::bench {
namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

std::vector<Pose> RandomPoses(const Map& map, int n) {
  Rng rng(99);
  std::vector<Pose> poses;
  while (static_cast<int>(poses.size()) < n) {
    const Pose p{rng.Uniform(map.lower.x, map.upper.x), rng.Uniform(map.lower.y, map.upper.y),
                 rng.Uniform(-kPi, kPi)};
    if (ClearanceBruteForce(map, {p.x, p.y}) >= 0.3) poses.push_back(p);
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
  const World world(s.map, config.env.world);
  std::vector<float> ours(lc.num_beams), theirs(lc.num_beams);
  std::vector<double> ours_us, box2d_us;
  float sink = 0;
  // Each repeat keeps its fastest pass over the poses: a pass takes milliseconds, so a burst of
  // load on a shared machine spoils the passes it overlaps, not the whole repeat.
  const auto fastest_pass = [](const auto& pass, double per_pass) {
    double best = std::numeric_limits<double>::infinity();
    const auto t0 = Clock::now();
    do {
      const auto t1 = Clock::now();
      pass();
      best = std::min(best, Seconds(t1) * 1e6 / per_pass);
    } while (Seconds(t0) < 0.2);
    return best;
  };
  const size_t n = std::max<size_t>(poses.size() / 4, 1);
  for (int r = 0; r < o.repeats; ++r) {
    ours_us.push_back(fastest_pass(
        [&] {
          for (const auto& p : poses) lidar.Scan(p, ours);
          sink += ours[0];
        },
        static_cast<double>(poses.size())));
    box2d_us.push_back(fastest_pass(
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
      ideal_us.push_back(fastest_pass(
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
  out["box2d_raycast_us_per_scan"] = Fastest(box2d_us);
  out["lidar_speedup"] = Fastest(box2d_us) / Fastest(ours_us);
  if (sink == 12345.0f) out["sink"] = sink;  // keeps the timed scans from being optimised away
}

}  // namespace wallfollow::bench
