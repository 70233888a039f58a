#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include <wallfollow/map.hpp>

namespace wallfollow {

// Loads a map file. A YAML file with an `image` key is a ROS map_server map; any other YAML file is
// a wallfollow map (walls, obstacles, starts, tasks; see README "Map format").
// Throws InputError naming the file and line on any problem.
Map LoadMap(const std::string& path);

// Parses a wallfollow map from YAML text; `source` names it in errors.
Map ParseMap(const std::string& yaml_text, const std::string& source);

// An occupancy grid in map_server's image orientation: row 0 is the top of the image.
struct OccupancyImage {
  int width = 0;                    // cells
  int height = 0;                   // cells
  std::vector<std::uint8_t> cells;  // row-major, 1 = solid, 0 = free
};

// The parameters of a ROS map_server YAML file.
struct RosMapInfo {
  std::string image;              // path of the image, relative to the YAML file
  double resolution = 0.05;       // meters per cell
  Pose origin;                    // pose of the lower-left cell's corner
  bool negate = false;            // map_server `negate`
  double occupied_thresh = 0.65;  // probability above which a cell is occupied
  double free_thresh = 0.196;     // probability below which a cell is free
  std::string mode = "trinary";   // trinary, scale or raw
  bool unknown_is_wall = true;    // wallfollow extension `unknown: wall|free`
};

// Builds a ROS map_server map from its YAML text and its already decoded gray image (row 0 at
// the top), exactly as LoadMap does for files; `source` names it in errors.
Map ParseRosMap(const std::string& yaml_text, const std::string& source, int width, int height,
                const std::vector<std::uint8_t>& gray);

// Decodes a PGM (P2/P5) or PNG image to 8-bit gray, row 0 at the top.
// Throws InputError if the file is neither or is damaged.
void ReadGrayImage(const std::string& path, int& width, int& height,
                   std::vector<std::uint8_t>& gray);

// Applies map_server's occupancy rule to a gray image.
OccupancyImage ClassifyOccupancy(const RosMapInfo& info, int width, int height,
                                 const std::vector<std::uint8_t>& gray);

// Turns an occupancy grid into merged solid boxes and traced boundary surfaces.
Map MapFromOccupancy(const OccupancyImage& grid, double resolution, const Pose& origin);

}  // namespace wallfollow
