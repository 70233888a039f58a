// Potentially visible sets for WallIndex: per grid cell, the surfaces and circles that a LiDAR
// beam from some point of the cell can return first. Conservative by construction:
//
// For a cell with centre o and radius rho (half its diagonal), a point q of the cell sees a point
// X in a direction within asin(rho / |X - o|) of the direction o sees it, and at least
// |X - o| - rho away. A connected polyline P of wall surfaces, none of it within rho of o, is
// crossed by every ray from q whose direction lies between the smallest and the largest angle of
// P's vertices seen from q (the angle along P is continuous). So every ray from every q with a
// direction in [min_v(a_v + d_v), max_v(a_v - d_v)] (a_v: angle of vertex v from o, unwrapped
// along P; d_v = asin(rho / |v - o|)) meets a solid at most max_v |v - o| + rho away. A beam
// from a point with clearance >= range_min leaves free space through a surface it returns, no
// later than that. These blocked depths, per angular bin, make a conservative depth buffer of the
// whole cell; an item whose widened window lies behind it in every bin is never a first return.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>
#include <wallfollow/lidar.hpp>
#include <wallfollow/parallel.hpp>
#include <wallfollow/wall_index.hpp>

#include "beam_math.hpp"

namespace wallfollow {
namespace {

constexpr int kBins = 1024;  // angular bins of a cell's depth buffer
constexpr double kBinWidth = kTwoPi / kBins;
constexpr int kFine = 8;              // bins per fine block of the range-maximum tables
constexpr int kCoarse = 64;           // bins per coarse block
constexpr int kDepthBuckets = 512;    // depths are rounded up to these steps for painting
constexpr double kAngleSlack = 3e-5;  // radians, covers TableAtan2 (1e-5) and rounding
constexpr double kDepthSlack = 1e-3;  // meters, covers the kernels' float rounding
constexpr double kNear = 1e-6;        // meters
// Occluder vertices along a surface: spacing per meter of distance from the cell, and bounds.
constexpr double kStepPerMeter = 0.2;
constexpr double kMinStep = 0.1;                           // meters
constexpr double kMaxStep = 2.0;                           // meters
constexpr std::size_t kMaxEntries = std::size_t{4} << 20;  // 16 MB of set entries at most
constexpr long long kMaxCells = 1 << 20;                   // a 500 m x 500 m map at 0.5 m
// Sets pay where items are dense: at most this many cells per item (a 60 m SLAM building has 2,
// a 20 m maze of 107 walls 15), or kMinCellCap cells.
constexpr double kCellsPerItem = 64;
constexpr double kMinCellCap = 4096;
// Work over all cells, in candidate items, pieces and depth-buffer bins (a 60 m building: about
// 70 million); past this the build gives up and the tree serves every scan, so that no map can
// make it run for long.
constexpr std::size_t kMaxWork = std::size_t{300} << 20;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Cells per side of a block, whose set is the pool its cells' sets are built from.
constexpr int kBlockCells = 4;
// EstimateWork that a grid of visible sets may cost (a 60 m building at 5 cm: 6.3 million at
// 0.5 m cells, built in 0.85 s on one core of the development machine). The automatic cell is the
// smallest of a ladder whose estimate fits; a map on which none does gets no sets.
constexpr double kMaxEstimate = 8e6;
// What the automatic ladder's rung may estimate, its built cells counted (kEstimatePerBuiltCell):
// about a thousand instructions of the whole start-up per unit. With the fewest-chords import a
// 60 m building at 5 cm (1,776 surfaces) estimates 6.99 million at 0.35 m cells, which cost
// 6.9 G instructions on one thread (about 0.9 s of start-up on two cores), against 3.49 million
// and 4.1 G at 0.5 m; the 100 m building 7.71 million at 0.71 m, 3.89 million at 1 m.
constexpr double kMaxLadderEstimate = 5e6;
constexpr double kCellLadderStep = std::numbers::sqrt2;  // each rung's cell over the previous
// EstimateWork units that each cell of an automatic rung counts besides its candidates, if the
// build would build it (its centre within half a diagonal of free space): its depth buffer, its
// two tree walks and its set. Calibrated by instruction counts (callgrind of the whole index on
// one thread): about 26,000 instructions a built cell and 780 an estimated candidate (a 99 m
// outdoor pen at 0.35 m cells, 70,000 built cells and 5.6 million estimated, 6.2 G; a 57 m
// office of real rooms, 23,000 and 5.0 million, 4.5 G). Without it a map with many free cells
// and few items near each (an outdoor pen, a big open hall; the 60 m building) took the
// smallest cell whose candidates fit, and about 1 s of start-up.
constexpr double kEstimatePerBuiltCell = 34;
// Cells whose sets hold more than WallIndexConfig::visible_set_split_from items are split in four,
// each quarter's set culled from its parent's with its parent's set as the occluders (every first
// return from a point of the quarter is in it), down to kMaxSplitLevels halvings and quarters of at
// least kMinSplitSide and one grid cell, when they are expected to save kMinSplitGain of its set.
// Largest sets first, while the start-up's work stays within kStartupWork (a quarter's estimated
// as its depth buffer plus twice its parent's set).
constexpr int kMaxSplitLevels = 3;  // halvings of a cell
// Least expected share of a set that a split must save (a small room whose cells all see most of
// it splits for a few per cent at several times its build).
constexpr double kMinSplitGain = 0.05;
constexpr double kMinSplitSide = 0.02;  // meters
// Work of the whole start-up up to which cells are split: an imported grid's cells at
// kImportWorkPerGridCell each, then the sets' first pass (CellBuilder::Build's units), then the
// quarters (estimated). Counted, never timed, so that the sets are the same on every machine and
// for any number of threads. Calibrated by instruction counts (callgrind): reading, classifying,
// despeckling and tracing a grid cell takes about 110 instructions (430-480 before despeckling
// labelled runs and the tracing scanned rows by words), a unit of the first pass 200-280 and one
// of a quarter's estimate 110-130. The first pass of the 60 m building alone takes 45 million (it
// splits nothing), olin_ac109's 6.4 million and its quarters about 19 million, the 100 m building
// (4 million grid cells) 16 million and its quarters the 13.5 million left.
constexpr std::size_t kStartupWork = std::size_t{32} << 20;
constexpr std::size_t kImportWorkPerGridCell = 1;

// Links each surface to one surface that starts where it ends, and back.
struct Links {
  std::vector<std::int32_t> next, prev;
};

// An upper bound of asin(x) for x in [0, 1], cheaper than asin below 0.5.
double AsinBound(double x) {
  return x < 0.5 ? x * (1.0 + 0.2 * x * x) : std::asin(std::min(1.0, x));
}

// x wrapped into [-pi, pi], for x in (-3 pi, 3 pi) (a difference of two TableAtan2 values).
double Wrap(double x) {
  if (x > std::numbers::pi) x -= kTwoPi;
  if (x < -std::numbers::pi) x += kTwoPi;
  return x;
}

// TableAtan2, inline (a call from another translation unit cost a tenth of a build).
double Angle(double y, double x) { return TableAngle(y, x); }

Links LinkEdges(const std::vector<WallIndex::Edge>& edges) {
  const auto key = [](double x, double y) {
    return (static_cast<std::uint64_t>(std::llround(x * 1e6)) << 32) ^
           static_cast<std::uint64_t>(std::llround(y * 1e6) & 0xffffffff);
  };
  std::unordered_map<std::uint64_t, std::int32_t> starts;
  starts.reserve(edges.size() * 2);
  for (size_t n = 0; n < edges.size(); ++n) {
    starts.emplace(key(edges[n].a.x, edges[n].a.y), static_cast<std::int32_t>(n));
  }
  Links links{std::vector<std::int32_t>(edges.size(), -1),
              std::vector<std::int32_t>(edges.size(), -1)};
  for (size_t n = 0; n < edges.size(); ++n) {
    const WallIndex::Edge& g = edges[n];
    const auto it = starts.find(key(g.a.x + g.e.x, g.a.y + g.e.y));
    if (it == starts.end() || it->second == static_cast<std::int32_t>(n)) continue;
    // Keys are rounded; the link must join the same point to within rounding.
    const WallIndex::Edge& h = edges[it->second];
    if (std::abs(h.a.x - (g.a.x + g.e.x)) > 1e-9 || std::abs(h.a.y - (g.a.y + g.e.y)) > 1e-9) {
      continue;
    }
    links.next[n] = it->second;
    if (links.prev[it->second] < 0) links.prev[it->second] = static_cast<std::int32_t>(n);
  }
  return links;
}

double SegmentDistance(Vec2 a, Vec2 e, Vec2 p) {
  const double rx = p.x - a.x, ry = p.y - a.y;
  const double ee = e.x * e.x + e.y * e.y;
  const double t = ee > 0 ? std::clamp((rx * e.x + ry * e.y) / ee, 0.0, 1.0) : 0.0;
  const double dx = rx - t * e.x, dy = ry - t * e.y;
  return std::sqrt(dx * dx + dy * dy);
}

// One occluding piece of a polyline: its guaranteed angular span and blocked depth.
struct Piece {
  double lo, hi;  // radians, unwrapped
  double depth;   // meters, from o
};

Piece Merge(const Piece& a, const Piece& b) {
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi), std::max(a.depth, b.depth)};
}

