#pragma once

#include <cstdint>
#include <vector>
#include <wallfollow/map.hpp>

namespace wallfollow {

struct BoxFrame;  // a box with its rotation computed once (private, src/core/box_frame.hpp)

// The automatic visible-set cell (WallIndexConfig::visible_set_cell = 0): the smallest of
// kMinAutoVisibleSetCell, then sqrt(2) times larger up to kMaxAutoVisibleSetCell, whose grid's
// estimated build fits a budget and keeps within 64 cells per item (a 20 m x 20 m SLAM map at
// 5 cm gets 0.25 m, a 60 m building 0.35 m, a 100 m one 1 m). A map imported from a grid finer
// than kMinAutoVisibleSetCell / kGridCellsPerVisibleSetCell also tries the rungs below, down to
// kMinGridVisibleSetCell and not below that many grid cells (a 2 cm map gets 0.18 m). Smaller
// cells see fewer items (a faster scan) but take longer to build.
constexpr double kMinAutoVisibleSetCell = 0.25;    // meters
constexpr double kMinGridVisibleSetCell = 0.125;   // meters
constexpr double kGridCellsPerVisibleSetCell = 8;  // grid cells per side of the smallest cell
constexpr double kMaxAutoVisibleSetCell = 2.0;     // meters

// Maps whose surfaces all lie within this many meters of the map's centre (on each axis) also get
// their surfaces in single precision (WallIndex::float_edges), which the caster reads on maps too
// big to cast whole: a float's rounding there is at most 1.9e-6 m (half its spacing at 64 m).
constexpr double kFloatFrameExtent = 64.0;  // meters

// Tuning of the spatial index built once per map.
struct WallIndexConfig {
  int leaf_size = 4;              // surfaces and circles per leaf of the LiDAR's tree, at most
  double clearance_margin = 1.0;  // meters, distance up to which Clearance() is exact
  // Potentially visible sets (see WallIndex::VisibleFrom), built for maps of at least
  // `visible_sets_from` surfaces and circles; 0 turns them off.
  int visible_sets_from = 65;  // surfaces and circles
  // Meters, side of a cell of the visible-set grid; 0: automatic, the smallest cell from
  // kMinAutoVisibleSetCell to kMaxAutoVisibleSetCell whose build fits the budget.
  double visible_set_cell = 0.0;
  double visible_set_range = 10.0;  // meters, the longest LiDAR range the sets serve
  int build_threads = 0;            // threads for building the sets; 0: all cores
  // Surfaces and circles: a map without visible sets of at most this many is cast as one list of
  // all its items instead of by the tree walk (the same ranges bit for bit; the walk costs more
  // there, see src/core/lidar.cpp); 0: always the walk.
  int list_cast_up_to = 1024;
  // Items: a visible-set cell whose set holds more is split in four, and a quarter that still
  // does again, within a build budget (see src/core/visible_sets.cpp); 0: never.
  int visible_set_split_from = 100;
};

// Box tests VisibleSurfaces spends on finding hidden surfaces by default (about 0.2 s).
constexpr std::int64_t kMaxHiddenSurfaceTests = 32'000'000;

// The surfaces a ray from free space can meet: the map's surfaces without those inside another
// box, with collinear touching pieces merged (a wall drawn in many pieces casts as one). After
// `max_tests` box tests the remaining surfaces are kept as they are: a hidden surface only costs
// casting work (no ray from free space reaches it first), so a map whose boxes pile up in one
// place loads in bounded time instead of testing every surface against every box.
std::vector<Surface> VisibleSurfaces(const Map& map,
                                     std::int64_t max_tests = kMaxHiddenSurfaceTests);

// The static geometry of a Map arranged for fast queries, built once and shared read-only by every
// environment on that map. It answers two questions fast: which surfaces and circles a ray can
// meet (a bounding-volume tree the LiDAR walks front to back) and how far a point is from the
// nearest solid (a uniform grid, for collisions).
class WallIndex {
 public:
  // One surface, with the derived quantities the caster needs. Free space is on the left of a -> b.
  struct Edge {
    Vec2 a;                 // meters
    Vec2 e;                 // meters, b - a
    double inv_length = 0;  // 1/meters
  };

  // `map` must outlive the index.
  explicit WallIndex(const Map& map, WallIndexConfig config = {});
  ~WallIndex();
  WallIndex(const WallIndex&) = delete;
  WallIndex& operator=(const WallIndex&) = delete;

  // One surface in single precision, its start relative to float_origin().
  struct FloatEdge {
    float ax, ay;  // meters, a - float_origin()
    float ex, ey;  // meters, b - a
  };

  // One node of the tree: an axis-aligned box (rounded outwards to float) around its items. A
  // leaf (count > 0) holds items()[first, first + count); an inner node (count == 0) has its two
  // children at nodes()[first] and nodes()[first + 1]. Node 0 is the root.
  struct Node {
    float lo_x, lo_y, hi_x, hi_y;  // meters
    std::int32_t first;
    std::int32_t count;
  };

  const Map& map() const { return map_; }
  const std::vector<Edge>& edges() const { return edges_; }
  // edges() in single precision, in the same order; empty when some surface lies more than
  // kFloatFrameExtent from float_origin() on an axis.
  const std::vector<FloatEdge>& float_edges() const { return float_edges_; }
  Vec2 float_origin() const { return float_origin_; }  // meters, the centre of the map's bounds
  const std::vector<Node>& nodes() const { return nodes_; }
  // Leaf items: surfaces are indices >= 0 into edges(), circles are ~index (< 0) into
  // map().circles.
  const std::vector<std::int32_t>& items() const { return items_; }
  // Every item once, numbered as items() and ascending: the circles, then the surfaces.
  std::vector<std::int32_t> AllItems() const;
  int depth() const { return depth_; }  // levels of the tree, the root alone being 1

