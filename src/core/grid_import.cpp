// An occupancy grid turned into a map: solid boxes for the physics, boundary surfaces for the
// LiDAR, and the line that says how.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>

#include "grid_boundary.hpp"

namespace wallfollow {
namespace {

constexpr std::uint64_t kSolidWord = 0x0101010101010101ULL;  // eight cells of 1

// The runs of solid cells along the rows, counted eight cells at a time (a run starts at a solid
// cell whose left neighbour is free), up to just past `limit`.
size_t SolidRuns(const OccupancyImage& grid, size_t limit) {
  const int w = grid.width;
  size_t runs = 0;
  for (int j = 0; j < grid.height && runs <= limit; ++j) {
    const std::uint8_t* row = grid.cells.data() + static_cast<std::ptrdiff_t>(j) * w;
    std::uint64_t carry = 0;  // the previous cell, in the lowest byte
    int i = 0;
    for (; i + 8 <= w; i += 8) {
      const std::uint64_t x = CellWord(row + i);
      runs += static_cast<size_t>(std::popcount(x & ~((x << 8) | carry)));
      carry = x >> 56;
    }
    for (; i < w; ++i) {
      runs += row[i] != 0 && (i == 0 || row[i - 1] == 0);
    }
  }
  return runs;
}

std::string Thousands(size_t n) {
  std::string s = std::to_string(n);
  for (int k = static_cast<int>(s.size()) - 3; k > 0; k -= 3) s.insert(static_cast<size_t>(k), ",");
  return s;
}

// Greedy rectangles: horizontal runs, extended upwards while the next row has the same run.
// Runs of a row and the open rectangles are both sorted by their first cell, so one merge walk
// per row pairs them.
void AddOccupiedBoxes(const OccupancyImage& grid, double resolution, const Pose& origin, Map& map) {
  const int w = grid.width, h = grid.height;
  struct Run {
    int i0, i1, j0;  // cells [i0, i1), first row j0
  };
  std::vector<Run> open, next, row;
  auto emit = [&](const Run& r, int j1) {
    const Vec2 a = CellCorner(origin, resolution, r.i0, r.j0);
    const Vec2 b = CellCorner(origin, resolution, r.i1, j1);
    Box box;
    box.center = {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    box.half_length = 0.5 * (r.i1 - r.i0) * resolution;
    box.half_width = 0.5 * (j1 - r.j0) * resolution;
    box.angle = origin.yaw;
    if (map.boxes.size() == kMaxGridBoxes) {
      throw InputError("image", "an occupancy grid of at most " + Thousands(kMaxGridBoxes) +
                                    " solid boxes once despeckled, but it needs more (is it noise, "
                                    "or a scan whose cells were never thresholded?)");
    }
    map.boxes.push_back(box);
  };
  for (int j = 0; j <= h; ++j) {
    row.clear();
    // Row j counts from the bottom; storage rows from the top.
    const std::uint8_t* cells =
        j < h ? grid.cells.data() + static_cast<std::ptrdiff_t>(h - 1 - j) * w : nullptr;
    for (int i = 0; i < w && j < h;) {
      // Eight free (or eight solid) cells at a time: most of a row is long runs.
      if (i + 8 <= w && CellWord(cells + i) == 0) {
        i += 8;
        continue;
      }
      if (cells[i] == 0) {
        ++i;
        continue;
      }
      int k = i;
      while (k + 8 <= w && CellWord(cells + k) == kSolidWord) k += 8;
      while (k < w && cells[k] != 0) ++k;
      row.push_back({i, k, j});
      i = k;
    }
    next.clear();
    size_t o = 0;
    for (const Run& r : row) {
      while (o < open.size() && open[o].i0 < r.i0) emit(open[o++], j);
      if (o < open.size() && open[o].i0 == r.i0 && open[o].i1 == r.i1) {
        next.push_back(open[o++]);
      } else {
        next.push_back(r);
      }
    }
    while (o < open.size()) emit(open[o++], j);
    open.swap(next);
  }
}

// The free cells on the grid's edge.
int FreeEdgeCells(const OccupancyImage& grid) {
  const Cells cells(grid);
  int free = 0;
  for (int i = 0; i < grid.width; ++i) {
    free += !cells.solid(i, 0);
    if (grid.height > 1) free += !cells.solid(i, grid.height - 1);
  }
  for (int j = 1; j + 1 < grid.height; ++j) {
    free += !cells.solid(0, j);
    if (grid.width > 1) free += !cells.solid(grid.width - 1, j);
  }
  return free;
}

// The grid inside a ring of solid cells.
OccupancyImage Framed(const OccupancyImage& grid) {
  OccupancyImage out;
  out.width = grid.width + 2;
  out.height = grid.height + 2;
  out.cells.assign(static_cast<size_t>(out.width) * out.height, 1);
  for (int r = 0; r < grid.height; ++r) {
    std::copy_n(grid.cells.begin() + static_cast<std::ptrdiff_t>(r) * grid.width, grid.width,
                out.cells.begin() + static_cast<std::ptrdiff_t>(r + 1) * out.width + 1);
  }
  return out;
}

}  // namespace

Map MapFromOccupancy(OccupancyImage grid, double resolution, const Pose& origin,
                     const ImportOptions& options) {
  Map map;
  map.import.width = grid.width;
  map.import.height = grid.height;
  map.import.resolution = resolution;
  map.import.despeckle = options.despeckle;
  map.import.simplify = options.simplify;
  // Before despeckling, whose labels cost memory per run: a noisy image of the largest size
  // would need gigabytes there.
  if (const size_t runs = SolidRuns(grid, kMaxGridRuns); runs > kMaxGridRuns) {
    throw InputError("image", "an occupancy grid of at most " + Thousands(kMaxGridRuns) +
                                  " runs of occupied cells along its rows, but it has more (is it "
                                  "noise, or a scan whose cells were never thresholded?)");
  }
  Despeckle(grid, options.despeckle, &map.import.speckle_cells, &map.import.hole_cells);
  Pose corner = origin;
  if (options.wall_beyond_image) map.import.edge_cells = FreeEdgeCells(grid);
  if (map.import.edge_cells > 0) {
    grid = Framed(grid);
    const Vec2 c = CellCorner(origin, resolution, -1, -1);
    corner = {c.x, c.y, origin.yaw};
  }
  AddOccupiedBoxes(grid, resolution, corner, map);
  // Unknown as a wall: nothing beyond the image (or the frame round it) is reachable, so the
  // outer faces of its edge cells are never seen (a map inside a wide unknown border had 4 of
  // them around its whole image, and its visible sets the cells of the whole image to pay for).
  const bool open = !options.wall_beyond_image;
  AddBoundary(grid, resolution, corner, false, open, map);
  AddBoundary(grid, resolution, corner, true, open, map);
  map.import.traced_surfaces = static_cast<int>(map.surfaces.size());
  if (options.simplify > 0.0) {
    map.surfaces = SimplifyBoundary(map.surfaces, resolution, options.simplify);
  }
  return map;
}

std::string ImportLine(const Map& map) {
  const ImportInfo& i = map.import;
  if (i.width == 0) return "";
  char line[512];
  std::snprintf(line, sizeof line,
                "imported %s: %d x %d cells at %g m; despeckle %d removed %d speckle and filled "
                "%d hole cells;%s %zu boxes, %zu surfaces%s; %.3f s",
                map.source.c_str(), i.width, i.height, i.resolution, i.despeckle, i.speckle_cells,
                i.hole_cells,
                i.edge_cells > 0 ? (" walled " + std::to_string(i.edge_cells) +
                                    " free cells off the image's edge;")
                                       .c_str()
                                 : "",
                map.boxes.size(), map.surfaces.size(),
                i.simplify > 0 ? (" (" + std::to_string(i.traced_surfaces) + " before simplify " +
                                  FormatDouble(i.simplify) + " m)")
                                     .c_str()
                               : "",
                i.seconds);
  return i.warning.empty() ? line : std::string(line) + "; warning: " + i.warning;
}

}  // namespace wallfollow
