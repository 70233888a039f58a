// Grid-to-boundary tracing: the surfaces between solid and free cells, and their simplification.
#include "grid_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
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
// line by line from the bottom and along each from the left; without the grid's first and last
// lines unless `open` (see AddBoundary).
void AddLineBoundaries(const OccupancyImage& grid, double resolution, const Pose& origin, bool flip,
                       bool open, Map& map) {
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
  for (int v = open ? 0 : 1; v <= (open ? lines : lines - 1); ++v) {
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
                 bool open, Map& map) {
  if (flip) {
    AddLineBoundaries(Transposed(grid), resolution, origin, true, open, map);
  } else {
    AddLineBoundaries(grid, resolution, origin, false, open, map);
  }
}

namespace {

// Points ForChords may look at per point of a loop in the shortest-path search (see
// SimplifyBoundary).
constexpr size_t kChordSearchPerPoint = 64;
// Points a greedy chord spans from which it is kept as it is (a straight wall).
constexpr size_t kLongChord = 64;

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

// Whether every point of line (i, j) lies within `tolerance` of the segment from point i to j.
bool ChordFits(const std::vector<LoopPoint>& line, size_t i, size_t j, double tolerance) {
  const Vec2 a = line[i].p, b = line[j].p;
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double t2 = tolerance * tolerance * (1 + 1e-9);  // as hypot(., .) <= tolerance
  for (size_t k = i + 1; k < j; ++k) {
    const double px = line[k].p.x - a.x, py = line[k].p.y - a.y;
    const double u = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
    const double qx = px - u * dx, qy = py - u * dy;
    if (qx * qx + qy * qy > t2) return false;
  }
  return true;
}

double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

// The chords from point i of `line`, nearest end first: visit(k) for each k whose chord (i, k)
// keeps every point between them within `tolerance` (as a segment), until visit returns false or
// no farther chord can. The chord's directions that pass within `tolerance` of every point so far
// form a cone at point i (each point farther than the tolerance narrows it to the tangents of its
// circle); an end in that cone is within the tolerance of the line through it, and of the chord
// when no point between lies farther from i than the end (else ChordFits decides). Returns the
// points looked at.
template <typename Visit>
size_t ForChords(const std::vector<LoopPoint>& line, size_t i, double tolerance,
                 const Visit& visit) {
  const size_t m = line.size() - 1;
  const Vec2 o = line[i].p;
  const double t2 = tolerance * tolerance;
  // The cone, lo to hi counter-clockwise (less than half a turn); none before a far point.
  bool cone = false;
  Vec2 lo{}, hi{};
  double far2 = 0;  // the largest squared distance from i of the points between
  size_t k = i + 1;
  for (; k <= m; ++k) {
    const Vec2 v{line[k].p.x - o.x, line[k].p.y - o.y};
    const double d2 = v.x * v.x + v.y * v.y;
    bool fits;
    if (!cone) {
      // Every point between lies within the tolerance of point i, so of any chord from it.
      fits = true;
    } else {
      fits = d2 > t2 && Cross(lo, v) >= 0 && Cross(v, hi) >= 0 &&
             (far2 <= d2 || ChordFits(line, i, k, tolerance));
    }
    if (fits && !visit(k)) return k - i;
    if (d2 > t2) {
      // The tangents from i to the circle of the tolerance around k (a little wider, so that an
      // end exactly one tolerance away still fits: ChordFits has the last word when it matters).
      const double sn = std::min(1.0, tolerance * (1 + 1e-9) / std::sqrt(d2));
      const double cs = std::sqrt(std::max(0.0, 1 - sn * sn));
      const Vec2 a{cs * v.x + sn * v.y, -sn * v.x + cs * v.y};
      const Vec2 b{cs * v.x - sn * v.y, sn * v.x + cs * v.y};
      if (!cone) {
        lo = a, hi = b, cone = true;
      } else {
        // The two arcs are each under half a turn, so they meet in one arc or none.
        const auto in = [](Vec2 from, Vec2 to, Vec2 w) {
          return Cross(from, w) >= 0 && Cross(w, to) >= 0;
        };
        Vec2 nlo, nhi;
        if (in(lo, hi, a)) {
          nlo = a;
        } else if (in(a, b, lo)) {
          nlo = lo;
        } else {
          return k - i + 1;
        }
        if (in(lo, hi, b)) {
          nhi = b;
        } else if (in(a, b, hi)) {
          nhi = hi;
        } else {
          return k - i + 1;
        }
        lo = nlo, hi = nhi;
        if (Cross(lo, hi) < 0) return k - i + 1;
      }
    }
    far2 = std::max(far2, d2);
  }
  return k - i;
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
  std::vector<std::int32_t> cost;
  std::vector<size_t> from, ends, greedy;
  for (size_t n = 0; n < in.size(); ++n) {
    if (used[n]) continue;
    TraceLoop(in, starts, static_cast<int>(n), resolution, used, line);
    line.push_back(line.front());  // closed
    const size_t m = line.size() - 1;
    // The greedy path first: each chord to the farthest end that fits.
    greedy.clear();
    for (size_t i = 0; greedy.push_back(i), i < m;) {
      size_t j = i + 1;
      ForChords(line, i, tolerance, [&](size_t k) {
        j = k;
        return true;
      });
      i = j;
    }
    // Then, between the greedy chords that span kLongChord points or more (straight walls), the
    // fewest chords: a shortest path over the chords that fit within that stretch, where it
    // costs at most kChordSearchPerPoint points looked at per point (else the greedy ones).
    ends.clear();
    for (size_t g = 0; g + 1 < greedy.size();) {
      size_t h = g + 1;
      while (h + 1 < greedy.size() && greedy[h] - greedy[h - 1] < kLongChord &&
             greedy[h + 1] - greedy[h] < kLongChord) {
        ++h;
      }
      const size_t a = greedy[g], b = greedy[h];
      ends.push_back(a);
      if (h > g + 1) {
        cost.assign(b - a + 1, std::numeric_limits<std::int32_t>::max());
        from.assign(b - a + 1, a);
        cost[0] = 0;
        const size_t budget = kChordSearchPerPoint * (b - a + 1);
        size_t looked = 0;
        for (size_t i = a; i < b && looked <= budget; ++i) {
          looked += ForChords(line, i, tolerance, [&](size_t k) {
            if (k > b) return false;
            if (cost[i - a] + 1 < cost[k - a]) cost[k - a] = cost[i - a] + 1, from[k - a] = i;
            return true;
          });
        }
        if (looked <= budget && cost[b - a] < static_cast<std::int32_t>(h - g)) {
          const size_t at = ends.size();
          for (size_t k = from[b - a]; k != a; k = from[k - a]) ends.push_back(k);
          std::reverse(ends.begin() + static_cast<std::ptrdiff_t>(at), ends.end());
        } else {
          ends.insert(ends.end(), greedy.begin() + static_cast<std::ptrdiff_t>(g) + 1,
                      greedy.begin() + static_cast<std::ptrdiff_t>(h));
        }
      }
      g = h;
    }
    ends.push_back(m);
    for (size_t c = 1; c < ends.size(); ++c) out.push_back({line[ends[c - 1]].p, line[ends[c]].p});
  }
  return out;
}

}  // namespace wallfollow
