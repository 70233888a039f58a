// wallfollow-bench: measures the step loop, the LiDAR caster against Box2D, and training time.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <wallfollow/config.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/reference_caster.hpp>
#include <wallfollow/trainer.hpp>

#include "cli.hpp"

namespace wf = wallfollow;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kUsage = R"(Usage: wallfollow-bench [options]
Prints one JSON object with, per scene, the median of --repeats runs of: training steps per second
on one thread and on --threads threads, our LiDAR and Box2D's ray cast per scan, their agreement,
and (largemaze) the wall time of a training run to convergence. A readable table goes to stderr.

Options:
  --scene NAME   largemaze, maze1000, scatter1000, rosgrid or all [all]
  --repeats N    repeats per measurement; the median is reported [5]
  --threads N    threads for the all-threads measurement [all cores]
  --steps N      training steps per throughput measurement [2000000]
  --poses N      random poses for the LiDAR measurements [2000]
  --json F       also write the JSON to F
  --help, --version
)";

constexpr double kPi = std::numbers::pi;

double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A 20 m x 20 m perfect maze of 2 m cells whose walls are drawn as 0.5 m pieces, as a map drawn
// segment by segment would be: 1,936 surfaces as drawn, about 100 once the index merges them.
std::string MazeYaml() {
  constexpr int kCells = 10;
  constexpr double kCell = 2.0, kPiece = 0.5;
  wf::Rng rng(2024);
  // Walls: right[x][y] between (x, y) and (x + 1, y); up[x][y] between (x, y) and (x, y + 1).
  std::vector<int> right(kCells * kCells, 1), up(kCells * kCells, 1), seen(kCells * kCells, 0);
  std::vector<int> stack = {0};
  seen[0] = 1;
  while (!stack.empty()) {
    const int c = stack.back(), x = c % kCells, y = c / kCells;
    int options[4], n = 0;
    if (x + 1 < kCells && !seen[c + 1]) options[n++] = 0;
    if (x > 0 && !seen[c - 1]) options[n++] = 1;
    if (y + 1 < kCells && !seen[c + kCells]) options[n++] = 2;
    if (y > 0 && !seen[c - kCells]) options[n++] = 3;
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const int d = options[rng.Below(static_cast<std::uint32_t>(n))];
    const int next = d == 0 ? c + 1 : d == 1 ? c - 1 : d == 2 ? c + kCells : c - kCells;
    if (d == 0) right[c] = 0;
    if (d == 1) right[c - 1] = 0;
    if (d == 2) up[c] = 0;
    if (d == 3) up[c - kCells] = 0;
    seen[next] = 1;
    stack.push_back(next);
  }
  std::string yaml = "name: maze1000\nwalls:\n";
  auto wall = [&](double x0, double y0, double x1, double y1) {
    const int pieces = static_cast<int>(std::lround(std::hypot(x1 - x0, y1 - y0) / kPiece));
    for (int k = 0; k < pieces; ++k) {
      const double a = static_cast<double>(k) / pieces, b = static_cast<double>(k + 1) / pieces;
      yaml += "  - points: [[" + wf::FormatDouble(x0 + a * (x1 - x0)) + ", " +
              wf::FormatDouble(y0 + a * (y1 - y0)) + "], [" + wf::FormatDouble(x0 + b * (x1 - x0)) +
              ", " + wf::FormatDouble(y0 + b * (y1 - y0)) + "]]\n";
    }
  };
  const double size = kCells * kCell;
  wall(0, 0, size, 0);
  wall(size, 0, size, size);
  wall(size, size, 0, size);
  wall(0, size, 0, 0);
  for (int y = 0; y < kCells; ++y) {
    for (int x = 0; x < kCells; ++x) {
      if (x + 1 < kCells && right[y * kCells + x]) {
        wall((x + 1) * kCell, y * kCell, (x + 1) * kCell, (y + 1) * kCell);
      }
      if (y + 1 < kCells && up[y * kCells + x]) {
        wall(x * kCell, (y + 1) * kCell, (x + 1) * kCell, (y + 1) * kCell);
      }
    }
  }
  return yaml;
}

