// Occupancy grid cells in world coordinates, and the boundary between solid and free cells traced
// as surfaces. Private to src/core.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>
#include <wallfollow/map.hpp>
#include <wallfollow/map_loader.hpp>

namespace wallfollow {

// The world position of grid corner (i, j) (cells, j from the bottom row) of a map whose lower
// left corner lies at `origin`, `res` meters per cell.
inline Vec2 CellCorner(const Pose& origin, double res, double i, double j) {
  const double c = std::cos(origin.yaw), s = std::sin(origin.yaw);
  const double x = i * res, y = j * res;
  return {origin.x + c * x - s * y, origin.y + s * x + c * y};
}

// Eight consecutive cells of an occupancy image's row as one word (the scans of the import skip
// runs of equal cells eight at a time).
inline std::uint64_t CellWord(const std::uint8_t* cells) {
  std::uint64_t word = 0;
  std::memcpy(&word, cells, sizeof word);
  return word;
}

// Cell (i, j) of an occupancy image, j counted from the bottom row; outside is free.
class Cells {
 public:
  explicit Cells(const OccupancyImage& g) : g_(g) {}
  bool solid(int i, int j) const {
    if (i < 0 || j < 0 || i >= g_.width || j >= g_.height) return false;
    return g_.cells[static_cast<size_t>(g_.height - 1 - j) * g_.width + i] != 0;
  }

 private:
  const OccupancyImage& g_;
};

// Boundary surfaces, merged along each grid line; free space on the left of a -> b. `flip`
// traces the vertical grid lines (i and j swapped). Beyond the grid is free, so its solid cells
// on the grid's edge face out: with `open` they get surfaces there too; without, beyond the grid
// is out of reach (a wall, as map_server's unknown beyond an image whose unknown is a wall) and
// the grid's outermost lines hold no surface.
void AddBoundary(const OccupancyImage& grid, double resolution, const Pose& origin, bool flip,
                 bool open, Map& map);

// Joins boundary surfaces end to start into closed loops and simplifies each: the loop's points
// are the midpoints of its cell-sized edges and its corners, all on the cell edges, which are
// straight between each two of them. A chord between two of its points fits when every point
// between them lies within `tolerance` of it (as a segment); each loop becomes a path of fitting
// chords from its first point round to it again, the fewest that a shortest-path search over the
// fitting chords finds (between the greedy path's long chords, within a budget of points looked
// at; else the greedy path, each chord to the farthest end that fits). Every point of the cell
// edges between a chord's ends is then within `tolerance` of the chord (the distance to a segment
// is convex, so the straight pieces between the points are no farther than their ends), and every
// point of the chord within `tolerance` of those cell edges (they run from one end of the chord to
// the other, so each perpendicular of the chord meets them within the tolerance): the result lies
// within `tolerance` meters of the cell edges, both ways.
std::vector<Surface> SimplifyBoundary(const std::vector<Surface>& in, double resolution,
                                      double tolerance);

}  // namespace wallfollow
