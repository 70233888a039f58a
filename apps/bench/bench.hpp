// The pieces of wallfollow-bench shared by its measurements: options, scenes, timing helpers and
// the measurements themselves (the LiDAR against Box2D, the census of a scan's candidates, and
// training throughput).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>
#include <wallfollow/config.hpp>
#include <wallfollow/lidar.hpp>
#include <wallfollow/map.hpp>
#include <wallfollow/wall_index.hpp>

namespace wallfollow::bench {

using Clock = std::chrono::steady_clock;

inline double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The best of the repeats: the shortest time and the highest rate. On a shared machine noise
// only ever slows a run down, so the best run is the one nearest the code's own speed (a median
// of three moved by half between identical runs here).
inline double Fastest(const std::vector<double>& seconds) {
  return *std::min_element(seconds.begin(), seconds.end());
}
inline double Highest(const std::vector<double>& rates) {
  return *std::max_element(rates.begin(), rates.end());
}

struct Scene {
  std::string name;
  Map map;
  double load_s = 0;  // seconds: reading and importing the map file (0 for generated scenes)
};

struct Options {
  std::string scene = "all", json_path;
  std::vector<std::string> maps;
  int repeats = 5, threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::int64_t steps = 2000000;
  int poses = 2000;
  bool quick = false, import = true, train = false;
  bool repeats_set = false, steps_set = false, poses_set = false;
};

// Full training steps per second of `threads` independent learners, `steps` steps in all.
// With `figures`, each learner also records what the training figures need (visit grid, Q
// snapshots), as wallfollow-train does by default.
double TrainingThroughput(const WallIndex& index, const Config& config, int threads,
                          std::int64_t steps, std::uint64_t seed_base, bool figures = false);

// Largemaze only: the cost of recording the figures, and a training run to convergence.
void BenchTraining(const WallIndex& index, const Config& config, const Options& o,
                   nlohmann::json& out);

// Random poses at least 0.3 m from every solid of `map`, from a fixed seed.
std::vector<Pose> RandomPoses(const Map& map, int n);

// Poses as training visits them, from a fixed seed: 0.5 to 1.0 m from a random point of a
// surface the LiDAR casts (drawn by length), heading along it with the wall on the right (within
// 0.3 rad), at least 0.3 m from every solid and inside the map's bounds.
std::vector<Pose> WallPoses(const WallIndex& index, int n);

// The census of a scan's candidates (the cell's visible set, or on a map without sets every
// item). Per pose, the items (numbered as WallIndex::items()) that give some beam its return,
// found by casting each candidate alone; and why the others give none, on average per scan.
// Empty `hits` when a pose has more than kMaxCandidates candidates (too slow to find).
struct Visibility {
  std::vector<std::vector<std::int32_t>> hits;
  double candidates = 0;
  double facing_away = 0;    // a back face, or a line beyond range_max
  double between_beams = 0;  // the surface's window holds no beam
  double hidden = 0;         // behind nearer returns (or beyond range along every beam)
};

Visibility Census(const WallIndex& index, Lidar& lidar, const std::vector<Pose>& poses);

// Our LiDAR against Box2D's ray cast on the same poses: agreement and time per scan.
void BenchLidar(const Scene& s, const WallIndex& index, const Config& config, const Options& o,
                nlohmann::json& out);

// The seed of the default recipe's timed training run (issue 22 measured its throughput on it).
constexpr int kRecipeSeed = 3;

// Largemaze with --train: training runs of the default recipe (wallfollow-train --seed 3, figures
// recorded) timed as wallfollow-train times them, on one thread and with the validation checks
// overlapped on a second (--threads 2 or more): their checks' time, and their steps per second
// against `env_steps_per_s` (the raw environment's, this run).
void BenchRecipe(const std::string& map_path, double env_steps_per_s, const Options& o,
                 nlohmann::json& out);

}  // namespace wallfollow::bench