// A 20 m x 20 m room with 260 free-standing 0.8 m walls at random positions and angles, none
// touching another: 1,040 wall surfaces that no merging can reduce.
std::string ScatterYaml() {
  wf::Rng rng(77);
  std::string yaml =
      "name: scatter1000\nwalls:\n  - points: [[0, 0], [20, 0], [20, 20], [0, 20], [0, 0]]\n";
  std::vector<wf::Vec2> centers;
  while (centers.size() < 260) {
    const wf::Vec2 c{rng.Uniform(1.0, 19.0), rng.Uniform(1.0, 19.0)};
    const bool clear = std::none_of(centers.begin(), centers.end(), [&](const wf::Vec2& o) {
      return std::hypot(o.x - c.x, o.y - c.y) < 0.9;
    });
    if (!clear) continue;
    centers.push_back(c);
    yaml += "  - {center: [" + wf::FormatDouble(c.x) + ", " + wf::FormatDouble(c.y) +
            "], length: 0.8, angle: " + wf::FormatDouble(rng.Uniform(0.0, kPi)) + "}\n";
  }
  return yaml;
}

// A 400 x 400 map_server floor plan (0.05 m cells: 20 m x 20 m) with rooms, doorways and pillars,
// written as PGM + YAML into `dir` and loaded through the ROS importer.
wf::Map RosGrid(const std::filesystem::path& dir) {
  constexpr int kSize = 400;
  std::string pgm = "P5\n400 400\n255\n";
  for (int row = 0; row < kSize; ++row) {
    for (int x = 0; x < kSize; ++x) {
      const int y = kSize - 1 - row;
      const bool border = x < 3 || y < 3 || x >= kSize - 3 || y >= kSize - 3;
      const bool wall = (x % 100 < 3 && (y % 100 < 35 || y % 100 > 65)) ||
                        (y % 100 < 3 && (x % 100 < 35 || x % 100 > 65));
      const bool pillar = x % 50 >= 23 && x % 50 < 27 && y % 50 >= 23 && y % 50 < 27;
      const bool unknown = x > 300 && y > 300 && (x + y) % 97 == 0;
      pgm += static_cast<char>(border || wall || pillar ? 0 : unknown ? 205 : 254);
    }
  }
  wf::WriteFileAtomic((dir / "rosgrid.pgm").string(), pgm);
  wf::WriteFileAtomic((dir / "rosgrid.yaml").string(),
                      "image: rosgrid.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  return wf::LoadMap((dir / "rosgrid.yaml").string());
}

struct Scene {
  std::string name;
  wf::Map map;
};

// Stops a training run once its episodes have used up a step budget.
class StepBudget : public wf::TrainHooks {
 public:
  StepBudget(std::int64_t budget, std::atomic<bool>& stop) : budget_(budget), stop_(stop) {}
  void OnEpisode(const wf::EpisodeRecord& r, const wf::QTable&) override {
    used_ += r.steps;
    if (used_ >= budget_) stop_ = true;
  }

 private:
  std::int64_t budget_, used_ = 0;
  std::atomic<bool>& stop_;
};

// Full training steps per second of `threads` independent learners, `steps` steps in all.
// With `figures`, each learner also records what the training figures need (visit grid, Q
// snapshots), as wallfollow-train does by default.
double TrainingThroughput(const wf::WallIndex& index, const wf::Config& config, int threads,
                          std::int64_t steps, std::uint64_t seed_base, bool figures = false) {
  std::vector<std::int64_t> done(threads, 0);
  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      wf::Env env(index, config.env);
      wf::TrainConfig c = config.train;
      const std::int64_t share = std::max<std::int64_t>(steps / threads, 1);
      for (std::uint64_t run = 0; done[t] < share; ++run) {
        c.seed = seed_base + run * threads + t;
        std::atomic<bool> stop{false};
        StepBudget budget(share - done[t], stop);
        std::optional<wf::FigureRecorder> recorder;
        wf::HookList hooks;
        hooks.Add(&budget);
        if (figures) hooks.Add(&recorder.emplace(index.map()));
        wf::TrainOptions options;
        options.hooks = &hooks;
        options.stop = &stop;
        done[t] += wf::Train(env, c, options).total_steps;
      }
    });
  }
  for (auto& th : pool) th.join();
  const double wall = Seconds(t0);
  std::int64_t total = 0;
  for (auto d : done) total += d;
  return static_cast<double>(total) / wall;
}

std::vector<wf::Pose> RandomPoses(const wf::Map& map, int n) {
  wf::Rng rng(99);
  std::vector<wf::Pose> poses;
  while (static_cast<int>(poses.size()) < n) {
    const wf::Pose p{rng.Uniform(map.lower.x, map.upper.x), rng.Uniform(map.lower.y, map.upper.y),
                     rng.Uniform(-kPi, kPi)};
    if (wf::ClearanceBruteForce(map, {p.x, p.y}) >= 0.3) poses.push_back(p);
  }
  return poses;
}

