#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>
#include <wallfollow/wall_index.hpp>

#include "box_frame.hpp"

namespace wallfollow {
namespace {

constexpr double kSurfacesPerCell = 4.0;  // target occupancy of an automatic grid
constexpr int kMaxCellsPerAxis = 512;
// Side of a clearance-grid cell: small enough that a cell near a wall lists only the few solids
// that can be nearest to one of its points (a 2 cm map's room: tens, not a thousand).
constexpr double kClearanceCell = 0.25;          // meters
constexpr int kMaxClearanceCellsPerAxis = 1024;  // cells
constexpr double kClearanceSlack = 1e-9;         // meters, rounding of the pruning bounds
constexpr double kOnSurface = 1e-9;              // meters: "in or on" a box
constexpr double kMergeTolerance = 1e-9;         // radians and meters: "the same line"
// Cells of the grid that finds the boxes hiding a surface: fine enough that a polyline of
// millimetre pieces lists a few hundred boxes in a cell, not thousands.
constexpr double kCoverCell = 0.25;  // meters

struct Aabb {
  double x0, y0, x1, y1;
};

// The region an item is listed for in a cell table: the points within `radius` of the segment
// a -> b (a capsule; a circle when a == b).
struct Footprint {
  Vec2 a, b;      // meters
  double radius;  // meters
};

// The footprint of a box grown by `margin`: every point within `margin` of the box lies within
// half_width + margin of its long axis.
Footprint BoxFootprint(const Box& b, double margin) {
  const double hx = b.half_length * std::cos(b.angle), hy = b.half_length * std::sin(b.angle);
  return {{b.center.x - hx, b.center.y - hy},
          {b.center.x + hx, b.center.y + hy},
          b.half_width + margin};
}

// Fills a CSR cell table: every item lands in each cell its footprint may overlap. A footprint is
// walked along its axis a cell at a time, so that a long thin wall at an angle lands in the cells
// along it, not in every cell of its bounding box (a 28 m diagonal wall: 60 cells, not 400).
void BuildCsr(const std::vector<Footprint>& prints, const std::vector<std::int32_t>& ids,
              Vec2 origin, double cell, int cols, int rows, std::vector<std::int32_t>& start,
              std::vector<std::int32_t>& items) {
  std::vector<std::int32_t> last(static_cast<size_t>(cols) * rows, -1);
  // Calls visit(k) once for each cell k that footprint n may overlap.
  const auto cells = [&](size_t n, auto&& visit) {
    const Footprint& f = prints[n];
    const double len = std::hypot(f.b.x - f.a.x, f.b.y - f.a.y);
    const int steps = static_cast<int>(std::ceil(len / cell));
    // Every point of the capsule lies within radius + half a step of a sample.
    const double reach = f.radius + 0.5 * (steps > 0 ? len / steps : 0.0);
    for (int s = 0; s <= steps; ++s) {
      const double u = steps > 0 ? static_cast<double>(s) / steps : 0.0;
      const double x = f.a.x + u * (f.b.x - f.a.x), y = f.a.y + u * (f.b.y - f.a.y);
      const int i0 =
          std::clamp(static_cast<int>(std::floor((x - reach - origin.x) / cell)), 0, cols - 1);
      const int i1 =
          std::clamp(static_cast<int>(std::floor((x + reach - origin.x) / cell)), 0, cols - 1);
      const int j0 =
          std::clamp(static_cast<int>(std::floor((y - reach - origin.y) / cell)), 0, rows - 1);
      const int j1 =
          std::clamp(static_cast<int>(std::floor((y + reach - origin.y) / cell)), 0, rows - 1);
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          const int k = j * cols + i;
          if (last[k] == static_cast<std::int32_t>(n)) continue;
          last[k] = static_cast<std::int32_t>(n);
          visit(k);
        }
      }
    }
  };
  std::vector<std::int32_t> count(static_cast<size_t>(cols) * rows + 1, 0);
  for (size_t n = 0; n < prints.size(); ++n) cells(n, [&](int k) { ++count[k + 1]; });
  for (size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
  start = count;
  items.assign(count.back() + 1, 0);  // one spare so CellBegin of an empty last cell is valid
  std::fill(last.begin(), last.end(), -1);
  for (size_t n = 0; n < prints.size(); ++n) {
    cells(n, [&](int k) { items[count[k]++] = ids[n]; });
  }
}

// A top-down bounding-volume tree over item boxes: median split of the centres along the longer
// axis, leaves of at most `leaf_size` items, children of a node side by side.
class TreeBuilder {
 public:
  TreeBuilder(const std::vector<Aabb>& boxes, const std::vector<std::int32_t>& ids, int leaf_size,
              std::vector<WallIndex::Node>& nodes, std::vector<std::int32_t>& items)
      : boxes_(boxes), ids_(ids), leaf_(leaf_size), nodes_(nodes), items_(items) {
    order_.resize(boxes.size());
    for (size_t k = 0; k < order_.size(); ++k) order_[k] = static_cast<std::int32_t>(k);
  }