// The work of one cell, with scratch reused across the cells of one thread.
class CellBuilder {
 public:
  CellBuilder(const WallIndex& index, const Links& links, double rho, double range)
      : index_(index),
        links_(links),
        rho_(rho),
        range_(range),
        step_((range + rho) / kDepthBuckets),
        per_step_(1.0 / step_) {
    const size_t n = index.edges().size();
    in_range_.assign(n, 0);
    visited_.assign(n, 0);
  }

  // The set of the cell centred at `o`, appended to `out`, from the items within range (a walk of
  // the tree) or, given `pool`, from those: the set of a cell that contains this one; returns the
  // candidates looked at.
  std::size_t Build(Vec2 o, std::vector<std::int32_t>& out,
                    const std::vector<std::int32_t>* pool = nullptr, bool pool_occludes = false) {
    o_ = o;
    ++stamp_;
    pool_ = pool;
    if (pool_occludes) {
      // Every first return from a point of a part of the pool's cell is in the pool.
      candidates_.clear();
      for (const std::int32_t id : *pool) {
        candidates_.push_back(id);
        if (id >= 0) in_range_[id] = stamp_;
      }
    } else {
      Gather();
    }
    // Nothing within range: an empty set, without the fixed cost of a depth buffer.
    if (candidates_.empty()) return 1;
    pieces_.clear();
    emitted_ = 0;
    Runs();
    Paint();
    Cull(out);
    return candidates_.size() + emitted_ + kBins;
  }

 private:
  // Items within range of the cell, by a walk of the tree.
  void Gather() {
    candidates_.clear();
    const auto& nodes = index_.nodes();
    const auto& items = index_.items();
    if (items.empty()) return;
    stack_.assign(1, 0);
    while (!stack_.empty()) {
      const WallIndex::Node& n = nodes[stack_.back()];
      stack_.pop_back();
      if (BoxDistance(n) - rho_ > range_) continue;
      if (n.count == 0) {
        stack_.push_back(n.first);
        stack_.push_back(n.first + 1);
        continue;
      }
      for (std::int32_t k = n.first; k < n.first + n.count; ++k) {
        candidates_.push_back(items[k]);
        if (items[k] >= 0) in_range_[items[k]] = stamp_;
      }
    }
  }

  double BoxDistance(const WallIndex::Node& n) const {
    const double dx = std::max({n.lo_x - o_.x, o_.x - n.hi_x, 0.0});
    const double dy = std::max({n.lo_y - o_.y, o_.y - n.hi_y, 0.0});
    return std::sqrt(dx * dx + dy * dy);
  }

