#pragma once

#include <array>
#include <string>
#include <vector>

namespace wallfollow {

// A point or vector in the world frame, meters.
struct Vec2 {
  double x = 0.0;  // meters
  double y = 0.0;  // meters
};

// A planar pose in the world frame.
struct Pose {
  double x = 0.0;    // meters
  double y = 0.0;    // meters
  double yaw = 0.0;  // radians, counter-clockwise from +x
};

// A solid oriented rectangle: one straight wall piece, or one merged run of occupied grid cells.
struct Box {
  Vec2 center;             // meters
  double half_length = 0;  // meters, along `angle`
  double half_width = 0;   // meters, across `angle`
  double angle = 0;        // radians, direction of the long axis
};

// A solid round obstacle.
struct Circle {
  Vec2 center;        // meters
  double radius = 0;  // meters
};

// A one-sided wall surface for the LiDAR: free space lies on the left of a -> b.
struct Surface {
  Vec2 a;  // meters
  Vec2 b;  // meters
};

// An evaluation course: start pose, goal circle and time limit.
struct Task {
  std::string name;
  Pose start;
  Circle goal;
  double time_limit = 60.0;  // simulated seconds
};

// How a map was imported from an occupancy grid; all zero for a wallfollow YAML map.
struct ImportInfo {
  int width = 0;            // cells
  int height = 0;           // cells
  double resolution = 0;    // meters per cell
  int despeckle = 0;        // cells: the blob size below which blobs and holes were removed
  int speckle_cells = 0;    // solid cells removed as speckle (small solid blobs)
  int hole_cells = 0;       // free cells filled (small enclosed holes)
  int edge_cells = 0;       // free cells on the image's edge, walled off beyond it
  double simplify = 0;      // meters, boundary simplification tolerance (0: exact)
  int traced_surfaces = 0;  // boundary surfaces before simplification
  double seconds = 0;       // wall time of decoding and importing
  std::string warning;      // why the map looks wrong (an implausible resolution), or empty
};

// The immutable model of a world, whatever file format it came from. Built once by a loader and
// passed by const reference to everything downstream.
struct Map {
  std::string name;               // for reports
  std::string source;             // the file it was loaded from
  std::vector<Box> boxes;         // solid walls
  std::vector<Circle> circles;    // solid round obstacles
  std::vector<Surface> surfaces;  // the boundary of the solids, facing free space
  std::vector<Pose> starts;       // training spawn poses
  std::vector<Task> tasks;        // evaluation courses
  // The known area of an imported grid map: its image's corners, counter-clockwise, turned by the
  // origin's yaw; empty for a wallfollow map, whose area is its bounds. Random spawns keep inside
  // it (a yawed image's bounding box is up to twice its area, all of the rest outside the map).
  std::vector<Vec2> area;  // meters
  Vec2 lower;              // meters, bounding box of everything above
  Vec2 upper;              // meters
  ImportInfo import;       // set by the occupancy-grid importer
};

// The corners of `box`, counter-clockwise, starting at (-length, -width) in its own frame.
std::array<Vec2, 4> BoxCorners(const Box& box);

// Appends the four outward-facing sides of `box` to `out`.
void AppendBoxSurfaces(const Box& box, std::vector<Surface>& out);

// Recomputes `map.lower` / `map.upper` from its solids, starts, tasks and area.
void ComputeBounds(Map& map);

// Whether `p` lies in the map's area (always, for a map without one).
bool InArea(const Map& map, Vec2 p);

// `map` with every length multiplied by `scale` (> 0) about the world origin: solids, surfaces,
// starts, tasks (start, goal centre and radius; time limits unchanged) and bounds. A robot whose
// lengths and speeds are scaled alike sees the same course.
Map ScaledMap(const Map& map, double scale);

// Signed distance from `p` to the solid `box`, meters (negative inside).
double DistanceToBox(const Box& box, Vec2 p);

// Signed distance from `p` to the nearest solid of `map` by brute force, meters. Used at load and
// reset time; the step loop uses WallIndex.
double ClearanceBruteForce(const Map& map, Vec2 p);

}  // namespace wallfollow
