// wallfollow-map: a map's facts and a preview with metre axes, for picking start and goal poses.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <wallfollow/env.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/robot_profile.hpp>
#include <wallfollow/start_suggest.hpp>
#include <wallfollow/text.hpp>
#include <wallfollow/wall_index.hpp>

#include "cli.hpp"

namespace wf = wallfollow;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kUsage = R"(Usage: wallfollow-map F [--out map.png] [--suggest N]
Loads a map (wallfollow YAML or ROS map_server YAML) and prints its facts: size, walls, the
surfaces the LiDAR casts, free area, start poses and tasks with their clearance from the walls,
and the import time. With --out it draws the map for placing starts: cropped to the known area,
1 m grid lines, walls, free and unknown space apart, the starts and the tasks.

Options:
  --out F         write the preview PNG to F
  --suggest N     print N start poses spread over the map, each --distance from a straight wall
                  on the robot's right and heading along it, as YAML starts: and tasks: (each
                  goal is where the PD wall follower got to in 20 s) to paste into the map;
                  --out draws them
  --distance D    meters from the wall for --suggest [the middle of the robot's Good band: 0.75
                  for triton, 0.3 for turtlebot3_burger]
  --robot NAME    the robot the starts are for: triton (the report's) or turtlebot3_burger
                  (its collision distance, Good band and speeds, for the clearances and
                  --suggest's distance and PD runs) [triton]
  --help, --version
)";

constexpr double kAreaCell = 0.05;       // meters, the free-area sampling step
constexpr double kMaxAreaSamples = 4e6;  // samples: coarser steps on maps wider than 100 m

// Square meters of free space: cells whose centre is in the map's area and outside every solid, on
// a grid of at most
// kMaxAreaSamples cells (bounded in time whatever the map's extent).
double FreeArea(const wf::Map& map, const wf::WallIndex& index) {
  const double w = map.upper.x - map.lower.x, h = map.upper.y - map.lower.y;
  const double step = std::max(kAreaCell, std::sqrt(w * h / kMaxAreaSamples));
  std::int64_t free = 0;
  // The cells whose centre lies inside the bounds.
  const auto cols = static_cast<std::int64_t>(std::ceil(w / step - 0.5));
  const auto rows = static_cast<std::int64_t>(std::ceil(h / step - 0.5));
  for (std::int64_t j = 0; j < rows; ++j) {
    for (std::int64_t i = 0; i < cols; ++i) {
      const double x = map.lower.x + (static_cast<double>(i) + 0.5) * step;
      const double y = map.lower.y + (static_cast<double>(j) + 0.5) * step;
      free += wf::InArea(map, {x, y}) && index.Clearance({x, y}) > 0;
    }
  }
  return static_cast<double>(free) * step * step;
}

void PrintPoses(const wf::Map& map, const wf::EnvConfig& env) {
  const double collision = env.collision_distance;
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

// The unknown cells of a ROS map_server map, for the preview, read again from its YAML's
// top-level keys and its image; empty (no unknown shading) for a wallfollow map or a YAML file
// written in another style.
wf::UnknownCells ReadUnknownCells(const std::string& path, const wf::Map& map) {
  wf::UnknownCells u;
  if (map.import.width == 0) return u;
  std::ifstream in(path);
  std::string line, image;
  wf::RosMapInfo info;
  std::vector<double> origin;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    const size_t colon = line.find(':');
    if (colon == std::string::npos || line.empty() || line[0] == ' ') continue;
    const std::string key = wf::Trim(line.substr(0, colon));
    std::string value = wf::Trim(line.substr(colon + 1));
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'')) {
      value = value.substr(1, value.size() - 2);
    }
    const double number = std::strtod(value.c_str(), nullptr);
    if (key == "image") image = value;
    if (key == "negate") info.negate = number != 0;
    if (key == "occupied_thresh") info.occupied_thresh = number;
    if (key == "free_thresh") info.free_thresh = number;
    if (key == "mode") info.mode = value;
    if (key == "unknown") info.unknown_is_wall = value != "free";
    if (key == "origin") {
      for (const std::string& v : wf::Split(value.substr(1, value.find(']') - 1), ',')) {
        origin.push_back(std::strtod(v.c_str(), nullptr));
      }
    }
  }
  if (image.empty() || origin.size() != 3) return u;
  const auto file = std::filesystem::path(path).parent_path() / image;
  int width = 0, height = 0;
  std::vector<std::uint8_t> gray;
  wf::ReadGrayImage(file.string(), width, height, gray);
  info.unknown_is_wall = true;
  const wf::OccupancyImage as_wall = wf::ClassifyOccupancy(info, width, height, gray);
  info.unknown_is_wall = false;
  const wf::OccupancyImage as_free = wf::ClassifyOccupancy(info, width, height, gray);
  u.width = width;
  u.height = height;
  u.resolution = map.import.resolution;
  u.origin = {origin[0], origin[1], origin[2]};
  u.unknown.resize(as_wall.cells.size());
  for (size_t k = 0; k < u.unknown.size(); ++k) {
    u.unknown[k] = as_wall.cells[k] != 0 && as_free.cells[k] == 0 ? 1 : 0;
  }
  return u;
}