  bool InRange(std::int32_t e) const { return e >= 0 && in_range_[e] == stamp_; }

  // Chains of linked in-range surfaces, each cut into pieces. Chains start where no in-range
  // surface leads in; what is left after that are closed loops.
  void Runs() {
    for (int pass = 0; pass < 2; ++pass) {
      for (const std::int32_t id : candidates_) {
        if (id < 0 || visited_[id] == stamp_) continue;
        const std::int32_t p = links_.prev[id];
        if (pass == 0 && InRange(p) && links_.next[p] == id) continue;
        std::int32_t e = id;
        chain_.clear();
        while (InRange(e) && visited_[e] != stamp_) {
          visited_[e] = stamp_;
          chain_.push_back(e);
          e = links_.next[e];
        }
        Chain();
      }
    }
  }

  // Vertices of chain_, split where a surface passes within rho of o.
  void Chain() {
    const auto& edges = index_.edges();
    verts_.clear();
    const auto vertex = [&](Vec2 v) {
      const double dx = v.x - o_.x, dy = v.y - o_.y;
      const double dist = std::sqrt(dx * dx + dy * dy);
      const double raw = Angle(dy, dx);
      const double angle = verts_.empty() ? raw : verts_.back().angle + Wrap(raw - last_raw_);
      last_raw_ = raw;
      const double spread = AsinBound(rho_ / dist) + kAngleSlack;
      verts_.push_back({angle, spread, dist});
    };
    for (const std::int32_t e : chain_) {
      const WallIndex::Edge& g = edges[e];
      const double near = SegmentDistance(g.a, g.e, o_);
      if (near <= rho_ + kNear) {
        Pieces();
        verts_.clear();
        continue;
      }
      if (verts_.empty()) vertex(g.a);
      // Points along the surface, closer together the nearer it is, so that pieces can be
      // short where depth changes fast: a long wall seen from nearby blocks at its near part's
      // depth, not at its far end's.
      const double step = std::clamp(kStepPerMeter * near, kMinStep, kMaxStep);
      const int parts = CeilInt(1.0 / (g.inv_length * step));
      for (int k = 1; k < parts; ++k) {
        const double t = static_cast<double>(k) / parts;
        vertex({g.a.x + t * g.e.x, g.a.y + t * g.e.y});
      }
      vertex({g.a.x + g.e.x, g.a.y + g.e.y});
    }
    Pieces();
  }

  struct Vertex {
    double angle, spread, dist;
  };

  // Pieces of the current vertex run at every scale: single surfaces, then runs of 2, 4, 8, ...
  // surfaces starting every half of their length, so that neighbours overlap.
  void Pieces() {
    const int m = static_cast<int>(verts_.size()) - 1;  // surfaces
    if (m < 1) return;
    level_.clear();
    for (int j = 0; j < m; ++j) {
      const Vertex &a = verts_[j], &b = verts_[j + 1];
      level_.push_back({std::min(a.angle + a.spread, b.angle + b.spread),
                        std::max(a.angle - a.spread, b.angle - b.spread),
                        std::max(a.dist, b.dist)});
    }
    for (const Piece& p : level_) Emit(p);
    // Runs of two at every start; then each level doubles the run and halves the starts: the
    // piece starting at 2k of the next level joins pieces 2k and 2k + 2 of this one.
    next_level_.clear();
    for (int j = 0; j + 1 < m; ++j) next_level_.push_back(Merge(level_[j], level_[j + 1]));
    while (!next_level_.empty()) {
      for (const Piece& p : next_level_) Emit(p);
      level_.swap(next_level_);
      next_level_.clear();
      for (size_t k = 0; 2 * k + 2 < level_.size(); ++k) {
        next_level_.push_back(Merge(level_[2 * k], level_[2 * k + 2]));
      }
    }
  }

  // Keeps a piece that covers a whole bin, as its depth bucket and its bins (Paint's input).
  void Emit(const Piece& p) {
    if (p.hi <= p.lo) return;
    const double depth = p.depth + rho_ + kDepthSlack;
    if (depth >= range_ + rho_) return;
    ++emitted_;
    long long k0 = CeilInt(p.lo / kBinWidth);
    long long k1 = FloorInt(p.hi / kBinWidth) - 1;
    if (p.hi - p.lo >= kTwoPi) k0 = 0, k1 = kBins - 1;
    if (k1 < k0) return;  // covers no bin whole: paints nothing
    // Depths round up to whole steps (kept below range + rho: at most kDepthBuckets steps).
    const int bucket = std::min(kDepthBuckets, CeilInt(depth * per_step_) + 1);
    const auto count = static_cast<int>(std::min<long long>(k1 - k0 + 1, kBins));
    const auto b0 = static_cast<int>(((k0 % kBins) + kBins) % kBins);
    pieces_.push_back({bucket, b0, count});
  }

  int Find(int k) {
    while (parent_[k] != k) {
      parent_[k] = parent_[parent_[k]];
      k = parent_[k];
    }
    return k;
  }

