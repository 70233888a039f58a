#pragma once

#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>
#include <wallfollow/map.hpp>
#include <wallfollow/rng.hpp>
#include <wallfollow/wall_index.hpp>

namespace wallfollow {

// What a beam without a return reads. Real drivers differ: most report +infinity (REP 117), some 0.
enum class DropoutValue { kInfinity, kZero };
DropoutValue ParseDropoutValue(const std::string& name);  // throws InputError("", expectation)
const char* DropoutValueName(DropoutValue v);

// The simulated 2D LiDAR, in ROS LaserScan conventions: beam i points at angle_min + i *
// angle_increment in the robot frame (x forward, y left, counter-clockwise positive).
struct LidarConfig {
  int num_beams = 360;                                   // beams per scan
  double angle_min = 0.0;                                // radians, beam 0 (straight ahead)
  double angle_increment = std::numbers::pi / 180.0;     // radians between beams
  double range_min = 0.2;                                // meters; nearer surfaces are not seen
  double range_max = 10.0;                               // meters; no return reads +infinity
  double noise_stddev = 0.0;                             // meters, Gaussian range noise (0: off)
  double dropout = 0.0;                                  // probability that a beam has no return
  DropoutValue dropout_value = DropoutValue::kInfinity;  // what a dropped beam reads
};

struct LidarCaster;  // one scan's view of a Lidar (src/core/lidar_caster.hpp)

// Casts every beam of a scan against a WallIndex. Each environment owns one Lidar (it keeps a
// little scratch state); the WallIndex is shared read-only.
//
// On a map of at most 64 items, and from a cell with a potentially visible set (see
// WallIndex::VisibleFrom), a scan casts that list in two passes: several surfaces at a time into a
// scratch table (robot-frame kernel inputs and padded beam window), then each surface against
// eight beams at a time from its window's first beam, with no per-surface branch. Elsewhere it
// walks the index's tree front to back (nearer child first), skipping a node when every beam of
// its window already has a return nearer than the node's box or the box is beyond range_max.
// A map without visible sets of up to a thousand items is cast as one list instead (the walk
// costs more there). Either way the work follows what the sensor can see, not the map's size. A
// small map's surfaces are prepared four at a time in double precision, so its scans never change;
// a bigger map's eight at a time in single precision (WallIndex::float_edges, when it has them),
// and its tree walk computes each surface the same way, so that both give the same ranges bit for
// bit.
class Lidar {
 public:
  // `index` must outlive the Lidar.
  Lidar(const WallIndex& index, const LidarConfig& config);

  const LidarConfig& config() const { return config_; }

  // Which cast this Lidar's scans take on its map, chosen at construction from the map's size and
  // index, never after work: "whole list" (at most 64 items), "visible sets" (the cell's set; a
  // pose off the set grid or nearer than range_min to a solid walks the tree), "list" (no sets,
  // at most WallIndex::list_cast_up_to items) or "tree".
  const char* path() const { return path_; }

  // Writes num_beams ranges (meters; +infinity for no return) for a sensor at `pose` into `out`.
  // `noise` is used only when noise_stddev > 0 or dropout > 0. Allocation-free.
  void Scan(const Pose& pose, std::span<float> out, Rng* noise = nullptr);

  // Writes the ranges of a scan that sees only `items` (ascending, numbered as in
  // WallIndex::items()), cast exactly as Scan casts them, without noise. For benchmarks: given
  // the items a scan hits, it measures a caster that knew them in advance. Allocation-free.
  void ScanOnly(const Pose& pose, std::span<const std::int32_t> items, std::span<float> out);

  // Work counters of the last Scan or ScanOnly, for benchmarks.
  struct Work {
    int nodes = 0;   // tree nodes whose window was tested
    int items = 0;   // surfaces and circles cast
    int groups = 0;  // groups of 8 beams the kernels tested
  };
  const Work& last_work() const { return work_; }

 private:
  friend struct LidarCaster;  // the cast itself (src/core/lidar_caster.hpp)
  // Clears the scan buffer and the work counters, and returns the cast's view of the tables
  // and `pose` (src/core/lidar.cpp).
  LidarCaster Caster(const Pose& pose);
  // Range noise (a ziggurat normal), then dropout (geometric gaps between dropped beams),
  // from `noise`.
  void AddNoise(float* out, Rng& noise) const;

  static constexpr int kGroup = 8;  // beams per vector group

  const WallIndex& index_;
  LidarConfig config_;
  const char* path_ = "tree";
  double inv_increment_ = 0;
  double period_ = 0;             // beams per full turn (2 pi / angle_increment)
  double pad_ = 0;                // beams of padding around each computed window
  std::vector<float> cos_, sin_;  // beam directions, robot frame, padded to whole groups
  std::vector<float> buffer_;     // the scan being cast, padded to whole groups
  struct Pending {
    std::int32_t node;
    float distance;  // meters from the sensor to the node's box
  };
  std::vector<Pending> stack_;       // the walk's stack, sized once from the tree's depth
  std::vector<std::int32_t> whole_;  // a small map's items, cast without the tree
  // A mid-sized map's items when it has no visible sets: cast as one list (in single precision
  // when the map has float_edges, as its tree walk would be), which costs a third of the walk.
  std::vector<std::int32_t> all_;
  // The scratch table of the list and visible-set casts (src/core/lidar.cpp), rows_cap_ rows.
  int rows_cap_ = 0;
  std::vector<float> rows_f_;
  std::vector<std::int32_t> rows_i_;
  Work work_;
};

// atan2 in [0, 2 pi) from a 257-knot table over the quadrant (max error about 1e-5 rad): one
// division and one interpolation. atan2(0, 0) = 0. What the caster uses for beam windows.
double TableAtan2(double y, double x);

// The element type of a GCC/Clang vector extension type; a scalar type is its own.
template <typename V>
struct VectorElement {
  using type = V;
};
template <typename V>
requires requires(V v) { v[0]; }
struct VectorElement<V> {
  using type = std::remove_cvref_t<decltype(std::declval<V>()[0])>;
};

// Fast branch-free atan2 (max error about 1e-5 rad); atan2(0, 0) = 0. A template so that the
// caster runs the same polynomial on vectors (GCC/Clang vector extensions, of float or double);
// the result goes out by reference, as returning a vector would depend on the target's vector ABI.
template <typename V>
inline void FastAtan2Into(const V& y, const V& x, V& out) {
  using E = typename VectorElement<V>::type;
  constexpr E kZero = 0, kOne = 1, kPi = std::numbers::pi_v<E>;
  const V ax = x < kZero ? -x : x, ay = y < kZero ? -y : y;
  const V mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  const V a = mn / (mx > kZero ? mx : V{} + kOne);
  const V s = a * a;
  // Minimax polynomial for atan on [0, 1], by Estrin's scheme: a shorter dependency chain than
  // Horner's, so that the windows of eight surfaces overlap the kernels better.
  const V s2 = s * s, s4 = s2 * s2;
  const V p01 = E(-0.3332985605) + E(0.1994653599) * s;
  const V p23 = E(-0.1390853351) + E(0.0964200441) * s;
  const V p46 = E(-0.0559098861) + E(0.0218612288) * s + E(-0.0040540580) * s2;
  V r = (a * s) * ((p01 + s2 * p23) + s4 * p46) + a;
  r = ay > ax ? kPi / 2 - r : r;
  r = x < kZero ? kPi - r : r;
  out = y < kZero ? -r : r;
}

inline double FastAtan2(double y, double x) {
  double r;
  FastAtan2Into(y, x, r);
  return r;
}

}  // namespace wallfollow
