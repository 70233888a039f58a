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

// The image a ROS map_server YAML file names, resolved as LoadMap resolves it (beside the YAML
// file unless absolute); "" for a wallfollow map or a file that is not a readable map. It is an
// input an output must not replace (--json onto a map's PGM destroyed the map).
std::string MapImagePath(const std::string& path);

// Parses a wallfollow map from YAML text; `source` names it in errors.
Map ParseMap(const std::string& yaml_text, const std::string& source);

// An occupancy grid in map_server's image orientation: row 0 is the top of the image.
struct OccupancyImage {
  int width = 0;                    // cells
  int height = 0;                   // cells
  std::vector<std::uint8_t> cells;  // row-major, 1 = solid, 0 = free
};

// Solid blobs and free holes smaller than this many cells are removed on import by default:
// SLAM speckle is 1 to 3 cells; furniture and pillars are far bigger (README "Map format").
constexpr int kDefaultDespeckle = 5;

// The parameters of a ROS map_server YAML file.
struct RosMapInfo {
  std::string image;                  // path of the image, relative to the YAML file
  double resolution = 0.05;           // meters per cell
  Pose origin;                        // pose of the lower-left cell's corner
  bool negate = false;                // map_server `negate`
  double occupied_thresh = 0.65;      // probability above which a cell is occupied
  double free_thresh = 0.196;         // probability below which a cell is free
  std::string mode = "trinary";       // trinary, scale or raw
  bool unknown_is_wall = true;        // wallfollow extension `unknown: wall|free`
  int despeckle = kDefaultDespeckle;  // cells; wallfollow extension `despeckle: N` (0: off)
  // Meters, at most one cell; wallfollow extension `simplify: T`. LoadMap and ParseRosMap use one
  // cell unless the file gives it: every surface then lies within one cell of the occupied cells.
  double simplify = 0.0;
};

// How an occupancy grid becomes geometry.
struct ImportOptions {
  int despeckle = kDefaultDespeckle;  // cells: smaller solid blobs and enclosed free holes go
  double simplify = 0.0;  // meters: boundary simplification tolerance (0: exact grid edges)
  // Whether beyond the image counts as a wall: map_server leaves it unknown, so a map whose
  // unknown is a wall gets a one-cell wall around the image when free cells reach its edge
  // (else the robot drives off the map, where nothing is).
  bool wall_beyond_image = false;
};

// Builds a ROS map_server map from its YAML text and its already decoded gray image (row 0 at
// the top), exactly as LoadMap does for files; `source` names it in errors.
Map ParseRosMap(const std::string& yaml_text, const std::string& source, int width, int height,
                const std::vector<std::uint8_t>& gray);

// Decodes a map image as map_server reads it to one 8-bit level per cell, row 0 at the top: PGM
// (P2/P5), PPM (P3/P6) or PNG (gray, RGB, palette, with or without alpha); a colour pixel's level
// is the mean of its R, G and B, as map_server averages them, and alpha is left out. Throws
// InputError if the file is none of these, is damaged, or is not a regular file.
void ReadGrayImage(const std::string& path, int& width, int& height,
                   std::vector<std::uint8_t>& gray);

// Applies map_server's occupancy rule to a gray image.
OccupancyImage ClassifyOccupancy(const RosMapInfo& info, int width, int height,
                                 const std::vector<std::uint8_t>& gray);

// Removes solid blobs (8-connected) of fewer than `min_cells` cells and fills free holes
// (4-connected, not touching the border) of fewer than `min_cells` cells. Counts what it changed.
void Despeckle(OccupancyImage& grid, int min_cells, int* speckle_cells, int* hole_cells);

// The most an occupancy grid may hold for an import to stay within seconds and a few hundred MB
// (a 2048 x 2048 image of random noise, 1 M runs and 0.69 M boxes, took 9.5 s and 620 MB; the
// limit of cells alone let a noisy 16384 x 16384 image run for many minutes into tens of GB). A
// 500 m x 500 m generated building at 5 cm has 1.2 M runs and 0.21 M boxes.
constexpr size_t kMaxGridRuns = 4000000;  // runs of occupied cells along the rows
constexpr size_t kMaxGridBoxes = 400000;  // solid boxes after despeckling

// Turns an occupancy grid into merged solid boxes and traced boundary surfaces (collinear runs
// merged; with options.simplify > 0, staircases within that tolerance become single surfaces).
// With options.wall_beyond_image and free cells on the image's edge, the grid is first framed by
// a ring of solid cells (so the boxes reach one cell beyond the image; the bounds stay the
// image's). Throws
// InputError, named "image", for a grid of more than kMaxGridRuns runs or kMaxGridBoxes boxes.
Map MapFromOccupancy(OccupancyImage grid, double resolution, const Pose& origin,
                     const ImportOptions& options = {});

// One line saying how `map` was imported (size, what despeckling removed, surfaces, time), or
// "" for a map that did not come from an occupancy grid.
std::string ImportLine(const Map& map);

}  // namespace wallfollow