  // The depth buffer: each bin takes the smallest depth of a piece covering it whole.
  void Paint() {
    bucket_count_.assign(kDepthBuckets + 2, 0);
    int top = 0;  // the deepest bucket painted: the prefix sums past it are never read
    for (const Painted& p : pieces_) {
      ++bucket_count_[p.bucket + 1];
      top = std::max(top, p.bucket);
    }
    for (int b = 0; b <= top; ++b) bucket_count_[b + 1] += bucket_count_[b];
    order_.resize(pieces_.size());
    for (size_t n = 0; n < pieces_.size(); ++n) {
      order_[bucket_count_[pieces_[n].bucket]++] = static_cast<std::int32_t>(n);
    }
    depth_.assign(kBins, kInf);
    parent_.resize(kBins + 1);
    for (int k = 0; k <= kBins; ++k) parent_[k] = k;
    int painted = 0;
    for (const std::int32_t n : order_) {
      if (painted == kBins) break;
      const Painted& p = pieces_[n];
      const double depth = p.bucket * step_;
      const auto paint = [&](int from, int to) {  // bins [from, to)
        for (int k = Find(from); k < to; k = Find(k + 1)) {
          depth_[k] = depth;
          parent_[k] = k + 1;
          ++painted;
        }
      };
      if (p.b0 + p.count <= kBins) {
        paint(p.b0, p.b0 + p.count);
      } else {
        paint(p.b0, kBins);
        paint(0, p.b0 + p.count - kBins);
      }
    }
    // Block maxima as plain loops (no NaN here), which the compiler vectorises.
    const auto block_max = [](const double* d, int n) {
      double most = d[0];
      for (int j = 1; j < n; ++j) most = most < d[j] ? d[j] : most;
      return most;
    };
    for (int b = 0; b < kBins / kFine; ++b) fine_[b] = block_max(depth_.data() + b * kFine, kFine);
    constexpr int kPer = kCoarse / kFine;
    for (int b = 0; b < kBins / kCoarse; ++b) coarse_[b] = block_max(fine_ + b * kPer, kPer);
    whole_ = block_max(coarse_, kBins / kCoarse);
  }

  // The largest blocked depth over bins [a, b): single bins up to whole fine blocks, fine blocks
  // up to whole coarse ones, then coarse blocks.
  double RangeMax(int a, int b) const {
    double most = 0;
    while (a < b && a % kFine != 0) most = std::max(most, depth_[a++]);
    while (b > a && b % kFine != 0) most = std::max(most, depth_[--b]);
    a /= kFine, b /= kFine;
    constexpr int kPer = kCoarse / kFine;
    while (a < b && a % kPer != 0) most = std::max(most, fine_[a++]);
    while (b > a && b % kPer != 0) most = std::max(most, fine_[--b]);
    for (a /= kPer, b /= kPer; a < b; ++a) most = std::max(most, coarse_[a]);
    return most;
  }

  // The largest blocked depth over the bins an unwrapped window [lo, hi] touches.
  double MaxDepth(double lo, double hi) const {
    const long long k0 = FloorInt(lo / kBinWidth), k1 = FloorInt(hi / kBinWidth);
    if (k1 - k0 + 1 >= kBins) return whole_;
    const auto a = static_cast<int>(((k0 % kBins) + kBins) % kBins);
    const auto count = static_cast<int>(k1 - k0 + 1);
    if (a + count <= kBins) return RangeMax(a, a + count);
    return std::max(RangeMax(a, kBins), RangeMax(0, a + count - kBins));
  }

  // Whether something at `dist` meters from o, seen from o within [lo, hi], may be a first
  // return from some point of the cell.
  bool Open(double lo, double hi, double dist) const {
    if (dist > rho_ + kNear) {
      const double spread = AsinBound(rho_ / dist) + kAngleSlack;
      if (MaxDepth(lo - spread, hi + spread) + kDepthSlack < dist - rho_) return false;
    }
    return true;
  }

  // The angular window of a box seen from o (o outside it): the two corners that bound its
  // silhouette, by where o lies around the box (column: left, over, right; row: below, beside,
  // above); corners as (x is hi, y is hi) bits.
  void BoxWindow(const WallIndex::Node& n, double& lo, double& hi) const {
    static constexpr int kCorners[3][3][2] = {
        {{1, 2}, {1, 0}, {3, 0}}, {{0, 2}, {0, 0}, {3, 1}}, {{0, 3}, {2, 3}, {2, 1}}};
    const int col = o_.x < n.lo_x ? 0 : o_.x > n.hi_x ? 2 : 1;
    const int row = o_.y < n.lo_y ? 0 : o_.y > n.hi_y ? 2 : 1;
    const int k0 = kCorners[row][col][0], k1 = kCorners[row][col][1];
    lo = Angle(((k0 & 2) ? n.hi_y : n.lo_y) - o_.y, ((k0 & 1) ? n.hi_x : n.lo_x) - o_.x);
    hi = lo +
         Wrap(Angle(((k1 & 2) ? n.hi_y : n.lo_y) - o_.y, ((k1 & 1) ? n.hi_x : n.lo_x) - o_.x) - lo);
    if (hi < lo) hi += kTwoPi;
  }

  // Whether the surface faces away from every point of the cell.
  bool BackFacing(const WallIndex::Edge& g) const {
    const double h = rho_ / std::numbers::sqrt2;
    for (int k = 0; k < 4; ++k) {
      const double qx = o_.x + ((k & 1) ? h : -h), qy = o_.y + ((k & 2) ? h : -h);
      if ((g.a.x - qx) * g.e.y - (g.a.y - qy) * g.e.x >= -1e-9) return false;
    }
    return true;
  }

  bool ItemOpen(std::int32_t id) const {
    if (id < 0) {
      const Circle& c = index_.map().circles[~id];
      const double d = std::sqrt((c.center.x - o_.x) * (c.center.x - o_.x) +
                                 (c.center.y - o_.y) * (c.center.y - o_.y));
      if (d - c.radius - rho_ > range_) return false;
      const double mid = Angle(c.center.y - o_.y, c.center.x - o_.x);
      const double half = d > c.radius ? AsinBound(c.radius / d) + kAngleSlack : kTwoPi;
      return Open(mid - half, mid + half, d - c.radius);
    }
    const WallIndex::Edge& g = index_.edges()[id];
    if (BackFacing(g)) return false;
    const double dist = SegmentDistance(g.a, g.e, o_);
    if (dist - rho_ > range_) return false;
    const double a = Angle(g.a.y - o_.y, g.a.x - o_.x);
    const double b = a + Wrap(Angle(g.a.y + g.e.y - o_.y, g.a.x + g.e.x - o_.x) - a);
    return Open(std::min(a, b), std::max(a, b), dist);
  }

