// wallfollow's own YAML maps (walls, obstacles, starts, tasks), and LoadMap, which tells them from
// ROS map_server maps.
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/task_check.hpp>

#include "map_yaml_reader.hpp"
#include "yaml_util.hpp"

namespace wallfollow {
namespace {

constexpr double kDefaultWallThickness = 0.077;  // meters, the course world's walls
constexpr double kDefaultTimeLimit = 60.0;       // simulated seconds
constexpr double kMaxTimeLimit = 1e6;            // simulated seconds, within the step counter

Box SegmentBox(Vec2 a, Vec2 b, double thickness) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  // Square caps: each piece extends half a thickness past its end points, closing corners.
  return {{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)},
          0.5 * len + 0.5 * thickness,
          0.5 * thickness,
          std::atan2(dy, dx)};
}

void CheckStartFree(const MapReader& r, const Map& map, const YAML::Node& node,
                    const std::string& field, const Pose& p) {
  // Beyond an image the map knows nothing: no walls, so the robot would drive off into nowhere.
  if (!InArea(map, {p.x, p.y})) {
    r.Fail(node, field,
           "a pose inside the map's image, but (" + FormatDouble(p.x) + ", " + FormatDouble(p.y) +
               ") is outside it");
  }
  if (ClearanceBruteForce(map, {p.x, p.y}) <= 0.0) {
    r.Fail(node, field,
           "a pose in free space, but (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
               ") is inside a wall");
  }
}

}  // namespace

void CheckParsedTasks(const YAML::Node& root, const MapReader& r, const Map& map) {
  std::set<std::string> names;
  for (size_t i = 0; i < map.tasks.size(); ++i) {
    const std::string where = r.source() + ":" + std::to_string(root["tasks"][i].Mark().line + 1);
    CheckTask(map, map.tasks[i], where);
    if (!names.insert(map.tasks[i].name).second) {
      throw InputError(where,
                       "each task name once, but '" + map.tasks[i].name + "' is given twice");
    }
  }
}

void ParsePoses(const YAML::Node& root, const MapReader& r, Map& map) {
  if (const YAML::Node starts = root["starts"]) {
    if (!starts.IsSequence()) r.Fail(starts, "starts", "a list of [x, y, yaw]");
    for (size_t i = 0; i < starts.size(); ++i) {
      const std::string field = "starts[" + std::to_string(i) + "]";
      map.starts.push_back(r.PoseOf(starts[i], field));
      CheckStartFree(r, map, starts[i], field, map.starts.back());
    }
  }
  if (const YAML::Node tasks = root["tasks"]) {
    if (!tasks.IsSequence()) r.Fail(tasks, "tasks", "a list of tasks");
    for (size_t i = 0; i < tasks.size(); ++i) {
      const YAML::Node t = tasks[i];
      const std::string field = "tasks[" + std::to_string(i) + "]";
      r.CheckKeys(t, field, {"name", "start", "goal", "time_limit"});
      Task task;
      task.name = t["name"] ? r.String(t["name"], field + ".name") : "task" + std::to_string(i);
      if (!t["start"]) r.Fail(t, field + ".start", "[x, y, yaw] (missing)");
      if (!t["goal"]) r.Fail(t, field + ".goal", "[x, y, r] (missing)");
      task.start = r.PoseOf(t["start"], field + ".start");
      CheckStartFree(r, map, t["start"], field + ".start", task.start);
      task.goal = r.CircleOf(t["goal"], field + ".goal");
      task.time_limit =
          t["time_limit"] ? r.Positive(t["time_limit"], field + ".time_limit") : kDefaultTimeLimit;
      if (task.time_limit > kMaxTimeLimit) {
        r.Fail(t["time_limit"], field + ".time_limit",
               "at most " + FormatDouble(kMaxTimeLimit) + " s (the step counter's range)");
      }
      map.tasks.push_back(task);
    }
  }
}