// The provenance line of --suggest's YAML: what found it and where the lines go.
void PrintSuggestHeader(const wf::Map& map, size_t found, int count, double distance,
                        bool distance_given, const std::string& robot) {
  std::string command = "wallfollow-map --suggest " + std::to_string(count);
  if (distance_given) command += " --distance " + wf::FormatRounded(distance);
  if (!robot.empty()) command += " --robot " + robot;
  // A key given twice is refused, so a map with its own lists takes the items, not the keys.
  const std::string where =
      map.starts.empty() && map.tasks.empty()
          ? "paste into " + map.source
          : map.source + " has starts: or tasks: already: add the items to its lists";
  std::printf("# %zu start%s %s m from a wall on the right, heading along it (%s); %s\n", found,
              found == 1 ? "" : "s", wf::FormatRounded(distance).c_str(), command.c_str(),
              where.c_str());
}

// --suggest: YAML lines to paste into the map file. A list left empty is not printed (an empty
// key does not load); a start without a task says why. Returns the starts; `tasks` gets the
// suggested tasks, for the preview.
std::vector<wf::Pose> PrintSuggestions(const wf::WallIndex& index, const wf::EnvConfig& env,
                                       const std::string& robot, int count, double distance,
                                       bool distance_given, std::vector<wf::Task>& tasks_out) {
  const auto found = wf::SuggestStarts(index, env, count, distance);
  std::vector<wf::Pose> poses;
  const auto pose = [](const wf::Pose& p) {
    return "[" + wf::FormatRounded(p.x) + ", " + wf::FormatRounded(p.y) + ", " +
           wf::FormatRounded(p.yaw) + "]";
  };
  if (!found.empty()) {
    PrintSuggestHeader(index.map(), found.size(), count, distance, distance_given, robot);
    std::printf("starts:\n");
  }
  size_t tasks = 0;
  for (size_t k = 0; k < found.size(); ++k) {
    std::printf("  - %-28s # suggestion %zu, %s m from the wall\n", pose(found[k].start).c_str(), k,
                wf::FormatRounded(found[k].clearance).c_str());
    poses.push_back(found[k].start);
    tasks += found[k].has_task ? 1 : 0;
  }
  if (tasks > 0)
    std::printf("tasks:   # goal: where the PD wall follower got to in 20 s from the start\n");
  for (size_t k = 0; k < found.size(); ++k) {
    const auto& s = found[k];
    if (!s.has_task) continue;
    tasks_out.push_back({"suggested_" + std::to_string(k), s.start, s.goal, s.time_limit});
    std::printf("  - {name: suggested_%zu, start: %s, goal: [%s, %s, %s], time_limit: %s}\n", k,
                pose(s.start).c_str(), wf::FormatRounded(s.goal.center.x).c_str(),
                wf::FormatRounded(s.goal.center.y).c_str(),
                wf::FormatRounded(s.goal.radius).c_str(), wf::FormatRounded(s.time_limit).c_str());
  }
  if (!found.empty() && tasks < found.size()) {
    std::printf("# no task from suggestion%s", found.size() - tasks == 1 ? "" : "s");
    for (size_t k = 0, n = 0; k < found.size(); ++k) {
      if (!found[k].has_task) std::printf("%s %zu", n++ == 0 ? "" : ",", k);
    }
    std::printf(
        ": the PD wall follower collided or ended within %s m of the start in 20 s (give a goal "
        "by hand; wallfollow-eval --controller pd --start X,Y,YAW --goal X,Y,R tries it)\n",
        wf::FormatRounded(wf::SuggestMinGoalGap(env)).c_str());
  }
  if (found.size() < static_cast<size_t>(count)) {
    // Narrow rooms and corridors have starts nearer the wall, still in the Good band.
    const double good_from = env.perception.close_below;
    const std::string hint = distance > good_from ? " (a smaller --distance, down to " +
                                                        wf::FormatRounded(good_from) +
                                                        " where Good begins, fits narrower spaces)"
                                                  : "";
    std::fprintf(stderr,
                 "wallfollow-map: found %zu of %d starts: no more straight walls with %s m "
                 "of free space beside them%s\n",
                 found.size(), count, wf::FormatRounded(distance).c_str(), hint.c_str());
  }
  return poses;
}

