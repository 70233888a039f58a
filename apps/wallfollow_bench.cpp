// wallfollow-bench: measures the step loop, the LiDAR caster against Box2D, and training time.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <thread>
#include <vector>
#include <wallfollow/config.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/lidar.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/parallel.hpp>
#include <wallfollow/reference_caster.hpp>
#include <wallfollow/scenes.hpp>
#include <wallfollow/trainer.hpp>

#include "cli.hpp"

namespace wf = wallfollow;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kUsage = R"(Usage: wallfollow-bench [options]
Prints one JSON object with, per scene, the best of --repeats runs of: training steps per second
on one thread and on --threads threads, our LiDAR and Box2D's ray cast per scan, their agreement,
the index's build time and memory, the items a scan hits, why its other candidates do not hit
and the time of a scan of only the hit ones (what ideal visibility would cost), each scene's scan
time and steps per second as ratios to largemaze's, (largemaze) the wall time of a training run
to convergence, and the import time of a generated 4000 x 4000 SLAM-like map. A readable table
goes to stderr.

Options:
  --scene NAME   largemaze, maze1000, scatter1000, rosgrid, slam60 or all [all]
  --map F        also bench this map (wallfollow or ROS map_server YAML); repeatable
  --quick        fewer repeats, steps and poses: the whole bench in about a minute
  --repeats N    repeats per measurement; the best is reported [5; --quick 1]
  --threads N    threads for the all-threads measurement [all cores]
  --steps N      training steps per throughput measurement [2000000; --quick 200000]
  --poses N      random poses for the LiDAR measurements [2000; --quick 300]
  --no-import    skip the 4000 x 4000 import measurement
  --json F       also write the JSON to F
  --help, --version
)";

constexpr double kPi = std::numbers::pi;

double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The best of the repeats: the shortest time and the highest rate. On a shared machine noise
// only ever slows a run down, so the best run is the one nearest the code's own speed (a median
// of three moved by half between identical runs here).
double Fastest(const std::vector<double>& seconds) {
  return *std::min_element(seconds.begin(), seconds.end());
}
double Highest(const std::vector<double>& rates) {
  return *std::max_element(rates.begin(), rates.end());
}

struct Scene {
  std::string name;
  wf::Map map;
};