  // Walks the tree again (or the pool), skipping what lies behind the depth buffer, and lists
  // what is left.
  void Cull(std::vector<std::int32_t>& out) {
    const auto& nodes = index_.nodes();
    const auto& items = index_.items();
    const size_t first = out.size();
    if (pool_ != nullptr) {
      // The pool is sorted already.
      for (const std::int32_t id : *pool_) {
        if (ItemOpen(id)) out.push_back(id);
      }
      return;
    }
    if (items.empty()) return;
    stack_.assign(1, 0);
    while (!stack_.empty()) {
      const WallIndex::Node& n = nodes[stack_.back()];
      stack_.pop_back();
      const double d = BoxDistance(n);
      if (d - rho_ > range_) continue;
      if (d > rho_ + kNear) {
        double lo, hi;
        BoxWindow(n, lo, hi);
        if (!Open(lo, hi, d)) continue;
      }
      if (n.count == 0) {
        stack_.push_back(n.first);
        stack_.push_back(n.first + 1);
        continue;
      }
      for (std::int32_t k = n.first; k < n.first + n.count; ++k) {
        if (ItemOpen(items[k])) out.push_back(items[k]);
      }
    }
    // Circles (negative ids) first, as the cast takes them; then the surfaces in memory order.
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  }

  const WallIndex& index_;
  const Links& links_;
  const double rho_, range_;
  Vec2 o_;
  const std::vector<std::int32_t>* pool_ = nullptr;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> in_range_, visited_;
  std::vector<std::int32_t> candidates_, chain_, stack_, order_, bucket_count_, parent_;
  std::vector<Vertex> verts_;
  double last_raw_ = 0;
  std::vector<Piece> level_, next_level_;
  // A piece that paints: its depth bucket and its bins [b0, b0 + count), wrapping.
  struct Painted {
    int bucket, b0, count;
  };
  std::vector<Painted> pieces_;
  std::size_t emitted_ = 0;       // pieces within range, painting or not
  const double step_, per_step_;  // meters per depth bucket, and buckets per meter
  std::vector<double> depth_;
  double fine_[kBins / kFine] = {}, coarse_[kBins / kCoarse] = {}, whole_ = 0;
};

// The candidates the build would weigh, summed over the cells: for each block of kBlockCells x
// kBlockCells cells, the surfaces and circles whose midpoint lies within `range` of the block (a
// square, counted from a summed-area table over the cells), times its cells. Linear in the cells
// and items, so that a map on which the build would run out of budget is known before it starts.
double EstimateWork(const std::vector<WallIndex::Edge>& edges, const std::vector<Circle>& circles,
                    Vec2 origin, double cell, int cols, int rows, double range) {
  const auto index = [&](int i, int j) { return static_cast<std::size_t>(j) * (cols + 1) + i; };
  const auto at = [&](double x, double y) {
    const int i = std::clamp(static_cast<int>((x - origin.x) / cell), 0, cols - 1);
    const int j = std::clamp(static_cast<int>((y - origin.y) / cell), 0, rows - 1);
    return index(i + 1, j + 1);
  };
  std::vector<double> sum(static_cast<std::size_t>(cols + 1) * (rows + 1), 0.0);
  for (const WallIndex::Edge& g : edges) sum[at(g.a.x + 0.5 * g.e.x, g.a.y + 0.5 * g.e.y)] += 1;
  for (const Circle& c : circles) sum[at(c.center.x, c.center.y)] += 1;
  for (int j = 1; j <= rows; ++j) {
    for (int i = 1; i <= cols; ++i) {
      sum[index(i, j)] += sum[index(i - 1, j)] + sum[index(i, j - 1)] - sum[index(i - 1, j - 1)];
    }
  }
  const int reach = static_cast<int>(std::ceil(range / cell));
  double total = 0;
  for (int j = 0; j < rows; j += kBlockCells) {
    for (int i = 0; i < cols; i += kBlockCells) {
      const int i0 = std::max(i - reach, 0), i1 = std::min(i + kBlockCells + reach, cols);
      const int j0 = std::max(j - reach, 0), j1 = std::min(j + kBlockCells + reach, rows);
      total += kBlockCells * kBlockCells *
               (sum[index(i1, j1)] - sum[index(i0, j1)] - sum[index(i1, j0)] + sum[index(i0, j0)]);
    }
  }
  return total;
}

// Cells of a grid of `cell`-meter cells over the map that the build would build: those whose
// centre is at most half a diagonal inside a solid (BuildVisibleSets skips the others).
double BuiltCells(const WallIndex& index, Vec2 origin, int cols, int rows, double cell) {
  const double rho = cell * std::numbers::sqrt2 / 2 + kNear;
  double built = 0;
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      built +=
          index.Clearance({origin.x + (col + 0.5) * cell, origin.y + (row + 0.5) * cell}) >= -rho;
    }
  }
  return built;
}

// The extent of the items (meters, the lower left and upper right corners of their bounding box).
struct Extent {
  Vec2 lo, hi;
};

Extent ItemExtent(const std::vector<WallIndex::Edge>& edges, const std::vector<Circle>& circles) {
  Extent x{{kInf, kInf}, {-kInf, -kInf}};
  const auto add = [&](double px, double py, double r) {
    x.lo = {std::min(x.lo.x, px - r), std::min(x.lo.y, py - r)};
    x.hi = {std::max(x.hi.x, px + r), std::max(x.hi.y, py + r)};
  };
  for (const WallIndex::Edge& g : edges) {
    add(g.a.x, g.a.y, 0);
    add(g.a.x + g.e.x, g.a.y + g.e.y, 0);
  }
  for (const Circle& c : circles) add(c.center.x, c.center.y, c.radius);
  return x;
}