// The map's facts: size, solids, surfaces, free area, the import and its visible sets.
void PrintFacts(const wf::Map& map, const wf::WallIndex& index, double load_s, double import_s) {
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
}

// The report's robot unless --robot names another: its collision distance, bands and speeds.
// `distance` becomes the middle of its Good band unless given (`distance_text`), then it is
// checked: a start nearer than the collision distance (and a margin) collides at once.
wf::EnvConfig RobotEnv(const std::string& robot, const std::string& distance_text,
                       double& distance) {
  wf::Config config;
  if (!robot.empty()) wf::ApplyRobot(config, robot);
  const double nearest = config.env.collision_distance + 0.05;
  if (distance_text.empty()) {
    distance = wf::TargetWallDistance(config.env.perception);
  } else if (!(distance >= nearest && distance <= 5)) {
    throw wf::InputError("--distance", wf::FormatRounded(nearest) + " to 5 meters" +
                                           (robot.empty() ? "" : " for " + robot) + ", got '" +
                                           distance_text + "'");
  }
  return config.env;
}

int Run(int argc, char** argv) {
  std::string out, robot;
  long long suggest = 0;
  double distance = 0;
  std::string distance_text;
  const std::vector<wf::cli::Flag> flags = {
      {"out", true, [&](const std::string& v) { out = v; }},
      {"suggest", true,
       [&](const std::string& v) { suggest = wf::cli::ParseInteger("--suggest", v, 1, 1000); }},
      {"distance", true,
       [&](const std::string& v) {
         distance = wf::cli::ParseNumbers("--distance", v, 1, "a distance in meters")[0];
         distance_text = v;
       }},
      {"robot", true,
       [&](const std::string& v) {
         wf::FindRobot(v);  // an unknown name is refused here
         robot = v;
       }},
  };
  const auto positional = wf::cli::ParseFlags(argc, argv, "wallfollow-map", kUsage, flags);
  if (!positional) return 0;
  if (positional->empty()) {
    throw wf::InputError("no map file given",
                         "wallfollow-map F [--suggest N] [--out map.png] (see --help)");
  }
  if (positional->size() > 1) {
    throw wf::InputError((*positional)[1], "unexpected argument: one map file (see --help)");
  }
  const std::string path = wf::cli::ResolveMapPath(positional->front());
  const bool distance_given = !distance_text.empty();
  if (distance_given && suggest == 0) throw wf::InputError("--distance", "goes with --suggest N");
  const wf::EnvConfig env = RobotEnv(robot, distance_text, distance);
  // The preview must not replace the map or its image.
  wf::cli::RefuseOverwritingInputs({{"--out", out}}, wf::cli::MapFiles({path}));
  const auto t0 = Clock::now();
  const wf::Map map = wf::LoadMap(path);
  const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const wf::WallIndex index(map);
  const double import_s = std::chrono::duration<double>(Clock::now() - t0).count();
  PrintFacts(map, index, load_s, import_s);
  PrintPoses(map, env);
  std::vector<wf::Task> suggested_tasks;
  const std::vector<wf::Pose> suggested =
      suggest > 0 ? PrintSuggestions(index, env, robot, static_cast<int>(suggest), distance,
                                     distance_given, suggested_tasks)
                  : std::vector<wf::Pose>{};
  if (!out.empty()) {
    const wf::UnknownCells unknown = ReadUnknownCells(path, map);
    try {
      wf::WriteMapFigure(out, map, unknown.width > 0 ? &unknown : nullptr, suggested,
                         suggested_tasks);
    } catch (const wf::OutputError&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      // The renderer could not run (no OSMesa, WALLFOLLOW_OSMESA naming something else): the
      // machine's failure, not the map's, and not an internal error.
      std::fprintf(stderr, "wallfollow-map: %s not drawn (%s)\n", out.c_str(),
                   wf::cli::OneLine(e.what()).c_str());
      return wf::cli::kExitFailure;
    }
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-map", Run, argc, argv); }