  // Builds the whole tree; returns its depth.
  int Run() {
    nodes_.assign(1, WallIndex::Node{});
    return Build(0, 0, static_cast<std::int32_t>(order_.size()));
  }

 private:
  int Build(std::int32_t node, std::int32_t first, std::int32_t last) {
    Aabb b{kBig, kBig, -kBig, -kBig}, centres{kBig, kBig, -kBig, -kBig};
    for (std::int32_t k = first; k < last; ++k) {
      const Aabb& a = boxes_[order_[k]];
      b = {std::min(b.x0, a.x0), std::min(b.y0, a.y0), std::max(b.x1, a.x1), std::max(b.y1, a.y1)};
      const double cx = 0.5 * (a.x0 + a.x1), cy = 0.5 * (a.y0 + a.y1);
      centres = {std::min(centres.x0, cx), std::min(centres.y0, cy), std::max(centres.x1, cx),
                 std::max(centres.y1, cy)};
    }
    WallIndex::Node& n = nodes_[node];
    if (first == last) b = {0, 0, 0, 0};
    // Rounded outwards so that the float box contains the double one.
    n.lo_x = std::nextafter(static_cast<float>(b.x0), -kBigF);
    n.lo_y = std::nextafter(static_cast<float>(b.y0), -kBigF);
    n.hi_x = std::nextafter(static_cast<float>(b.x1), kBigF);
    n.hi_y = std::nextafter(static_cast<float>(b.y1), kBigF);
    // An empty map's root is an empty leaf; the caster checks items() before walking.
    if (last - first <= leaf_) {
      n.first = static_cast<std::int32_t>(items_.size());
      n.count = last - first;
      for (std::int32_t k = first; k < last; ++k) items_.push_back(ids_[order_[k]]);
      return 1;
    }
    const bool along_x = centres.x1 - centres.x0 >= centres.y1 - centres.y0;
    const std::int32_t mid = first + (last - first) / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + last,
                     [&](std::int32_t p, std::int32_t q) {
                       const Aabb &a = boxes_[p], &c = boxes_[q];
                       return along_x ? a.x0 + a.x1 < c.x0 + c.x1 : a.y0 + a.y1 < c.y0 + c.y1;
                     });
    const auto children = static_cast<std::int32_t>(nodes_.size());
    nodes_[node].first = children;
    nodes_[node].count = 0;
    nodes_.resize(nodes_.size() + 2);
    const int left = Build(children, first, mid);
    const int right = Build(children + 1, mid, last);
    return 1 + std::max(left, right);
  }

  static constexpr double kBig = 1e300;
  static constexpr float kBigF = 3e38f;

  const std::vector<Aabb>& boxes_;
  const std::vector<std::int32_t>& ids_;
  int leaf_;
  std::vector<WallIndex::Node>& nodes_;
  std::vector<std::int32_t>& items_;
  std::vector<std::int32_t> order_;
};

}  // namespace