// Whether a grid of `cell`-meter cells over the map is worth building: not too many cells, not
// too sparse a map for sets to pay (counting the cells over the items' extent: a map in a wide
// border of unknown, which the import makes solid, is as dense as without it), and an estimated
// build within budget. The automatic ladder (`ladder`) also counts kEstimatePerBuiltCell for each
// cell the build would build.
bool CellFits(const std::vector<WallIndex::Edge>& edges, const std::vector<Circle>& circles,
              const WallIndex& index, Vec2 origin, double width, double height,
              const Extent& extent, double cell, double range, bool ladder) {
  const double cols = std::ceil(width / cell), rows = std::ceil(height / cell);
  const double items = static_cast<double>(edges.size() + circles.size());
  // The grid's cells that the items' extent overlaps.
  const auto span = [&](double lo, double hi, double o, double n) {
    const double a = std::clamp(std::floor((lo - o) / cell), 0.0, n);
    const double b = std::clamp(std::ceil((hi - o) / cell), 0.0, n);
    return std::max(b - a, 1.0);
  };
  const double dense = span(extent.lo.x, extent.hi.x, origin.x, cols) *
                       span(extent.lo.y, extent.hi.y, origin.y, rows);
  if (cols * rows > kMaxCells || dense > std::max(kMinCellCap, kCellsPerItem * items)) {
    return false;
  }
  const int c = static_cast<int>(cols), r = static_cast<int>(rows);
  double estimate = EstimateWork(edges, circles, origin, cell, c, r, range);
  if (estimate > kMaxEstimate) return false;
  if (!ladder) return true;
  estimate += kEstimatePerBuiltCell * BuiltCells(index, origin, c, r, cell);
  return estimate <= kMaxLadderEstimate;
}

// Meters, the side of a visible-set cell: the configured one, or the smallest automatic cell
// (kMinAutoVisibleSetCell, then kCellLadderStep times larger up to kMaxAutoVisibleSetCell) whose
// grid fits (CellFits); 0 when none does. Decided up front, so that no map starts a build that
// runs out of budget: the sets of a big map get larger cells (their scans cast more), a sparse
// one smaller. A map imported from a grid of `resolution` meters (0: none) fine enough also tries
// the rungs below kMinAutoVisibleSetCell that keep kGridCellsPerVisibleSetCell grid cells: its
// sets are loose where single grid cells make its surfaces (measured, 0.18 m cells cut the sets of
// a 2 cm map by 18 % and of 5 cm maps by 4-5 %, for twice to seven times the build).
double ChooseCell(const WallIndexConfig& config, const std::vector<WallIndex::Edge>& edges,
                  const std::vector<Circle>& circles, const WallIndex& index, Vec2 origin,
                  double width, double height, double resolution) {
  const double range = config.visible_set_range;
  const Extent extent = ItemExtent(edges, circles);
  if (config.visible_set_cell > 0) {
    return CellFits(edges, circles, index, origin, width, height, extent, config.visible_set_cell,
                    range, false)
               ? config.visible_set_cell
               : 0.0;
  }
  double first = kMinAutoVisibleSetCell;
  const double finest = std::max(kMinGridVisibleSetCell, kGridCellsPerVisibleSetCell * resolution);
  while (resolution > 0 && first / kCellLadderStep >= finest * (1 - 1e-9)) first /= kCellLadderStep;
  for (double cell = first; cell <= kMaxAutoVisibleSetCell * (1 + 1e-9); cell *= kCellLadderStep) {
    if (CellFits(edges, circles, index, origin, width, height, extent, cell, range, true)) {
      return cell;
    }
  }
  return 0.0;
}

// The geometry of a grid of visible sets, for SplitCells.
struct SetGrid {
  Vec2 origin;      // meters, the lower left corner of cell 0
  int cols;         // cells per row
  double cell;      // meters, the side of a cell
  double range;     // meters, visible_set_range
  double min_side;  // meters, the smallest quarter
  int split_from;   // items, visible_set_split_from
  // Meters: only slots holding a point this far from every solid are split (the default
  // LiDAR's range_min: a scan from nearer than its range_min walks the tree, so a split slot
  // there serves none; on olin_ac109 four in five of the cells with large sets are such).
  double split_clearance;
  double simplify;  // meters, the import's simplification tolerance
};

// Whether a slot of `size` items, clearance bound `clearance` (meters) and `area` cells is worth
// splitting, its quarters expected to keep `ratio` of its set.
bool Splittable(const SetGrid& grid, std::size_t size, double ratio, float clearance, double area) {
  // No point of a slot is farther from the solids than its bound plus its diagonal: a slot
  // without one at split_clearance serves no scan of a LiDAR with that range_min.
  const double diagonal = grid.cell * std::sqrt(area) * std::numbers::sqrt2;
  return grid.split_from > 0 && size > static_cast<std::size_t>(grid.split_from) &&
         ratio <= 1.0 - kMinSplitGain && clearance + diagonal >= grid.split_clearance;
}

// What the import of a grid of `import`'s size and the first pass (`work`) left of kStartupWork.
std::size_t SplitBudget(std::size_t work, const ImportInfo& import) {
  const std::size_t used = work + kImportWorkPerGridCell *
                                      static_cast<std::size_t>(std::max(import.width, 0)) *
                                      static_cast<std::size_t>(std::max(import.height, 0));
  return used < kStartupWork ? kStartupWork - used : 0;
}

// The mean set size over the free slots that are not split, per unit area (`area` in cells).
double MeanSetSize(const std::vector<std::vector<std::int32_t>>& sets,
                   const std::vector<float>& clearance, const std::vector<std::int32_t>& split,
                   const std::vector<double>& area) {
  double items = 0, free_area = 0;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    if (split[k] >= 0 || !(clearance[k] > -std::numeric_limits<float>::infinity())) continue;
    items += area[k] * static_cast<double>(sets[k].size());
    free_area += area[k];
  }
  return free_area > 0 ? items / free_area : 0.0;
}