struct Options {
  std::string scene = "all", json_path;
  std::vector<std::string> maps;
  int repeats = 5, threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::int64_t steps = 2000000;
  int poses = 2000;
  bool quick = false, import = true;
  bool repeats_set = false, steps_set = false, poses_set = false;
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
  wf::OnThreads(threads, [&](int t) {
    wf::Env env(index, config.env);
    wf::TrainConfig c = config.train;
    const std::int64_t share = std::max<std::int64_t>(steps / threads, 1);
    for (std::uint64_t run = 0; done[t] < share; ++run) {
      c.seed =
          seed_base + run * static_cast<std::uint64_t>(threads) + static_cast<std::uint64_t>(t);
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

// Whether a surface from `r` (relative to the sensor) along `e`, world frame, faces the sensor
// within range_max, and whether some beam of a sensor with yaw `yaw` points into its window.
struct Facing {
  bool facing = false, beam = false;
};
Facing FacingAndBeam(const wf::LidarConfig& lc, double yaw, double rx, double ry, double ex,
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

Visibility Census(const wf::WallIndex& index, wf::Lidar& lidar,
                  const std::vector<wf::Pose>& poses) {
  constexpr std::size_t kMaxCandidates = 4096;
  const std::vector<std::int32_t> all = index.AllItems();
  const wf::LidarConfig& lc = lidar.config();
  std::vector<float> full(lc.num_beams), alone(lc.num_beams);
  Visibility v;
  v.hits.resize(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    const wf::Pose& p = poses[k];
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
        const wf::WallIndex::Edge& g = index.edges()[static_cast<std::size_t>(item)];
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

// Our LiDAR against Box2D's ray cast on the same poses: agreement and time per scan.
void BenchLidar(const Scene& s, const wf::WallIndex& index, const wf::Config& config,
                const Options& o, nlohmann::json& out) {
  const auto poses = RandomPoses(s.map, o.poses);
  const wf::LidarConfig& lc = config.env.lidar;
  const wf::Agreement agreement = wf::CompareWithBox2D(s.map, index, lc, poses);
  out["lidar_max_abs_diff_m"] = agreement.max_abs_diff;
  out["lidar_max_abs_diff_beyond_5deg_m"] = agreement.max_abs_diff_steep;
  out["lidar_max_abs_diff_to_exact_m"] = agreement.max_abs_diff_exact;
  wf::Lidar lidar(index, lc);
  const wf::World world(s.map, config.env.world);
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
          for (size_t k = 0; k < n; ++k) wf::Box2DScan(world, poses[k], lc, theirs);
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

// Largemaze only: the cost of recording the figures, and a training run to convergence.
void BenchTraining(const wf::WallIndex& index, const wf::Config& config, const Options& o,
                   nlohmann::json& out) {
  // Interleaved with and without figure recording, so drift in machine speed hits both.
  std::vector<double> plain, recorded, walls;
  for (int r = 0; r < o.repeats; ++r) {
    const std::uint64_t seed = 1000 * static_cast<std::uint64_t>(r) + 1;
    plain.push_back(TrainingThroughput(index, config, 1, o.steps, seed, false));
    recorded.push_back(TrainingThroughput(index, config, 1, o.steps, seed, true));
  }
  out["env_steps_per_s_1thread_no_figures"] = Highest(plain);
  out["env_steps_per_s_1thread_figures"] = Highest(recorded);
  out["figures_overhead_pct"] = 100.0 * (1.0 - Highest(recorded) / Highest(plain));
  int episodes = 0;
  for (int r = 0; r < o.repeats; ++r) {
    wf::Env env(index, config.env);
    wf::TrainConfig c = config.train;
    c.seed = 1;
    const auto t0 = Clock::now();
    const wf::TrainResult res = wf::Train(env, c);
    walls.push_back(Seconds(t0));
    episodes = res.converged ? res.converged_episode + 1 : -1;
  }
  out["train_wall_s"] = Fastest(walls);
  out["train_episodes"] = episodes;
}

nlohmann::json BenchScene(const Scene& s, const wf::Config& config, const Options& o) {
  const auto t0 = Clock::now();
  const wf::WallIndex index(s.map, config.index);
  nlohmann::json out;
  out["index_build_s"] = Seconds(t0);
  out["index_mb"] = static_cast<double>(index.MemoryBytes()) / (1024.0 * 1024.0);
  // Surfaces as the map draws them, and as the caster casts them (hidden joints dropped,
  // collinear pieces merged).
  out["map_segments"] = static_cast<int>(s.map.surfaces.size());
  out["segments"] = static_cast<int>(index.edges().size());
  out["circles"] = static_cast<int>(s.map.circles.size());
  out["tree_nodes"] = static_cast<int>(index.nodes().size());
  out["visible_set_cells"] = index.has_visible_sets() ? index.visible_set_cells() : 0;
  out["visible_set_mean_items"] = index.MeanVisibleSetSize();
  out["visible_set_build_s"] = index.visible_set_build_s();
  BenchLidar(s, index, config, o, out);
  std::vector<double> one, all;
  for (int r = 0; r < o.repeats; ++r) {
    const std::uint64_t seed = 1000 * static_cast<std::uint64_t>(r) + 1;
    one.push_back(TrainingThroughput(index, config, 1, o.steps, seed));
    all.push_back(TrainingThroughput(index, config, o.threads, o.steps, seed));
  }
  out["env_steps_per_s_1thread"] = Highest(one);
  out["env_steps_per_s_all_threads"] = Highest(all);
  out["threads"] = o.threads;
  out["thread_speedup"] = Highest(all) / Highest(one);
  if (s.name == "largemaze") BenchTraining(index, config, o, out);
  return out;
}

std::optional<Options> ParseOptions(int argc, char** argv) {
  Options o;
  using V = const std::string&;
  const std::vector<wf::cli::Flag> flags = {
      {"scene", true, [&](V v) { o.scene = v; }},
      {"map", true, [&](V v) { o.maps.push_back(v); }},
      {"quick", false, [&](V) { o.quick = true; }},
      {"no-import", false, [&](V) { o.import = false; }},
      {"repeats", true,
       [&](V v) {
         o.repeats = static_cast<int>(wf::cli::ParseInteger("--repeats", v, 1, 1000));
         o.repeats_set = true;
       }},
      {"threads", true,
       [&](V v) { o.threads = static_cast<int>(wf::cli::ParseInteger("--threads", v, 1, 1024)); }},
      {"steps", true,
       [&](V v) {
         o.steps = wf::cli::ParseInteger("--steps", v, 1, INT64_MAX / 2);
         o.steps_set = true;
       }},
      {"poses", true,
       [&](V v) {
         o.poses = static_cast<int>(wf::cli::ParseInteger("--poses", v, 1, 1000000));
         o.poses_set = true;
       }},
      {"json", true, [&](V v) { o.json_path = v; }},
  };
  const auto positional = wf::cli::ParseFlags(argc, argv, "wallfollow-bench", kUsage, flags);
  if (!positional) return std::nullopt;
  if (!positional->empty()) {
    throw wf::InputError(positional->front(), "unexpected argument (see --help)");
  }
  if (o.quick) {
    if (!o.repeats_set) o.repeats = 1;
    if (!o.steps_set) o.steps = 200000;
    if (!o.poses_set) o.poses = 300;
  }
  const auto names = wf::BenchSceneNames();
  if (o.scene != "all" && o.scene != "none" &&
      std::find(names.begin(), names.end(), o.scene) == names.end()) {
    throw wf::InputError(
        "--scene",
        "largemaze, maze1000, scatter1000, rosgrid, slam60, all or none, got '" + o.scene + "'");
  }
  return o;
}

// Each scene's scan time and steps per second against largemaze's, from this one run.
void AddRatios(nlohmann::json& result) {
  if (!result.contains("scenes") || !result["scenes"].contains("largemaze")) return;
  const nlohmann::json base = result["scenes"]["largemaze"];
  std::fprintf(stderr, "\n%-24s %12s %12s %9s %9s %7s %7s %12s\n", "vs largemaze", "scan ratio",
               "steps ratio", "build_s", "index_mb", "items", "hit", "ideal ratio");
  for (auto& [name, r] : result["scenes"].items()) {
    const double scan = base["lidar_us_per_scan"].get<double>();
    r["scan_ratio_to_largemaze"] = r["lidar_us_per_scan"].get<double>() / scan;
    r["steps_ratio_to_largemaze"] =
        r["env_steps_per_s_1thread"].get<double>() / base["env_steps_per_s_1thread"].get<double>();
    // The scan from only the items it hits, against largemaze's real scan.
    std::array<char, 32> hit{"-"}, ratio{"-"};
    if (r.contains("ideal_lidar_us_per_scan")) {
      r["ideal_scan_ratio_to_largemaze"] = r["ideal_lidar_us_per_scan"].get<double>() / scan;
      std::snprintf(hit.data(), hit.size(), "%.1f", r["hit_items_per_scan"].get<double>());
      std::snprintf(ratio.data(), ratio.size(), "%.2f",
                    r["ideal_scan_ratio_to_largemaze"].get<double>());
    }
    std::fprintf(stderr, "%-24s %12.2f %12.2f %9.3f %9.1f %7.1f %7s %12s\n", name.c_str(),
                 r["scan_ratio_to_largemaze"].get<double>(),
                 r["steps_ratio_to_largemaze"].get<double>(), r["index_build_s"].get<double>(),
                 r["index_mb"].get<double>(), r["items_per_scan"].get<double>(), hit.data(),
                 ratio.data());
  }
}

// Writes a generated 4000 x 4000 SLAM-like map (200 m x 200 m at 5 cm) as map_server files and
// times LoadMap on it: decoding, classification, despeckling, boxes and boundary tracing.
void BenchImport(nlohmann::json& result) {
  constexpr int kSize = 4000;
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("wallfollow-bench-import-" + std::to_string(getpid())))
                              .string();
  wf::CreateFolder(dir);
  const std::string yaml = wf::WriteSlamBuilding(dir, "big", kSize, 4000);
  const auto t0 = Clock::now();
  const wf::Map map = wf::LoadMap(yaml);
  const double seconds = Seconds(t0);
  std::filesystem::remove_all(dir);
  nlohmann::json& r = result["import_4000x4000"];
  r["seconds"] = seconds;
  r["boxes"] = static_cast<int>(map.boxes.size());
  r["surfaces"] = static_cast<int>(map.surfaces.size());
  r["speckle_cells"] = map.import.speckle_cells;
  r["hole_cells"] = map.import.hole_cells;
  std::fprintf(stderr, "\nimport of a 4000 x 4000 map: %.3f s (%s)\n", seconds,
               wf::ImportLine(map).c_str());
}

void PrintRow(const std::string& name, const nlohmann::json& r) {
  std::fprintf(
      stderr, "%-24s %8d %12.0f %12.0f %9.3f %9.1f %8.1f %10.2e %10.2e %9s\n", name.c_str(),
      r["segments"].get<int>(), r["env_steps_per_s_1thread"].get<double>(),
      r["env_steps_per_s_all_threads"].get<double>(), r["lidar_us_per_scan"].get<double>(),
      r["box2d_raycast_us_per_scan"].get<double>(), r["lidar_speedup"].get<double>(),
      r["lidar_max_abs_diff_m"].get<double>(), r["lidar_max_abs_diff_to_exact_m"].get<double>(),
      r.contains("train_wall_s") ? std::to_string(r["train_wall_s"].get<double>()).c_str() : "-");
}

int Run(int argc, char** argv) {
  const std::optional<Options> parsed = ParseOptions(argc, argv);
  if (!parsed) return 0;
  const Options& o = *parsed;
  std::vector<Scene> scenes;
  for (const std::string& name : wf::BenchSceneNames()) {
    if (o.scene != "all" && o.scene != name) continue;
    scenes.push_back({name, name == "largemaze"
                                ? wf::LoadMap(wf::cli::ResolveMapPath("maps/largemaze.yaml"))
                                : wf::GenerateBenchScene(name)});
  }
  for (const std::string& path : o.maps) {
    scenes.push_back({path, wf::LoadMap(path)});
    const std::string line = wf::ImportLine(scenes.back().map);
    if (!line.empty()) std::fprintf(stderr, "%s\n", line.c_str());
  }
  const wf::Config config;  // the report's recipe: the step loop as the report runs it
  nlohmann::json result;
  result["version"] = WALLFOLLOW_VERSION;
  result["repeats"] = o.repeats;
  result["steps"] = o.steps;
  result["hardware_threads"] = std::thread::hardware_concurrency();
  std::fprintf(stderr, "%-24s %8s %12s %12s %9s %9s %8s %10s %10s %9s\n", "scene", "segments",
               "steps/s 1T", "steps/s allT", "lidar_us", "box2d_us", "speedup", "diff_box2d",
               "diff_exact", "train_s");
  for (const Scene& s : scenes) {
    result["scenes"][s.name] = BenchScene(s, config, o);
    PrintRow(s.name, result["scenes"][s.name]);
  }
  AddRatios(result);
  if (o.import) BenchImport(result);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  result["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB to MiB
  const std::string text = result.dump(2) + "\n";
  std::fputs(text.c_str(), stdout);
  if (!o.json_path.empty()) wf::WriteFileAtomic(o.json_path, text);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-bench", Run, argc, argv); }