std::vector<Surface> VisibleSurfaces(const Map& map, std::int64_t max_tests) {
  // Drop surfaces inside another box: both ends in or on it and the middle strictly inside (by
  // convexity the whole surface is then inside, where no ray from free space can reach it). These
  // are the joints of walls drawn piece by piece and the corners of polylines.
  // A box containing the middle overlaps the middle's cell, so a grid of boxes keeps this linear.
  const double pad = 1e-6;
  const Vec2 origin{map.lower.x - pad, map.lower.y - pad};
  const double width = map.upper.x - map.lower.x + 2 * pad;
  const double height = map.upper.y - map.lower.y + 2 * pad;
  const double cell = std::max({kCoverCell, width / kMaxCellsPerAxis, height / kMaxCellsPerAxis});
  const int cols = std::max(1, static_cast<int>(std::ceil(width / cell)));
  const int rows = std::max(1, static_cast<int>(std::ceil(height / cell)));
  std::vector<Footprint> prints;
  std::vector<std::int32_t> ids;
  std::vector<BoxFrame> frames;
  for (size_t n = 0; n < map.boxes.size(); ++n) {
    const Box& b = map.boxes[n];
    prints.push_back(BoxFootprint(b, 0.0));
    ids.push_back(static_cast<std::int32_t>(n));
    frames.push_back(BoxFrame::Of(b));
  }
  std::vector<std::int32_t> start, items;
  BuildCsr(prints, ids, origin, cell, cols, rows, start, items);
  std::vector<Surface> kept;
  std::int64_t tests = 0;
  for (const Surface& s : map.surfaces) {
    const Vec2 mid{0.5 * (s.a.x + s.b.x), 0.5 * (s.a.y + s.b.y)};
    const int i = std::clamp(static_cast<int>(std::floor((mid.x - origin.x) / cell)), 0, cols - 1);
    const int j = std::clamp(static_cast<int>(std::floor((mid.y - origin.y) / cell)), 0, rows - 1);
    const std::int32_t* first = &items[start[j * cols + i]];
    const std::int32_t* last = &items[start[j * cols + i + 1]];
    tests += last - first;
    // Traced occupancy boundaries are never hidden (and simplified ones cut through the
    // corners of their boxes on purpose).
    const bool covered = map.import.width == 0 && tests <= max_tests &&
                         std::any_of(first, last, [&](std::int32_t id) {
                           const BoxFrame& b = frames[id];
                           return b.Distance(mid) < -kOnSurface && b.Distance(s.a) <= kOnSurface &&
                                  b.Distance(s.b) <= kOnSurface;
                         });
    if (!covered) kept.push_back(s);
  }
  // Merge surfaces that lie on one line, face the same way and touch or overlap.
  struct Piece {
    long long angle, offset;  // the line, quantised
    double t0, t1;            // extent along the direction, meters
    Vec2 d;                   // unit direction
    double c;                 // offset of the line: cross(d, a)
  };
  std::vector<Piece> pieces;
  for (const Surface& s : kept) {
    const double len = std::hypot(s.b.x - s.a.x, s.b.y - s.a.y);
    if (len <= 0.0) continue;
    const Vec2 d{(s.b.x - s.a.x) / len, (s.b.y - s.a.y) / len};
    const double c = d.x * s.a.y - d.y * s.a.x;
    const double t0 = d.x * s.a.x + d.y * s.a.y;
    pieces.push_back({std::llround(std::atan2(d.y, d.x) / kMergeTolerance),
                      std::llround(c / kMergeTolerance), t0, t0 + len, d, c});
  }
  std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) {
    return std::tie(a.angle, a.offset, a.t0) < std::tie(b.angle, b.offset, b.t0);
  });
  std::vector<Surface> out;
  auto emit = [&](const Piece& p) {
    // Back from (t, c) to the plane: point = t * d + c * n with n = (-d.y, d.x).
    const Vec2 n{-p.d.y, p.d.x};
    out.push_back({{p.t0 * p.d.x + p.c * n.x, p.t0 * p.d.y + p.c * n.y},
                   {p.t1 * p.d.x + p.c * n.x, p.t1 * p.d.y + p.c * n.y}});
  };
  for (size_t k = 0; k < pieces.size();) {
    Piece run = pieces[k++];
    while (k < pieces.size() && pieces[k].angle == run.angle && pieces[k].offset == run.offset &&
           pieces[k].t0 <= run.t1 + kMergeTolerance) {
      run.t1 = std::max(run.t1, pieces[k++].t1);
    }
    emit(run);
  }
  return out;
}