nlohmann::json BenchScene(const Scene& s, const wf::Config& config, int repeats, int threads,
                          std::int64_t steps, int num_poses) {
  const wf::WallIndex index(s.map);
  nlohmann::json out;
  // Surfaces as the map draws them, and as the caster casts them (hidden joints dropped,
  // collinear pieces merged).
  out["map_segments"] = static_cast<int>(s.map.surfaces.size());
  out["segments"] = static_cast<int>(index.edges().size());
  out["circles"] = static_cast<int>(s.map.circles.size());
  out["grid_cells"] = index.cols() * index.rows();

  // LiDAR: ours and Box2D's on the same poses.
  const auto poses = RandomPoses(s.map, num_poses);
  const wf::LidarConfig& lc = config.env.lidar;
  wf::Lidar lidar(index, lc);
  const wf::World world(s.map, config.env.world);
  std::vector<float> ours(lc.num_beams), theirs(lc.num_beams);
  double max_diff = 0;
  for (const auto& p : poses) {
    lidar.Scan(p, ours);
    wf::Box2DScan(world, p, lc, theirs);
    for (int i = 0; i < lc.num_beams; ++i) {
      if (std::isinf(ours[i]) || std::isinf(theirs[i])) continue;
      const double a = p.yaw + lc.angle_min + i * lc.angle_increment;
      // Both casters' hit points must be away from grazing and corners.
      const wf::Vec2 q{p.x + theirs[i] * std::cos(a), p.y + theirs[i] * std::sin(a)};
      const wf::Vec2 o{p.x + ours[i] * std::cos(a), p.y + ours[i] * std::sin(a)};
      if (std::min(wf::IncidenceSine(s.map, q, a), wf::IncidenceSine(s.map, o, a)) <
          std::sin(kPi / 180)) {
        continue;
      }
      max_diff = std::max(max_diff, static_cast<double>(std::abs(ours[i] - theirs[i])));
    }
  }
  std::vector<double> ours_us, box2d_us, one, all;
  float sink = 0;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    int scans = 0;
    do {
      for (const auto& p : poses) lidar.Scan(p, ours);
      sink += ours[0];
      scans += static_cast<int>(poses.size());
    } while (Seconds(t0) < 0.2);
    ours_us.push_back(Seconds(t0) * 1e6 / scans);
    t0 = Clock::now();
    const size_t n = std::max<size_t>(poses.size() / 4, 1);
    for (size_t k = 0; k < n; ++k) wf::Box2DScan(world, poses[k], lc, theirs);
    box2d_us.push_back(Seconds(t0) * 1e6 / static_cast<double>(n));
  }
  for (int r = 0; r < repeats; ++r) {
    one.push_back(TrainingThroughput(index, config, 1, steps, 1000 * r + 1));
    all.push_back(TrainingThroughput(index, config, threads, steps, 1000 * r + 1));
  }
  out["lidar_us_per_scan"] = Median(ours_us);
  out["box2d_raycast_us_per_scan"] = Median(box2d_us);
  out["lidar_speedup"] = Median(box2d_us) / Median(ours_us);
  out["lidar_max_abs_diff_m"] = max_diff;
  out["env_steps_per_s_1thread"] = Median(one);
  out["env_steps_per_s_all_threads"] = Median(all);
  out["threads"] = threads;
  out["thread_speedup"] = Median(all) / Median(one);
  if (sink == 12345.0f) out["sink"] = sink;  // keeps the timed scans from being optimised away

  if (s.name == "largemaze") {
    // Interleaved with and without figure recording, so drift in machine speed hits both.
    std::vector<double> plain, recorded;
    for (int r = 0; r < repeats; ++r) {
      plain.push_back(TrainingThroughput(index, config, 1, steps, 1000 * r + 1, false));
      recorded.push_back(TrainingThroughput(index, config, 1, steps, 1000 * r + 1, true));
    }
    out["env_steps_per_s_1thread_no_figures"] = Median(plain);
    out["env_steps_per_s_1thread_figures"] = Median(recorded);
    out["figures_overhead_pct"] = 100.0 * (1.0 - Median(recorded) / Median(plain));
    std::vector<double> walls;
    int episodes = 0;
    for (int r = 0; r < repeats; ++r) {
      wf::Env env(index, config.env);
      wf::TrainConfig c = config.train;
      c.seed = 1;
      const auto t0 = Clock::now();
      const wf::TrainResult res = wf::Train(env, c);
      walls.push_back(Seconds(t0));
      episodes = res.converged ? res.converged_episode + 1 : -1;
    }
    out["train_wall_s"] = Median(walls);
    out["train_episodes"] = episodes;
  }
  return out;
}