// Splits the cells of `sets` whose sets hold more than grid.split_from items into quarters within
// `budget` work: a split slot's set is emptied, its `split` entry names the first of its four
// quarters (lower left, lower right, upper left, upper right), appended to `sets`, `clearance` and
// `split` (filled with -1 for the cells). Returns the mean set size over the free slots, per unit
// area.
double SplitCells(const WallIndex& index, const Links& links, const SetGrid& grid, int threads,
                  std::size_t budget, std::vector<double> ratio,
                  std::vector<std::vector<std::int32_t>>& sets, std::vector<float>& clearance,
                  std::vector<std::int32_t>& split) {
  const auto cells = static_cast<std::int32_t>(sets.size());
  split.assign(cells, -1);
  std::vector<Vec2> centres(cells);
  for (std::int32_t k = 0; k < cells; ++k) {
    const int col = k % grid.cols, row = k / grid.cols;
    centres[k] = {grid.origin.x + (col + 0.5) * grid.cell, grid.origin.y + (row + 0.5) * grid.cell};
  }
  std::vector<double> area(cells, 1.0);  // in whole cells
  std::vector<std::int32_t> candidates;
  // A slot is worth splitting when its set is large and its quarters are expected to hold
  // noticeably fewer items (the ratio predicts a quarter's set over its parent's).
  const auto large = [&](std::size_t slot) {
    return Splittable(grid, sets[slot].size(), ratio[slot], clearance[slot], area[slot]);
  };
  const auto cost = [&](std::size_t slot) { return 4 * (kBins + 2 * sets[slot].size()); };
  for (std::int32_t k = 0; k < cells; ++k) {
    if (large(k)) candidates.push_back(k);
  }
  double side = grid.cell;
  for (int level = 1; level <= kMaxSplitLevels && !candidates.empty(); ++level) {
    side *= 0.5;
    if (side < grid.min_side) break;
    // Largest sets first (then by slot), so that the choice does not depend on threads. (First
    // by the expected gain per unit of work was worse on both maps that split most: the
    // prediction from the blocks is rough.)
    std::stable_sort(candidates.begin(), candidates.end(), [&](std::int32_t a, std::int32_t b) {
      return sets[a].size() > sets[b].size();
    });
    std::vector<std::int32_t> parents;
    for (const std::int32_t k : candidates) {
      if (cost(k) > budget) continue;
      budget -= cost(k);
      parents.push_back(k);
    }
    if (parents.empty()) break;
    std::sort(parents.begin(), parents.end());
    const auto first = static_cast<std::int32_t>(sets.size());
    const std::size_t children = 4 * parents.size(), slots = sets.size() + children;
    sets.resize(slots);
    clearance.resize(slots, -std::numeric_limits<float>::infinity());
    split.resize(slots, -1);
    centres.resize(slots);
    area.resize(slots);
    ratio.resize(slots, 1.0);
    for (std::size_t n = 0; n < children; ++n) {
      const std::int32_t k = parents[n / 4];
      const int q = static_cast<int>(n % 4);
      split[k] = first + static_cast<std::int32_t>(n - q);
      centres[first + n] = {centres[k].x + ((q & 1) ? 0.5 : -0.5) * side,
                            centres[k].y + ((q & 2) ? 0.5 : -0.5) * side};
      area[first + n] = 0.25 * area[k];
    }
    const double rho = side * std::numbers::sqrt2 / 2 + kNear;
    std::atomic<std::size_t> next{0};
    OnThreads(static_cast<int>(std::min<std::size_t>(threads, children)), [&](int) {
      CellBuilder builder(index, links, rho, grid.range);
      for (std::size_t n = next++; n < children; n = next++) {
        const std::size_t c = first + n;
        const double free = index.Clearance(centres[c]);
        if (free < -rho) continue;  // inside a solid
        clearance[c] = static_cast<float>(free - rho - grid.simplify);
        builder.Build(centres[c], sets[c], &sets[parents[n / 4]], true);
      }
    });
    candidates.clear();
    for (const std::int32_t k : parents) {
      const double parent = static_cast<double>(std::max<std::size_t>(sets[k].size(), 1));
      std::vector<std::int32_t>().swap(sets[k]);
      for (std::int32_t c = split[k]; c < split[k] + 4; ++c) {
        // A quarter's next halving is expected to shrink its set as this one did.
        ratio[c] = static_cast<double>(sets[c].size()) / parent;
        if (large(c)) candidates.push_back(c);
      }
    }
  }
  return MeanSetSize(sets, clearance, split, area);
}

// Per cell, the share of its set that a quarter is expected to keep: a cell's set over its
// block's spans two halvings of the side, so the square root of that share (a room whose cells
// see all of it: about 1).
std::vector<double> BlockRatios(const std::vector<std::vector<std::int32_t>>& sets,
                                const std::vector<std::vector<std::int32_t>>& pools,
                                const std::vector<char>& pooled, int cols) {
  const int block_cols = (cols + kBlockCells - 1) / kBlockCells;
  std::vector<double> ratio(sets.size(), 1.0);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::size_t row = k / cols, col = k % cols;
    const std::size_t b = row / kBlockCells * block_cols + col / kBlockCells;
    if (pooled[b] && !pools[b].empty()) {
      ratio[k] =
          std::sqrt(static_cast<double>(sets[k].size()) / static_cast<double>(pools[b].size()));
    }
  }
  return ratio;
}

// Concatenates `sets` into a CSR list (`start` of one more entry than sets); returns the size of
// the largest.
int Flatten(const std::vector<std::vector<std::int32_t>>& sets, std::vector<std::int32_t>& start,
            std::vector<std::int32_t>& items) {
  int largest = 0;
  start.assign(1, 0);
  for (const auto& s : sets) {
    items.insert(items.end(), s.begin(), s.end());
    largest = std::max(largest, static_cast<int>(s.size()));
    start.push_back(static_cast<std::int32_t>(items.size()));
  }
  return largest;
}

}  // namespace