WallIndex::WallIndex(const Map& map, WallIndexConfig config) : map_(map) {
  for (const Surface& s : VisibleSurfaces(map)) {
    const Vec2 e{s.b.x - s.a.x, s.b.y - s.a.y};
    const double len = std::hypot(e.x, e.y);
    if (len > 0.0) edges_.push_back({s.a, e, 1.0 / len});
  }
  float_origin_ = {0.5 * (map.lower.x + map.upper.x), 0.5 * (map.lower.y + map.upper.y)};
  for (const Edge& g : edges_) {
    const double ax = g.a.x - float_origin_.x, ay = g.a.y - float_origin_.y;
    const double bx = ax + g.e.x, by = ay + g.e.y;
    if (std::max({std::abs(ax), std::abs(ay), std::abs(bx), std::abs(by)}) > kFloatFrameExtent) {
      float_edges_.clear();
      break;
    }
    float_edges_.push_back({static_cast<float>(ax), static_cast<float>(ay),
                            static_cast<float>(g.e.x), static_cast<float>(g.e.y)});
  }
  const double pad = 1e-6;
  const Vec2 origin{map.lower.x - pad, map.lower.y - pad};
  const double width = map.upper.x - map.lower.x + 2 * pad;
  const double height = map.upper.y - map.lower.y + 2 * pad;

  // The tree: each item's box, then a top-down build.
  std::vector<Aabb> boxes;
  std::vector<std::int32_t> ids;
  for (size_t n = 0; n < edges_.size(); ++n) {
    const Edge& g = edges_[n];
    boxes.push_back({std::min(g.a.x, g.a.x + g.e.x), std::min(g.a.y, g.a.y + g.e.y),
                     std::max(g.a.x, g.a.x + g.e.x), std::max(g.a.y, g.a.y + g.e.y)});
    ids.push_back(static_cast<std::int32_t>(n));
  }
  for (size_t n = 0; n < map.circles.size(); ++n) {
    const Circle& c = map.circles[n];
    boxes.push_back({c.center.x - c.radius, c.center.y - c.radius, c.center.x + c.radius,
                     c.center.y + c.radius});
    ids.push_back(~static_cast<std::int32_t>(n));
  }
  depth_ = TreeBuilder(boxes, ids, std::max(1, config.leaf_size), nodes_, items_).Run();
  for (const Box& b : map.boxes) box_frames_.push_back(BoxFrame::Of(b));
  // Clearance grid: each solid is listed in every cell within `margin` of it, then each cell's
  // list is pruned to the solids that can be nearest to one of its points.
  margin_ = config.clearance_margin;
  list_cast_up_to_ = config.list_cast_up_to;
  solid_cell_ = std::max(
      {kClearanceCell, width / kMaxClearanceCellsPerAxis, height / kMaxClearanceCellsPerAxis});
  solid_origin_ = origin;
  solid_cols_ = std::max(1, static_cast<int>(std::ceil(width / solid_cell_)));
  solid_rows_ = std::max(1, static_cast<int>(std::ceil(height / solid_cell_)));
  std::vector<Footprint> prints;
  ids.clear();
  for (size_t n = 0; n < map.boxes.size(); ++n) {
    prints.push_back(BoxFootprint(map.boxes[n], margin_));
    ids.push_back(static_cast<std::int32_t>(n));
  }
  for (size_t n = 0; n < map.circles.size(); ++n) {
    const Circle& c = map.circles[n];
    prints.push_back({c.center, c.center, c.radius + margin_});
    ids.push_back(~static_cast<std::int32_t>(n));
  }
  BuildCsr(prints, ids, solid_origin_, solid_cell_, solid_cols_, solid_rows_, solid_start_,
           solid_items_);
  PruneClearanceLists();
  BuildVisibleSets(config);
}

