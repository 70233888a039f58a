// ROS map_server maps: the YAML fields, map_server's occupancy rule, and the import of the image
// beside the YAML file into geometry.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <utility>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>

#include "grid_boundary.hpp"
#include "map_yaml_reader.hpp"
#include "yaml_util.hpp"

namespace wallfollow {
namespace {

RosMapInfo ParseRosInfo(const YAML::Node& root, const MapReader& r) {
  r.CheckKeys(root, "",
              {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode",
               "unknown", "despeckle", "simplify", "starts", "tasks", "name"});
  RosMapInfo info;
  info.image = r.String(root["image"], "image");
  if (Trim(info.image).empty()) r.Fail(root["image"], "image", "the image file's name");
  info.resolution = r.Positive(root["resolution"], "resolution");
  if (info.resolution > 100) r.Fail(root["resolution"], "resolution", "at most 100 m per cell");
  // Below a millimetre per cell the walls are smaller than Box2D resolves (1e-300 was taken).
  if (info.resolution < 1e-3) {
    r.Fail(root["resolution"], "resolution", "at least 0.001 m per cell");
  }
  info.origin = r.PoseOf(root["origin"], "origin");
  if (root["negate"]) info.negate = r.Bool(root["negate"], "negate");
  if (root["occupied_thresh"])
    info.occupied_thresh = r.Number(root["occupied_thresh"], "occupied_thresh");
  if (root["free_thresh"]) info.free_thresh = r.Number(root["free_thresh"], "free_thresh");
  if (info.occupied_thresh <= 0.0 || info.occupied_thresh > 1.0) {
    r.Fail(root["occupied_thresh"], "occupied_thresh", "a probability in (0, 1]");
  }
  if (info.free_thresh < 0.0 || info.free_thresh >= info.occupied_thresh) {
    r.Fail(root["free_thresh"], "free_thresh", "a probability in [0, occupied_thresh)");
  }
  if (root["mode"]) {
    info.mode = r.String(root["mode"], "mode");
    if (info.mode != "trinary" && info.mode != "scale" && info.mode != "raw") {
      r.Fail(root["mode"], "mode", "trinary, scale or raw");
    }
  }
  if (root["unknown"]) {
    const std::string u = r.String(root["unknown"], "unknown");
    if (u != "wall" && u != "free") r.Fail(root["unknown"], "unknown", "wall or free");
    info.unknown_is_wall = u == "wall";
  }
  if (root["despeckle"]) {
    const double d = r.Number(root["despeckle"], "despeckle");
    if (d < 0 || d > 1e6 || d != std::floor(d)) {
      r.Fail(root["despeckle"], "despeckle", "a whole number of cells from 0 (off) to 1000000");
    }
    info.despeckle = static_cast<int>(d);
  }
  // Surfaces within one cell of the occupied cells unless the file says otherwise.
  info.simplify = info.resolution;
  if (root["simplify"]) {
    info.simplify = r.Number(root["simplify"], "simplify");
    if (info.simplify < 0 || info.simplify > info.resolution) {
      r.Fail(root["simplify"], "simplify",
             "a tolerance from 0 to one cell (" + FormatDouble(info.resolution) + " m)");
    }
  }
  return info;
}

}  // namespace

OccupancyImage ClassifyOccupancy(const RosMapInfo& info, int width, int height,
                                 const std::vector<std::uint8_t>& gray) {
  OccupancyImage grid;
  grid.width = width;
  grid.height = height;
  // A cell's class depends on its sample alone, so the rule runs once per sample value.
  std::array<std::uint8_t, 256> solid_of{};
  for (int sample = 0; sample < 256; ++sample) {
    const double v = sample;
    bool solid;
    if (info.mode == "raw") {
      // Raw: the sample is the occupancy in percent; anything above 100 is unknown. map_server
      // negates the sample first in this mode too (image_loader.cpp), so negate: 1 is not ignored.
      const double raw = info.negate ? 255.0 - v : v;
      if (raw > 100.0) {
        solid = info.unknown_is_wall;
      } else {
        solid = raw / 100.0 > info.occupied_thresh ||
                (raw / 100.0 >= info.free_thresh && info.unknown_is_wall);
      }
    } else {
      const double p = info.negate ? v / 255.0 : (255.0 - v) / 255.0;
      if (p > info.occupied_thresh) {
        solid = true;
      } else if (p < info.free_thresh) {
        solid = false;
      } else {
        solid = info.unknown_is_wall;
      }
    }
    solid_of[sample] = solid ? 1 : 0;
  }
  grid.cells.resize(gray.size());
  for (size_t i = 0; i < gray.size(); ++i) grid.cells[i] = solid_of[gray[i]];
  return grid;
}

namespace {

constexpr double kPlausibleResolutionMin = 0.005;  // meters per cell
constexpr double kPlausibleResolutionMax = 0.5;    // meters per cell
constexpr double kPlausibleExtent = 1000.0;        // meters, the longer side of the image

// Why a map's resolution looks like a typing error (5 for 0.05, say), or "".
std::string ResolutionWarning(double resolution, int width, int height) {
  const double extent = std::max(width, height) * resolution;
  if (resolution < kPlausibleResolutionMin || resolution > kPlausibleResolutionMax ||
      extent > kPlausibleExtent) {
    return FormatDouble(resolution) + " m per cell makes the map " + FormatDouble(extent) +
           " m wide; SLAM maps have " + FormatDouble(kPlausibleResolutionMin) + " to " +
           FormatDouble(kPlausibleResolutionMax) + " m per cell (is the resolution right?)";
  }
  return "";
}

// `gray` by value: its levels are let go once classified (a 16384 x 16384 image holds 256 MB).
Map RosMapFromNode(const YAML::Node& root, const MapReader& r, const RosMapInfo& info, int width,
                   int height, std::vector<std::uint8_t> gray, const std::string& path) {
  const double extent = std::max(std::abs(info.origin.x), std::abs(info.origin.y)) +
                        std::max(width, height) * info.resolution;
  if (extent > kMaxCoordinate) {
    r.Fail(root["resolution"], "resolution",
           "a map within +-" + FormatDouble(kMaxCoordinate) + " m of the origin, but it reaches " +
               FormatDouble(extent) + " m");
  }
  const auto t0 = std::chrono::steady_clock::now();
  Map map;
  try {
    OccupancyImage grid = ClassifyOccupancy(info, width, height, gray);
    std::vector<std::uint8_t>().swap(gray);
    map = MapFromOccupancy(std::move(grid), info.resolution, info.origin,
                           {info.despeckle, info.simplify, info.unknown_is_wall});
  } catch (const InputError& e) {
    // What the grid holds is the image's: named by the YAML line that gives it.
    if (e.where() != "image") throw;
    throw InputError(
        path, root["image"].Mark().line + 1,
        "image: " + info.image + ": " + std::string(e.what()).substr(e.where().size() + 2));
  }
  map.import.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  map.source = path;
  map.name =
      root["name"] ? r.Name(root["name"], "name") : std::filesystem::path(path).stem().string();
  map.import.warning = ResolutionWarning(info.resolution, width, height);
  // Starts and tasks may be added to a ROS map YAML as a wallfollow extension.
  // The map is the image: its corners bound it, wherever its walls are, and random spawns keep
  // inside them.
  map.area = {CellCorner(info.origin, info.resolution, 0, 0),
              CellCorner(info.origin, info.resolution, width, 0),
              CellCorner(info.origin, info.resolution, width, height),
              CellCorner(info.origin, info.resolution, 0, height)};
  ParsePoses(root, r, map);
  ComputeBounds(map);
  CheckParsedTasks(root, r, map);
  return map;
}

}  // namespace

Map LoadRosMap(const YAML::Node& root, const MapReader& r, const std::string& path) {
  const RosMapInfo info = ParseRosInfo(root, r);
  const std::string image = RosImagePath(path, info.image);
  int width = 0, height = 0;
  std::vector<std::uint8_t> gray;
  try {
    ReadGrayImage(image, width, height, gray);
  } catch (const InputError& e) {
    // The image's own error names the image; the YAML line says which map asked for it.
    throw InputError(path, root["image"].Mark().line + 1, "image: " + std::string(e.what()));
  }
  return RosMapFromNode(root, r, info, width, height, std::move(gray), path);
}

Map ParseRosMap(const std::string& yaml_text, const std::string& source, int width, int height,
                const std::vector<std::uint8_t>& gray) {
  return GuardYaml(source, "a well-formed map", [&] {
    const MapReader r(source);
    const YAML::Node root = LoadYaml(yaml_text, source);
    if (!root.IsMap() || !root["image"]) throw InputError(source, 1, "a ROS map YAML with image");
    return RosMapFromNode(root, r, ParseRosInfo(root, r), width, height, gray, source);
  });
}

}  // namespace wallfollow