int Run(int argc, char** argv) {
  std::string scene = "all", json_path;
  int repeats = 5, threads = std::max(1u, std::thread::hardware_concurrency());
  std::int64_t steps = 2000000;
  int poses = 2000;
  const option options[] = {{"scene", required_argument, nullptr, 's'},
                            {"repeats", required_argument, nullptr, 'r'},
                            {"threads", required_argument, nullptr, 't'},
                            {"steps", required_argument, nullptr, 'n'},
                            {"poses", required_argument, nullptr, 'p'},
                            {"json", required_argument, nullptr, 'j'},
                            {"help", no_argument, nullptr, 'h'},
                            {"version", no_argument, nullptr, 'V'},
                            {nullptr, 0, nullptr, 0}};
  opterr = 0;
  int opt;
  while ((opt = getopt_long(argc, argv, "", options, nullptr)) != -1) {
    switch (opt) {
      case 's':
        scene = optarg;
        break;
      case 'r':
        repeats = static_cast<int>(wf::cli::ParseInteger("--repeats", optarg, 1, 1000));
        break;
      case 't':
        threads = static_cast<int>(wf::cli::ParseInteger("--threads", optarg, 1, 1024));
        break;
      case 'n':
        steps = wf::cli::ParseInteger("--steps", optarg, 1, INT64_MAX / 2);
        break;
      case 'p':
        poses = static_cast<int>(wf::cli::ParseInteger("--poses", optarg, 1, 1000000));
        break;
      case 'j':
        json_path = optarg;
        break;
      default:
        wf::cli::CommonOption(opt, "wallfollow-bench", kUsage, argv);
        return 0;
    }
  }
  if (optind < argc) throw wf::InputError(argv[optind], "unexpected argument (see --help)");
  const std::vector<std::string> known = {"largemaze", "maze1000", "scatter1000", "rosgrid"};
  if (scene != "all" && std::find(known.begin(), known.end(), scene) == known.end()) {
    throw wf::InputError("--scene",
                         "largemaze, maze1000, scatter1000, rosgrid or all, got '" + scene + "'");
  }

  std::string tmpl = (std::filesystem::temp_directory_path() / "wallfollow-bench-XXXXXX").string();
  const std::filesystem::path dir = mkdtemp(tmpl.data());
  std::vector<Scene> scenes;
  if (scene == "all" || scene == "largemaze") {
    scenes.push_back({"largemaze", wf::LoadMap(wf::cli::ResolveMapPath("maps/largemaze.yaml"))});
  }
  if (scene == "all" || scene == "maze1000")
    scenes.push_back({"maze1000", wf::ParseMap(MazeYaml(), "maze1000")});
  if (scene == "all" || scene == "scatter1000") {
    scenes.push_back({"scatter1000", wf::ParseMap(ScatterYaml(), "scatter1000")});
  }
  if (scene == "all" || scene == "rosgrid") scenes.push_back({"rosgrid", RosGrid(dir)});
  std::filesystem::remove_all(dir);

  const wf::Config config;
  nlohmann::json result;
  result["version"] = WALLFOLLOW_VERSION;
  result["repeats"] = repeats;
  result["steps"] = steps;
  result["hardware_threads"] = std::thread::hardware_concurrency();
  std::fprintf(stderr, "%-10s %8s %12s %12s %9s %9s %8s %10s %9s\n", "scene", "segments",
               "steps/s 1T", "steps/s allT", "lidar_us", "box2d_us", "speedup", "max_diff",
               "train_s");
  for (const Scene& s : scenes) {
    const nlohmann::json r = BenchScene(s, config, repeats, threads, steps, poses);
    result["scenes"][s.name] = r;
    std::fprintf(
        stderr, "%-10s %8d %12.0f %12.0f %9.3f %9.1f %8.1f %10.2e %9s\n", s.name.c_str(),
        r["segments"].get<int>(), r["env_steps_per_s_1thread"].get<double>(),
        r["env_steps_per_s_all_threads"].get<double>(), r["lidar_us_per_scan"].get<double>(),
        r["box2d_raycast_us_per_scan"].get<double>(), r["lidar_speedup"].get<double>(),
        r["lidar_max_abs_diff_m"].get<double>(),
        r.contains("train_wall_s") ? std::to_string(r["train_wall_s"].get<double>()).c_str() : "-");
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  result["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB to MiB
  const std::string text = result.dump(2) + "\n";
  std::fputs(text.c_str(), stdout);
  if (!json_path.empty()) wf::WriteFileAtomic(json_path, text);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-bench", Run, argc, argv); }