WallIndex::~WallIndex() = default;

std::vector<std::int32_t> WallIndex::AllItems() const {
  std::vector<std::int32_t> all;
  all.reserve(map_.circles.size() + edges_.size());
  for (auto k = static_cast<std::int32_t>(map_.circles.size()); k > 0; --k) all.push_back(-k);
  for (std::size_t e = 0; e < edges_.size(); ++e) all.push_back(static_cast<std::int32_t>(e));
  return all;
}

std::size_t WallIndex::MemoryBytes() const {
  return edges_.size() * sizeof(Edge) + float_edges_.size() * sizeof(FloatEdge) +
         nodes_.size() * sizeof(Node) +
         (items_.size() + solid_start_.size() + solid_items_.size() + set_start_.size() +
          set_split_.size()) *
             sizeof(std::int32_t) +
         (solid_upper_.size() + solid_lower_.size()) * sizeof(float) +
         set_items_.size() * sizeof(std::int32_t) + set_clearance_.size() * sizeof(float) +
         box_frames_.size() * sizeof(BoxFrame);
}

double WallIndex::SolidDistance(std::int32_t id, Vec2 p) const {
  if (id >= 0) return box_frames_[id].Distance(p);
  const Circle& c = map_.circles[~id];
  return std::hypot(p.x - c.center.x, p.y - c.center.y) - c.radius;
}

void WallIndex::PruneClearanceLists() {
  // A solid's signed distance is convex and 1-Lipschitz in the point, so over a cell it is at
  // most its largest value at the four corners and at least its value at the centre less half
  // the diagonal. The nearest solid of any point of the cell is within the smallest of those
  // upper bounds (`reach`), so a solid whose lower bound exceeds it never decides a clearance.
  const double half = 0.5 * solid_cell_, half_diagonal = half * std::numbers::sqrt2;
  solid_upper_.assign(solid_start_.size() - 1, std::numeric_limits<float>::infinity());
  solid_lower_.assign(solid_start_.size() - 1, 0.0f);
  std::int32_t out = 0;
  std::vector<double> centre;  // each listed solid's distance from the cell's centre
  for (int j = 0; j < solid_rows_; ++j) {
    for (int i = 0; i < solid_cols_; ++i) {
      const int k = j * solid_cols_ + i;
      const Vec2 o{solid_origin_.x + (i + 0.5) * solid_cell_,
                   solid_origin_.y + (j + 0.5) * solid_cell_};
      const std::int32_t first = solid_start_[k], last = solid_start_[k + 1];
      centre.resize(static_cast<std::size_t>(last - first));
      std::int32_t nearest = first;
      for (std::int32_t n = first; n < last; ++n) {
        centre[n - first] = SolidDistance(solid_items_[n], o);
        if (centre[n - first] < centre[nearest - first]) nearest = n;
      }
      const auto upper = [&](std::int32_t n) {
        double most = -std::numeric_limits<double>::infinity();
        for (const double sx : {-half, half}) {
          for (const double sy : {-half, half}) {
            most = std::max(most, SolidDistance(solid_items_[n], {o.x + sx, o.y + sy}));
          }
        }
        return most;
      };
      // A solid's largest corner value is at least its centre's (convexity; by half a cell's side
      // at least, as its gradient has length 1), so only a solid whose centre is nearer than the
      // best bound so far can lower it: the same bound, from about a fifth of the distances.
      double reach = first < last ? std::min(margin_, upper(nearest)) : margin_;
      for (std::int32_t n = first; n < last; ++n) {
        if (centre[n - first] < reach) reach = std::min(reach, upper(n));
      }
      solid_start_[k] = out;
      double lower = margin_;
      std::int32_t front = -1;  // where the solid nearest the cell's centre goes (kept if any is)
      for (std::int32_t n = first; n < last; ++n) {
        const std::int32_t id = solid_items_[n];
        const double least = centre[n - first] - half_diagonal;
        if (least <= reach + kClearanceSlack) {
          if (n == nearest) front = out;
          solid_items_[out++] = id;
          lower = std::min(lower, least);
        }
      }
      // That one first: ClearanceLess stops at the first solid nearer than asked, most often
      // this one (the order changes no distance, nor their minimum).
      if (front >= 0) std::swap(solid_items_[solid_start_[k]], solid_items_[front]);
      // Rounded down: "every point of the cell is at least this far from the solids it lists".
      solid_lower_[k] = std::nextafter(static_cast<float>(lower - kClearanceSlack),
                                       -std::numeric_limits<float>::infinity());
      // Rounded up, so that "every point of the cell is nearer a solid than this" holds.
      if (reach < margin_) {
        solid_upper_[k] = std::nextafter(static_cast<float>(reach + kClearanceSlack),
                                         std::numeric_limits<float>::infinity());
      }
    }
  }
  solid_start_.back() = out;
  solid_items_.resize(out + 1);  // one spare, as BuildCsr leaves it
  solid_items_.shrink_to_fit();
}