namespace {

Map ParseMapNode(const YAML::Node& root, const MapReader& r, const std::string& default_name) {
  r.CheckKeys(root, "", {"name", "wall_thickness", "walls", "obstacles", "starts", "tasks"});
  Map map;
  map.source = r.source();
  map.name = root["name"] ? r.Name(root["name"], "name") : default_name;
  const double thickness = root["wall_thickness"]
                               ? r.Length(root["wall_thickness"], "wall_thickness")
                               : kDefaultWallThickness;

  const YAML::Node walls = root["walls"];
  if (!walls || !walls.IsSequence()) r.Fail(root, "walls", "a list of walls");
  for (size_t i = 0; i < walls.size(); ++i) {
    const YAML::Node w = walls[i];
    const std::string field = "walls[" + std::to_string(i) + "]";
    r.CheckKeys(w, field, {"points", "center", "length", "angle", "thickness"});
    const double t = w["thickness"] ? r.Length(w["thickness"], field + ".thickness") : thickness;
    std::vector<Vec2> pts;
    // Both forms in one wall: which one did the user mean?
    if (w["points"] && (w["center"] || w["length"] || w["angle"])) {
      r.Fail(w, field, "either points: [[x, y], ...] or center/length/angle, not both");
    }
    if (w["points"]) {
      const YAML::Node p = w["points"];
      if (!p.IsSequence() || p.size() < 2)
        r.Fail(p, field + ".points", "at least two [x, y] points");
      for (size_t k = 0; k < p.size(); ++k) {
        const auto v = r.Tuple(p[k], field + ".points[" + std::to_string(k) + "]", 2, "[x, y]");
        pts.push_back({v[0], v[1]});
      }
    } else if (w["center"]) {
      const auto c = r.Tuple(w["center"], field + ".center", 2, "[x, y]");
      const double len = r.Length(w["length"], field + ".length");
      // Bounded as a pose's yaw is: cos(1e300) is no orientation anyone typed.
      const double ang = w["angle"] ? r.Angle(w["angle"], field + ".angle") : 0.0;
      const double hx = 0.5 * len * std::cos(ang), hy = 0.5 * len * std::sin(ang);
      pts = {{c[0] - hx, c[1] - hy}, {c[0] + hx, c[1] + hy}};
    } else {
      r.Fail(w, field, "either points: [[x, y], ...] or center/length/angle");
    }
    for (size_t k = 0; k + 1 < pts.size(); ++k) {
      if (std::hypot(pts[k + 1].x - pts[k].x, pts[k + 1].y - pts[k].y) < kMinSolidSize) {
        r.Fail(w, field + (w["points"] ? ".points" : ".length"),
               "consecutive points at least " + FormatDouble(kMinSolidSize) + " m apart");
      }
      map.boxes.push_back(SegmentBox(pts[k], pts[k + 1], t));
    }
  }
  if (const YAML::Node obs = root["obstacles"]) {
    if (!obs.IsSequence()) r.Fail(obs, "obstacles", "a list of [x, y, r]");
    for (size_t i = 0; i < obs.size(); ++i) {
      const std::string field = "obstacles[" + std::to_string(i) + "]";
      map.circles.push_back(r.CircleOf(obs[i], field));
      if (map.circles.back().radius < kMinSolidSize) {
        r.Fail(obs[i], field, "a radius of at least " + FormatDouble(kMinSolidSize) + " m");
      }
    }
  }
  for (const Box& b : map.boxes) AppendBoxSurfaces(b, map.surfaces);

  ParsePoses(root, r, map);
  ComputeBounds(map);
  CheckParsedTasks(root, r, map);
  return map;
}

}  // namespace

Map ParseMap(const std::string& yaml_text, const std::string& source) {
  return GuardYaml(source, "a well-formed map", [&] {
    const MapReader r(source);
    const YAML::Node root = LoadYaml(yaml_text, source);
    if (!root.IsMap())
      throw InputError(source, 1, "a YAML mapping with walls (or a ROS map with image)");
    return ParseMapNode(root, r, std::filesystem::path(source).stem().string());
  });
}

namespace {

Map LoadMapFile(const std::string& path) {
  const std::string text = ReadFile(path);
  // An image given where its map_server YAML belongs.
  const bool pgm = text.size() > 3 && text[0] == 'P' &&
                   std::string("2356").find(text[1]) != std::string::npos &&
                   std::isspace(static_cast<unsigned char>(text[2]));
  const bool png = text.rfind("\x89PNG", 0) == 0;
  if (pgm || png) {
    throw InputError(path, std::string("a map YAML file, but this is a ") +
                               (pgm ? "PGM/PPM" : "PNG") +
                               " image; give the map_server YAML that names it (image:, "
                               "resolution:, origin:)");
  }
  const MapReader r(path);
  const YAML::Node root = LoadYaml(text, path);
  if (!root.IsMap())
    throw InputError(path, 1, "a YAML mapping with walls (or a ROS map with image)");
  if (!root["image"]) return ParseMapNode(root, r, std::filesystem::path(path).stem().string());
  return LoadRosMap(root, r, path);
}

}  // namespace

Map LoadMap(const std::string& path) {
  return GuardYaml(path, "a well-formed map", [&] { return LoadMapFile(path); });
}

std::string MapImagePath(const std::string& path) {
  try {
    const YAML::Node root = LoadYaml(ReadFile(path), path);
    if (!root.IsMap() || !root["image"] || !root["image"].IsScalar()) return "";
    const std::string& image = root["image"].Scalar();
    return image.empty() ? "" : RosImagePath(path, image);
  } catch (...) {  // NOLINT(bugprone-empty-catch): LoadMap says what is wrong with the file
    return "";
  }
}

}  // namespace wallfollow
