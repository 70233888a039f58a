#pragma once

#include <cstdint>
#include <vector>
#include <wallfollow/map.hpp>

namespace wallfollow {

// Tuning of the spatial index built once per map.
struct WallIndexConfig {
  double cell_size = 0.0;         // meters; 0 picks one from the map (about 4 surfaces per cell)
  double clearance_margin = 1.0;  // meters, distance up to which Clearance() is exact
};

// The surfaces a ray from free space can meet: the map's surfaces without those inside another
// box, with collinear touching pieces merged (a wall drawn in many pieces casts as one).
std::vector<Surface> VisibleSurfaces(const Map& map);

// A uniform grid over a Map's static geometry, built once and shared read-only by every
// environment on that map. It answers two questions fast: which surfaces and circles lie in a grid
// cell (for the LiDAR caster) and how far a point is from the nearest solid (for collisions).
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

  const Map& map() const { return map_; }
  const std::vector<Edge>& edges() const { return edges_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double cell_size() const { return cell_; }
  Vec2 origin() const { return origin_; }

  // Cell coordinates of `p`, clamped to the grid.
  int CellX(double x) const;
  int CellY(double y) const;

  // Items in cell (cx, cy): surfaces are indices >= 0 into edges(), circles are ~index (< 0).
  const std::int32_t* CellBegin(int cx, int cy) const {
    return &items_[cell_start_[cy * cols_ + cx]];
  }
  const std::int32_t* CellEnd(int cx, int cy) const {
    return &items_[cell_start_[cy * cols_ + cx + 1]];
  }

  // Signed distance from `p` to the nearest solid, meters (negative inside). Exact when it is
  // below `clearance_margin`; otherwise some value >= the margin.
  double Clearance(Vec2 p) const;
  double clearance_margin() const { return margin_; }  // meters

 private:
  const Map& map_;
  std::vector<Edge> edges_;
  double cell_ = 1.0;
  Vec2 origin_;
  int cols_ = 1, rows_ = 1;
  std::vector<std::int32_t> cell_start_, items_;
  // A box with its rotation precomputed, for Clearance().
  struct BoxFrame {
    double cx, cy, cos, sin, half_length, half_width;
  };
  std::vector<BoxFrame> box_frames_;
  // The clearance grid: solids (boxes >= 0, circles ~index) near each cell.
  double margin_ = 1.0;
  double solid_cell_ = 1.0;
  Vec2 solid_origin_;
  int solid_cols_ = 1, solid_rows_ = 1;
  std::vector<std::int32_t> solid_start_, solid_items_;
};

}  // namespace wallfollow