int WallIndex::SolidCell(Vec2 p) const {
  const double fx = (p.x - solid_origin_.x) / solid_cell_;
  const double fy = (p.y - solid_origin_.y) / solid_cell_;
  if (fx < 0 || fy < 0 || fx >= solid_cols_ || fy >= solid_rows_) return -1;
  return static_cast<int>(fy) * solid_cols_ + static_cast<int>(fx);
}

bool WallIndex::ClearanceBelow(Vec2 p, double clearance) const {
  const int k = SolidCell(p);
  return k >= 0 && solid_upper_[k] < clearance;
}

bool WallIndex::ClearanceAtLeast(Vec2 p, double clearance) const {
  const int k = SolidCell(p);
  return k >= 0 && solid_lower_[k] >= clearance;
}

std::vector<std::int32_t> WallIndex::CellsNotBelow(double clearance) const {
  std::vector<std::int32_t> cells;
  for (std::int32_t k = 0; k < static_cast<std::int32_t>(solid_upper_.size()); ++k) {
    if (!(solid_upper_[k] < clearance)) cells.push_back(k);
  }
  return cells;
}

Vec2 WallIndex::ClearanceCellCorner(std::int32_t k) const {
  const int row = k / solid_cols_, col = k % solid_cols_;
  return {solid_origin_.x + col * solid_cell_, solid_origin_.y + row * solid_cell_};
}

double WallIndex::Clearance(Vec2 p) const { return ClearanceInCell(SolidCell(p), p); }

bool WallIndex::ClearanceLess(Vec2 p, double clearance) const {
  const int k = SolidCell(p);
  // The cell's stored bounds clear most points away from the walls, and reject most points
  // next to them, without a distance.
  if (k >= 0 && solid_lower_[k] >= clearance) return false;
  if (k >= 0 && solid_upper_[k] < clearance) return true;
  if (k < 0 || margin_ < clearance) return ClearanceInCell(k, p) < clearance;
  // min(margin, distances) < clearance: some distance is, the first found decides.
  for (std::int32_t n = solid_start_[k]; n < solid_start_[k + 1]; ++n) {
    if (SolidDistance(solid_items_[n], p) < clearance) return true;
  }
  return false;
}

double WallIndex::ClearanceInCell(int k, Vec2 p) const {
  if (k < 0) {
    // Outside the grid: nothing is within the margin unless the point is near its edge.
    const double fx = (p.x - solid_origin_.x) / solid_cell_;
    const double fy = (p.y - solid_origin_.y) / solid_cell_;
    const double dx = std::max({-fx, fx - solid_cols_, 0.0}) * solid_cell_;
    const double dy = std::max({-fy, fy - solid_rows_, 0.0}) * solid_cell_;
    if (std::hypot(dx, dy) >= margin_) return margin_;
    return ClearanceBruteForce(map_, p);
  }
  double best = margin_;
  for (std::int32_t n = solid_start_[k]; n < solid_start_[k + 1]; ++n) {
    best = std::min(best, SolidDistance(solid_items_[n], p));
  }
  return best;
}

}  // namespace wallfollow
