// wallfollow-map: a map's facts and a preview with metre axes, for picking start and goal poses.
#include <chrono>
#include <cmath>
#include <wallfollow/env.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/wall_index.hpp>

#include "cli.hpp"

namespace wf = wallfollow;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kUsage = R"(Usage: wallfollow-map F [--out map.png]
Loads a map (wallfollow YAML or ROS map_server YAML) and prints its facts: size, walls, the
surfaces the LiDAR casts, free area, start poses and tasks with their clearance from the walls,
and the import time. With --out it draws the map with metre axes, the starts and the tasks.

Options:
  --out F      write the preview PNG to F
  --help, --version
)";

constexpr double kAreaCell = 0.05;  // meters, the free-area sampling step

// Square meters of free space: cells whose centre is outside every solid.
double FreeArea(const wf::Map& map, const wf::WallIndex& index) {
  std::int64_t free = 0;
  for (double y = map.lower.y + kAreaCell / 2; y < map.upper.y; y += kAreaCell) {
    for (double x = map.lower.x + kAreaCell / 2; x < map.upper.x; x += kAreaCell) {
      free += index.Clearance({x, y}) > 0 ? 1 : 0;
    }
  }
  return static_cast<double>(free) * kAreaCell * kAreaCell;
}

void PrintPoses(const wf::Map& map) {
  const double collision = wf::EnvConfig{}.collision_distance;
  const auto clearance = [&](const wf::Pose& p) {
    const double c = wf::ClearanceBruteForce(map, {p.x, p.y});
    return wf::FormatDouble(std::round(c * 1000) / 1000) +
           (c < collision ? " m from a wall: too close (collides at once)" : " m from a wall");
  };
  for (size_t k = 0; k < map.starts.size(); ++k) {
    const wf::Pose& s = map.starts[k];
    std::printf("start %zu         (%.3f, %.3f, yaw %.3f), %s\n", k, s.x, s.y, s.yaw,
                clearance(s).c_str());
  }
  for (const wf::Task& t : map.tasks) {
    std::printf("task %-12s start (%.3f, %.3f, yaw %.3f), %s; goal (%.3f, %.3f) r %.2f; %g s\n",
                t.name.c_str(), t.start.x, t.start.y, t.start.yaw, clearance(t.start).c_str(),
                t.goal.center.x, t.goal.center.y, t.goal.radius, t.time_limit);
  }
}

int Run(int argc, char** argv) {
  std::string out;
  const std::vector<wf::cli::Flag> flags = {
      {"out", true, [&](const std::string& v) { out = v; }},
  };
  const auto positional = wf::cli::ParseFlags(argc, argv, "wallfollow-map", kUsage, flags);
  if (!positional) return 0;
  if (positional->size() != 1) throw wf::InputError("wallfollow-map", "one map file (see --help)");
  const std::string path = wf::cli::ResolveMapPath(positional->front());
  const auto t0 = Clock::now();
  const wf::Map map = wf::LoadMap(path);
  const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const wf::WallIndex index(map);
  const double import_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("map %s (%s)\n", map.name.c_str(), map.source.c_str());
  std::printf("size      %.2f m x %.2f m, from (%.2f, %.2f) to (%.2f, %.2f)\n",
              map.upper.x - map.lower.x, map.upper.y - map.lower.y, map.lower.x, map.lower.y,
              map.upper.x, map.upper.y);
  std::printf("solids    %zu boxes, %zu circles\n", map.boxes.size(), map.circles.size());
  std::printf("surfaces  %zu as drawn, %zu cast by the LiDAR\n", map.surfaces.size(),
              index.edges().size());
  std::printf("free area %.1f m^2\n", FreeArea(map, index));
  std::printf("import    %.3f s (load %.3f s, index %.3f s)\n", import_s, load_s,
              import_s - load_s);
  if (!wf::ImportLine(map).empty()) std::printf("          %s\n", wf::ImportLine(map).c_str());
  if (index.has_visible_sets()) {
    std::printf("visible   %d cells of %g m, %.1f items per set on average, built in %.3f s\n",
                index.visible_set_cells(), index.visible_set_cell(), index.MeanVisibleSetSize(),
                index.visible_set_build_s());
  }
  PrintPoses(map);
  if (!out.empty()) {
    wf::WriteMapFigure(out, map);
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-map", Run, argc, argv); }