void WallIndex::BuildVisibleSets(const WallIndexConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  const double items = static_cast<double>(edges_.size() + map_.circles.size());
  if (config.visible_sets_from <= 0 || items < config.visible_sets_from) return;
  const double width = map_.upper.x - map_.lower.x, height = map_.upper.y - map_.lower.y;
  const double cell = ChooseCell(config, edges_, map_.circles, *this, map_.lower, width, height,
                                 map_.import.resolution);
  // No grid fits: the tree serves every scan.
  if (cell <= 0) return;
  const double cols = std::ceil(width / cell), rows = std::ceil(height / cell);
  set_cell_ = cell;
  set_range_ = config.visible_set_range;
  set_origin_ = map_.lower;
  set_cols_ = std::max(1, static_cast<int>(cols));
  set_rows_ = std::max(1, static_cast<int>(rows));
  const int cells = set_cols_ * set_rows_;
  const double rho = set_cell_ * std::numbers::sqrt2 / 2 + kNear;
  const Links links = LinkEdges(edges_);
  std::vector<std::vector<std::int32_t>> sets(cells);
  set_clearance_.assign(cells, -std::numeric_limits<float>::infinity());
  std::atomic<int> next{0};
  std::atomic<std::size_t> entries{0}, work{0};
  const int threads = config.build_threads > 0
                          ? config.build_threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // First the sets of blocks of kBlockCells x kBlockCells cells; then each cell's. A cell's
  // occluders are still every surface within range (occlusion from a subset is looser: 8 % more
  // items on a 20 m building), but only its block's set needs testing against them.
  const int block_cols = (set_cols_ + kBlockCells - 1) / kBlockCells;
  const int block_rows = (set_rows_ + kBlockCells - 1) / kBlockCells;
  const int blocks = block_cols * block_rows;
  const double block = set_cell_ * kBlockCells;
  std::vector<std::vector<std::int32_t>> pools(blocks);
  std::vector<char> pooled(blocks, 0);
  OnThreads(std::min(threads, blocks), [&](int) {
    CellBuilder builder(*this, links, block * std::numbers::sqrt2 / 2 + kNear, set_range_);
    for (int k = next++; k < blocks && work < kMaxWork; k = next++) {
      const int col = k % block_cols, row = k / block_cols;
      const Vec2 o{set_origin_.x + (col + 0.5) * block, set_origin_.y + (row + 0.5) * block};
      if (Clearance(o) < -block * std::numbers::sqrt2 / 2) continue;  // all inside a solid
      work += builder.Build(o, pools[k]);
      pooled[k] = 1;
    }
  });
  next = 0;
  OnThreads(std::min(threads, cells), [&](int) {
    CellBuilder builder(*this, links, rho, set_range_);
    for (int k = next++; k < cells && entries < kMaxEntries && work < kMaxWork; k = next++) {
      const int col = k % set_cols_, row = k / set_cols_;
      const Vec2 o{set_origin_.x + (col + 0.5) * set_cell_,
                   set_origin_.y + (row + 0.5) * set_cell_};
      const double clearance = Clearance(o);
      if (clearance < -rho) continue;  // inside a solid: no point of the cell is free
      // A simplified boundary strays up to `simplify` from the solids: less clearance to it.
      set_clearance_[k] = static_cast<float>(clearance - rho - map_.import.simplify);
      const int b = row / kBlockCells * block_cols + col / kBlockCells;
      work += builder.Build(o, sets[k], pooled[b] ? &pools[b] : nullptr);
      entries += sets[k].size();
    }
  });
  if (entries >= kMaxEntries || work >= kMaxWork) {
    // Too big to be worth it: the tree walk serves every scan.
    set_clearance_.clear();
    set_range_ = 0;
    set_cols_ = set_rows_ = 0;
    return;
  }
  const SetGrid grid{set_origin_,
                     set_cols_,
                     set_cell_,
                     set_range_,
                     std::max(kMinSplitSide, map_.import.resolution),
                     config.visible_set_split_from,
                     LidarConfig{}.range_min,
                     map_.import.simplify};
  mean_set_size_ =
      SplitCells(*this, links, grid, threads, SplitBudget(work, map_.import),
                 BlockRatios(sets, pools, pooled, set_cols_), sets, set_clearance_, set_split_);
  max_set_size_ = Flatten(sets, set_start_, set_items_);
  set_build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool WallIndex::VisibleFrom(Vec2 p, double range_min, const std::int32_t*& first,
                            const std::int32_t*& last) const {
  if (set_start_.empty()) return false;
  const double fx = (p.x - set_origin_.x) / set_cell_, fy = (p.y - set_origin_.y) / set_cell_;
  if (!(fx >= 0 && fy >= 0 && fx < set_cols_ && fy < set_rows_)) return false;
  const int col = static_cast<int>(fx), row = static_cast<int>(fy);
  int k = row * set_cols_ + col;
  // Down the split cells to the quarter holding p; (cx, cy) its centre, `side` its side, in cells.
  double cx = col + 0.5, cy = row + 0.5, side = 1.0;
  while (set_split_[k] >= 0) {
    const int qx = fx >= cx ? 1 : 0, qy = fy >= cy ? 1 : 0;
    side *= 0.5;
    cx += (qx - 0.5) * side;
    cy += (qy - 0.5) * side;
    k = set_split_[k] + 2 * qy + qx;
  }
  if (set_clearance_[k] < range_min) {
    // The cell's bound holds for its farthest point. Clearance is 1-Lipschitz, so at p it is at
    // least the centre's less p's distance from the centre: a point near the centre passes
    // without computing its own (on a map with narrow passages, 3 % of a scan's instructions).
    const double rho = side * set_cell_ * std::numbers::sqrt2 / 2 + kNear;
    const double dx = fx - cx, dy = fy - cy;
    const double from_centre = std::sqrt(dx * dx + dy * dy) * set_cell_;
    if (set_clearance_[k] + rho - from_centre < range_min &&
        Clearance(p) - map_.import.simplify < range_min) {
      return false;
    }
  }
  first = set_items_.data() + set_start_[k];
  last = set_items_.data() + set_start_[k + 1];
  return true;
}

}  // namespace wallfollow
