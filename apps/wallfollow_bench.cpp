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

#include "bench/bench.hpp"
#include "cli.hpp"

namespace wf = wallfollow;
using wf::bench::Clock;
using wf::bench::Options;
using wf::bench::Scene;
using wf::bench::Seconds;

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
  --train        (largemaze) also time the default recipe's training (wallfollow-train --seed 3)
                 on one thread and with its validation overlapped on a second, and its steps
                 per second against the raw environment's
  --json F       also write the JSON to F
  --help, --version
)";

nlohmann::json BenchScene(const Scene& s, const wf::Config& config, const Options& o) {
  const auto t0 = Clock::now();
  const wf::WallIndex index(s.map, config.index);
  nlohmann::json out;
  out["index_build_s"] = Seconds(t0);
  // Start-up: reading and importing the file, then the index (its tree, grids and sets).
  out["load_s"] = s.load_s;
  out["startup_s"] = s.load_s + out["index_build_s"].get<double>();
  out["index_mb"] = static_cast<double>(index.MemoryBytes()) / (1024.0 * 1024.0);
  // Surfaces as the map draws them, and as the caster casts them (hidden joints dropped,
  // collinear pieces merged).
  out["map_segments"] = static_cast<int>(s.map.surfaces.size());
  if (s.map.import.width > 0) {
    out["grid_width"] = s.map.import.width;
    out["grid_height"] = s.map.import.height;
    out["grid_resolution"] = s.map.import.resolution;
    out["traced_segments"] = s.map.import.traced_surfaces;
  }
  out["segments"] = static_cast<int>(index.edges().size());
  out["circles"] = static_cast<int>(s.map.circles.size());
  out["tree_nodes"] = static_cast<int>(index.nodes().size());
  out["visible_set_cells"] = index.has_visible_sets() ? index.visible_set_cells() : 0;
  out["visible_set_cell_m"] = index.has_visible_sets() ? index.visible_set_cell() : 0.0;
  out["visible_set_mean_items"] = index.MeanVisibleSetSize();
  out["visible_set_build_s"] = index.visible_set_build_s();
  wf::bench::BenchLidar(s, index, config, o, out);
  std::vector<double> one, all;
  for (int r = 0; r < o.repeats; ++r) {
    const std::uint64_t seed = 1000 * static_cast<std::uint64_t>(r) + 1;
    one.push_back(wf::bench::TrainingThroughput(index, config, 1, o.steps, seed));
    all.push_back(wf::bench::TrainingThroughput(index, config, o.threads, o.steps, seed));
  }
  out["env_steps_per_s_1thread"] = wf::bench::Highest(one);
  out["env_steps_per_s_all_threads"] = wf::bench::Highest(all);
  out["threads"] = o.threads;
  out["thread_speedup"] = wf::bench::Highest(all) / wf::bench::Highest(one);
  if (s.name == "largemaze") {
    wf::bench::BenchTraining(index, config, o, out);
    if (o.train) {
      // The raw environment's best figure of this run, with or without figures' hooks.
      const double env = std::max(out["env_steps_per_s_1thread"].get<double>(),
                                  out["env_steps_per_s_1thread_no_figures"].get<double>());
      wf::bench::BenchRecipe(wf::cli::ResolveMapPath("maps/largemaze.yaml"), env, o, out);
    }
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  // The process's peak so far: this scene and every one before it.
  out["peak_rss_mb_so_far"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  return out;
}

std::optional<Options> ParseOptions(int argc, char** argv) {
  Options o;
  using V = const std::string&;
  const std::vector<wf::cli::Flag> flags = {
      {"scene", true, [&](V v) { o.scene = v; }},
      {"map", true, [&](V v) { o.maps.push_back(v); }, true},
      {"quick", false, [&](V) { o.quick = true; }},
      {"no-import", false, [&](V) { o.import = false; }},
      {"train", false, [&](V) { o.train = true; }},
      {"repeats", true,
       [&](V v) {
         o.repeats = static_cast<int>(wf::cli::ParseInteger("--repeats", v, 1, 1000));
         o.repeats_set = true;
       }},
      {"threads", true,
       [&](V v) { o.threads = static_cast<int>(wf::cli::ParseInteger("--threads", v, 1, 1024)); }},
      {"steps", true,
       [&](V v) {
         o.steps = wf::cli::ParseInteger("--steps", v, 1, 1000000000);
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
  // The recipe is timed on largemaze only: --train with another scene timed nothing, exit 0.
  if (o.train && o.scene != "all" && o.scene != "largemaze") {
    throw wf::InputError("--train",
                         "goes with --scene largemaze or all (the recipe trains on "
                         "largemaze), got --scene " +
                             o.scene);
  }
  return o;
}

// Each scene's scan time and steps per second against largemaze's, from this one run.
void AddRatios(nlohmann::json& result) {
  if (!result.contains("scenes") || !result["scenes"].contains("largemaze")) return;
  const nlohmann::json base = result["scenes"]["largemaze"];
  std::fprintf(stderr, "\n%-24s %-18s %12s %12s %12s %9s %9s %7s %7s %12s\n", "vs largemaze",
               "lidar", "scan ratio", "wall ratio", "steps ratio", "start_s", "index_mb", "items",
               "hit", "ideal ratio");
  for (auto& [name, r] : result["scenes"].items()) {
    const double scan = base["lidar_us_per_scan"].get<double>();
    r["scan_ratio_to_largemaze"] = r["lidar_us_per_scan"].get<double>() / scan;
    // Scans along walls (as training casts them) against largemaze's scans along walls.
    const bool walls =
        r.contains("wall_lidar_us_per_scan") && base.contains("wall_lidar_us_per_scan");
    if (walls) {
      r["wall_scan_ratio_to_largemaze"] =
          r["wall_lidar_us_per_scan"].get<double>() / base["wall_lidar_us_per_scan"].get<double>();
    }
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
    // The LiDAR's cast, chosen up front, with the visible-set cell when it has sets.
    std::string lidar = r.value("lidar_path", std::string("-"));
    if (r.value("visible_set_cell_m", 0.0) > 0) {
      std::array<char, 32> cell{};
      std::snprintf(cell.data(), cell.size(), " %.3f m", r["visible_set_cell_m"].get<double>());
      lidar += cell.data();
    }
    std::fprintf(stderr, "%-24s %-18s %12.2f %12.2f %12.2f %9.3f %9.1f %7.1f %7s %12s\n",
                 name.c_str(), lidar.c_str(), r["scan_ratio_to_largemaze"].get<double>(),
                 walls ? r["wall_scan_ratio_to_largemaze"].get<double>() : 0.0,
                 r["steps_ratio_to_largemaze"].get<double>(), r["startup_s"].get<double>(),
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
  // Before the scenes are generated (seconds) and benched (minutes).
  // Never onto a --map or its image.
  wf::cli::RefuseOverwritingInputs({{"--json", o.json_path}}, wf::cli::MapFiles(o.maps));
  std::vector<Scene> scenes;
  for (const std::string& name : wf::BenchSceneNames()) {
    if (o.scene != "all" && o.scene != name) continue;
    scenes.push_back({name, name == "largemaze"
                                ? wf::LoadMap(wf::cli::ResolveMapPath("maps/largemaze.yaml"))
                                : wf::GenerateBenchScene(name)});
  }
  for (const std::string& path : o.maps) {
    const auto t0 = Clock::now();
    wf::Map map = wf::LoadMap(path);
    scenes.push_back({path, std::move(map), Seconds(t0)});
    (void)wf::bench::RandomPoses(scenes.back().map, 1);  // no room for the poses: before any bench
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
  const std::string text =
      result.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  std::fputs(text.c_str(), stdout);
  if (!o.json_path.empty()) wf::WriteFileAtomic(o.json_path, text);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-bench", Run, argc, argv); }