  // Bytes held by the index's own tables (not counting the Map).
  std::size_t MemoryBytes() const;

  // The potentially visible set of the grid cell holding `p` (or of the quarter holding it, where
  // a cell with a large set was split): every surface or circle (items() encoding) that can be
  // the first return of a beam of at most visible_set_range() meters from any point of the cell
  // whose clearance is at least `range_min`. Conservative by construction
  // (see docs/internals.md "Big maps"), so a scan cast against it equals the full tree walk bit
  // for bit. Sorted: circles (negative) first, then surfaces in memory order. Returns false when
  // there is none for `p` (sets off, `p` off the grid, or `p` nearer than `range_min` to a solid);
  // then `first` and `last` are left alone.
  bool VisibleFrom(Vec2 p, double range_min, const std::int32_t*& first,
                   const std::int32_t*& last) const;
  bool has_visible_sets() const { return !set_start_.empty(); }
  double visible_set_range() const { return set_range_; }  // meters
  int visible_set_cells() const { return set_cols_ * set_rows_; }
  double visible_set_cell() const { return set_cell_; }        // meters, the side of a cell
  double visible_set_build_s() const { return set_build_s_; }  // seconds it took to build them
  // Mean set size over the free cells, per unit area (a split cell's quarters weigh a quarter).
  double MeanVisibleSetSize() const { return mean_set_size_; }
  int max_visible_set_size() const { return max_set_size_; }  // entries of the largest set

  // Signed distance from `p` to the nearest solid, meters (negative inside). Exact when it is
  // below `clearance_margin`; otherwise some value >= the margin.
  double Clearance(Vec2 p) const;
  double clearance_margin() const { return margin_; }       // meters
  int list_cast_up_to() const { return list_cast_up_to_; }  // WallIndexConfig's, items
  // True when Clearance(p) is known to be below `clearance` (meters) from a bound stored per
  // cell of the clearance grid, without computing it; false says nothing. A cheap first test
  // for rejection sampling on maps with little free space.
  bool ClearanceBelow(Vec2 p, double clearance) const;
  // True when Clearance(p) is known to be at least `clearance` (meters) from a bound stored per
  // cell of the clearance grid, without computing it; false says nothing. A cheap first test
  // for collisions away from the walls.
  bool ClearanceAtLeast(Vec2 p, double clearance) const;
  // Whether Clearance(p) < `clearance` (meters), as `!ClearanceAtLeast(p, clearance) &&
  // (ClearanceBelow(p, clearance) || Clearance(p) < clearance)` decides it, with one look-up of
  // the cell for all three: the collision test, and a random spawn's.
  bool ClearanceLess(Vec2 p, double clearance) const;
  // The clearance cells that ClearanceBelow(., clearance) does not rule out, ascending: every
  // point of the grid with a clearance of at least `clearance` lies in one of them.
  std::vector<std::int32_t> CellsNotBelow(double clearance) const;
  // The lower left corner of clearance cell `k` and the side of every cell, meters.
  Vec2 ClearanceCellCorner(std::int32_t k) const;
  double clearance_cell() const { return solid_cell_; }

 private:
  // Builds the visible sets (src/core/visible_sets.cpp).
  void BuildVisibleSets(const WallIndexConfig& config);
  // Keeps in each clearance cell only the solids that can be nearest to one of its points, and
  // records an upper bound on the clearance of its points (solid_upper_).
  void PruneClearanceLists();
  // The signed distance from `p` to solid `id` (a box >= 0, a circle ~index), meters.
  double SolidDistance(std::int32_t id, Vec2 p) const;
  int SolidCell(Vec2 p) const;                  // the clearance cell holding p, or -1 off the grid
  double ClearanceInCell(int k, Vec2 p) const;  // Clearance(p) for k = SolidCell(p)

  const Map& map_;
  std::vector<Edge> edges_;
  std::vector<FloatEdge> float_edges_;
  Vec2 float_origin_;
  std::vector<Node> nodes_;
  std::vector<std::int32_t> items_;
  int depth_ = 1;
  std::vector<BoxFrame> box_frames_;  // map().boxes with their rotations, for Clearance()
  // The clearance grid: solids (boxes >= 0, circles ~index) near each cell.
  double margin_ = 1.0;
  int list_cast_up_to_ = 0;
  double solid_cell_ = 1.0;
  Vec2 solid_origin_;
  int solid_cols_ = 1, solid_rows_ = 1;
  std::vector<std::int32_t> solid_start_, solid_items_;
  std::vector<float> solid_upper_;  // meters, per cell; +infinity: at least the margin
  std::vector<float> solid_lower_;  // meters, per cell: Clearance() of its points is at least this
  // The visible sets: a grid of cells, then the quarters of split cells, each slot with a CSR
  // list of items, a lower bound on the clearance of its points (meters; -infinity where the
  // slot lies inside a solid) and the first of its four quarters (-1: not split).
  double set_cell_ = 0.5, set_range_ = 0.0, set_build_s_ = 0.0;
  int max_set_size_ = 0;
  Vec2 set_origin_;
  int set_cols_ = 0, set_rows_ = 0;
  std::vector<std::int32_t> set_start_;
  std::vector<std::int32_t> set_items_;
  std::vector<float> set_clearance_;
  std::vector<std::int32_t> set_split_;
  double mean_set_size_ = 0;  // items, MeanVisibleSetSize
};

}  // namespace wallfollow
