// Grid-to-boundary tracing: the surfaces between solid and free cells, and their simplification.
#include "grid_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace wallfollow {

namespace {

// The grid with i and j swapped: its horizontal lines are the vertical lines of `grid`.
OccupancyImage Transposed(const OccupancyImage& grid) {
  OccupancyImage t;
  t.width = grid.height;
  t.height = grid.width;
  t.cells.resize(grid.cells.size());
  // Cell (i, j) of t is cell (j, i) of grid; storage rows count from the top.
  for (int j = 0; j < t.height; ++j) {
    std::uint8_t* out = t.cells.data() + static_cast<std::ptrdiff_t>(t.height - 1 - j) * t.width;
    const std::uint8_t* in = grid.cells.data() + j;
    for (int i = 0; i < t.width; ++i) {
      out[i] = in[static_cast<std::ptrdiff_t>(grid.height - 1 - i) * grid.width];
    }
  }
  return t;
}

// The surfaces along the horizontal lines of `grid` (its transpose's vertical lines with `flip`),
// line by line from the bottom and along each from the left.
void AddLineBoundaries(const OccupancyImage& grid, double resolution, const Pose& origin, bool flip,
                       Map& map) {
  const int lines = grid.height, length = grid.width;
  const auto add = [&](int u0, int u1, int v) {
    const auto corner = [&](int u) {
      return flip ? CellCorner(origin, resolution, v, u) : CellCorner(origin, resolution, u, v);
    };
    map.surfaces.push_back({corner(u0), corner(u1)});
  };
  // Row j from the bottom, or free cells beyond the grid.
  const std::vector<std::uint8_t> free(static_cast<size_t>(length), 0);
  const auto row = [&](int j) {
    return j < 0 || j >= lines
               ? free.data()
               : grid.cells.data() + static_cast<std::ptrdiff_t>(lines - 1 - j) * length;
  };
  for (int v = 0; v <= lines; ++v) {
    // `below` is the row on the line's lower side.
    const std::uint8_t *below = row(v - 1), *above = row(v);
    for (int u = 0; u < length;) {
      // Eight equal cells on both sides hold no boundary: most of a grid.
      if (u + 8 <= length && CellWord(below + u) == CellWord(above + u)) {
        u += 8;
        continue;
      }
      const bool before = below[u] != 0, after = above[u] != 0;
      if (before == after) {
        ++u;
        continue;
      }
      int k = u;
      while (k < length && (below[k] != 0) == before && (above[k] != 0) == after) ++k;
      // Horizontal lines run +x when the solid is below; vertical ones run +y when it is right.
      if (before != flip) {
        add(u, k, v);
      } else {
        add(k, u, v);
      }
      u = k;
    }
  }
}

}  // namespace

void AddBoundary(const OccupancyImage& grid, double resolution, const Pose& origin, bool flip,
                 Map& map) {
  if (flip) {
    AddLineBoundaries(Transposed(grid), resolution, origin, true, map);
  } else {
    AddLineBoundaries(grid, resolution, origin, false, map);
  }
}

namespace {

using StartIndex = std::map<std::pair<long long, long long>, std::vector<int>>;

// A point of a traced loop: a cell-sized piece's midpoint or a corner.
struct LoopPoint {
  Vec2 p;       // meters
  bool corner;  // the end of a surface (a vertex of the cell edges)
};

std::pair<long long, long long> PointKey(Vec2 p) {
  return {std::llround(p.x * 1e6), std::llround(p.y * 1e6)};
}

// The closed loop of surfaces through `first` (following unused surfaces that start where the
// last one ends), as the midpoints of its cell-sized pieces and its corners (the ends of its
// surfaces): points on the cell edges, between each two of which the cell edges are straight.
void TraceLoop(const std::vector<Surface>& in, const StartIndex& starts, int first,
               double resolution, std::vector<std::uint8_t>& used, std::vector<LoopPoint>& line) {
  line.clear();
  for (int e = first; e >= 0;) {
    used[e] = 1;
    const Surface& s = in[e];
    const int pieces = std::max(
        1, static_cast<int>(std::lround(std::hypot(s.b.x - s.a.x, s.b.y - s.a.y) / resolution)));
    for (int k = 0; k < pieces; ++k) {
      const double t = (k + 0.5) / pieces;
      line.push_back({{s.a.x + t * (s.b.x - s.a.x), s.a.y + t * (s.b.y - s.a.y)}, false});
    }
    line.push_back({s.b, true});
    int next = -1;
    const auto it = starts.find(PointKey(s.b));
    if (it != starts.end()) {
      for (int c : it->second) {
        if (!used[c]) {
          next = c;
          break;
        }
      }
    }
    e = next;
  }
}

}  // namespace

std::vector<Surface> SimplifyBoundary(const std::vector<Surface>& in, double resolution,
                                      double tolerance) {
  if (tolerance <= 0) return in;
  StartIndex starts;
  for (size_t n = 0; n < in.size(); ++n) starts[PointKey(in[n].a)].push_back(static_cast<int>(n));
  std::vector<std::uint8_t> used(in.size(), 0);
  std::vector<Surface> out;
  std::vector<LoopPoint> line;
  std::vector<std::pair<size_t, size_t>> todo;
  std::vector<std::uint8_t> keep;
  const auto simplify = [&]() {
    keep.assign(line.size(), 0);
    keep.front() = keep.back() = 1;
    todo.assign(1, {0, line.size() - 1});
    while (!todo.empty()) {
      const auto [i, j] = todo.back();
      todo.pop_back();
      const Vec2 a = line[i].p, b = line[j].p;
      const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
      // The farthest point, and the farthest midpoint: a chord is split at a midpoint when there
      // is one (a staircase's midpoints lie on a line, its corners alternate about it).
      double far = -1, far_mid = -1;
      size_t at = i, at_mid = i;
      for (size_t k = i + 1; k < j; ++k) {
        // Distance to the chord as a segment, so that the edges stay within reach of its ends.
        const double px = line[k].p.x - a.x, py = line[k].p.y - a.y;
        const double u = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
        const double d = std::hypot(px - u * dx, py - u * dy);
        if (d > far) far = d, at = k;
        if (!line[k].corner && d > far_mid) far_mid = d, at_mid = k;
      }
      if (far > tolerance) {
        if (far_mid >= 0) at = at_mid;
        keep[at] = 1;
        todo.push_back({i, at});
        todo.push_back({at, j});
      }
    }
    size_t last = 0;
    for (size_t k = 1; k < line.size(); ++k) {
      if (keep[k]) {
        out.push_back({line[last].p, line[k].p});
        last = k;
      }
    }
  };
  for (size_t n = 0; n < in.size(); ++n) {
    if (used[n]) continue;
    TraceLoop(in, starts, static_cast<int>(n), resolution, used, line);
    // Closed: simplified as two halves, so that the far side survives.
    line.push_back(line.front());
    if (line.size() < 4) {
      for (size_t k = 0; k + 1 < line.size(); ++k) out.push_back({line[k].p, line[k + 1].p});
      continue;
    }
    const std::vector<LoopPoint> loop = line;
    // The halves meet at a midpoint (a corner is followed by one).
    const size_t half =
        std::min(loop.size() / 2 + (loop[loop.size() / 2].corner ? 1 : 0), loop.size() - 2);
    line.assign(loop.begin(), loop.begin() + static_cast<std::ptrdiff_t>(half) + 1);
    simplify();
    line.assign(loop.begin() + static_cast<std::ptrdiff_t>(half), loop.end());
    simplify();
  }
  return out;
}

}  // namespace wallfollow
