#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <wallfollow/error.hpp>
#include <wallfollow/lidar.hpp>

namespace wallfollow {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Angular padding, in beams, around an item's computed interval; covers TableAtan2's error. Beams
// outside the item are rejected by the exact test.
constexpr double kBeamPad = 0.05;
constexpr float kNoReturn = std::numeric_limits<float>::infinity();
constexpr int kLanes = 8;  // beams per group; Lidar::kGroup

// TableAtan2's table: the angle within a quadrant against the "diamond" coordinate
// D = |y| / (|x| + |y|) (for the first quadrant), at kAngleBins + 1 knots, with the slope to the
// next knot.
constexpr int kAngleBins = 256;
struct Knot {
  double angle, slope;
};
const std::array<Knot, kAngleBins + 1> kAngleTable = [] {
  std::array<Knot, kAngleBins + 1> t{};
  for (int k = 0; k <= kAngleBins; ++k) {
    const double d = static_cast<double>(k) / kAngleBins;
    t[k].angle = std::atan2(d, 1.0 - d);
  }
  for (int k = 0; k < kAngleBins; ++k) t[k].slope = t[k + 1].angle - t[k].angle;
  return t;
}();

}  // namespace

namespace {

inline double TableAngle(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y), sum = ax + ay;
  if (sum == 0.0) return 0.0;
  // The quadrant, counter-clockwise from +x, and the coordinate measured within it.
  const bool upper = y >= 0.0;
  const bool first = upper ? x > 0.0 : x < 0.0;
  const double base = (upper ? 0.0 : std::numbers::pi) + (first ? 0.0 : std::numbers::pi / 2);
  const double f = (first ? ay : ax) / sum * kAngleBins;
  const int k = std::min(static_cast<int>(f), kAngleBins - 1);
  const Knot& knot = kAngleTable[k];
  return base + knot.angle + (f - k) * knot.slope;
}

}  // namespace

double TableAtan2(double y, double x) { return TableAngle(y, x); }

Lidar::Lidar(const WallIndex& index, const LidarConfig& config) : index_(index), config_(config) {
  assert(config.num_beams > 0 && config.angle_increment > 0);
  inv_increment_ = 1.0 / config.angle_increment;
  period_ = kTwoPi * inv_increment_;
  for (int i = 0; i < config.num_beams; ++i) {
    const double a = config.angle_min + i * config.angle_increment;
    cos_.push_back(static_cast<float>(std::cos(a)));
    sin_.push_back(static_cast<float>(std::sin(a)));
  }
  // Whole groups: the padding beams have no direction (they never hit) and read 0, so that they
  // never raise a group's largest range.
  static_assert(kLanes == kGroup);
  const int groups = (config.num_beams + kGroup - 1) / kGroup;
  cos_.resize(static_cast<size_t>(groups) * kGroup, 0.0f);
  sin_.resize(static_cast<size_t>(groups) * kGroup, 0.0f);
  buffer_.assign(static_cast<size_t>(groups) * kGroup, 0.0f);
  group_max_.assign(groups, kNoReturn);
  stack_.resize(static_cast<size_t>(index.depth()) + 2);
}

namespace {

// floor and ceil to int without libm (SSE2 has no rounding instruction).
inline int FloorInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i ? 1 : 0);
}
inline int CeilInt(double x) {
  const int i = static_cast<int>(x);
  return i + (x > i ? 1 : 0);
}

}  // namespace

template <typename Fn>
void Lidar::ForBeamRanges(double lo, double hi, Fn&& fn) const {
  const int n = config_.num_beams;
  // Beam coordinates of the interval, with lo shifted into [0, period).
  double f = (lo - config_.angle_min) * inv_increment_;
  while (f < 0.0) f += period_;
  while (f >= period_) f -= period_;
  const double g = f + (hi - lo) * inv_increment_;
  int i0 = CeilInt(f - kBeamPad), i1 = std::min(FloorInt(g + kBeamPad), n - 1);
  if (i0 < 0) {
    // The padding reaches below beam 0: those beams sit one period up.
    const int w0 = CeilInt(f - kBeamPad + period_);
    if (w0 < n) fn(w0, n);
    i0 = 0;
  }
  if (i0 <= i1) fn(i0, i1 + 1);
  if (g + kBeamPad >= period_) {
    // Past angle_min + 2 pi the interval continues at beam 0.
    const int w1 = std::min(FloorInt(g + kBeamPad - period_), n - 1);
    if (w1 >= 0) fn(0, w1 + 1);
  }
}

namespace {

// Eight beams at a time, with GCC/Clang vector extensions (two SSE registers or one AVX one).
using Float8 = float __attribute__((vector_size(32)));

// Vectors go by reference: passing them by value would depend on the target's vector ABI.
inline void Load8(const float* p, Float8& v) { std::memcpy(&v, p, sizeof v); }

inline void Store8(float* p, const Float8& v) { std::memcpy(p, &v, sizeof v); }

inline float Max8(const Float8& in) {
  Float8 v = in;
  // A tree of maxima: halves, quarters, pairs.
  v = v > __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3)
          ? v
          : __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3);
  v = v > __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5)
          ? v
          : __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5);
  return std::max(v[0], v[1]);
}

// Groups [g0, g1) of kLanes beams against one edge, in the robot frame: the edge starts at
// (ax, ay) and runs along (ex, ey); cross = ax * ey - ay * ex > 0. Also refreshes each group's
// largest range. Branch-free; the AVX2 clone is picked at load time where the CPU has it (same
// IEEE operations, same results). The test is exact on any beam, so a group's beams outside the
// edge's window just miss.
[[gnu::target_clones("avx2", "default")]] void EdgeKernel(
    const float* __restrict cs, const float* __restrict sn, float* __restrict out,
    float* __restrict group_max, int g0, int g1, float ax, float ay, float ex, float ey,
    float cross, float rmin, float rmax) {
  const Float8 none = Float8{} + kNoReturn;
  for (int g = g0; g < g1; ++g) {
    Float8 c, s, o;
    Load8(cs + g * kLanes, c);
    Load8(sn + g * kLanes, s);
    Load8(out + g * kLanes, o);
    const Float8 denom = c * ey - s * ex;
    const Float8 u = ax * s - ay * c;  // the hit's edge parameter times denom
    const Float8 t = cross / denom;
    const auto hit = (denom > 0.0f) & (u >= 0.0f) & (u <= denom) & (t >= rmin) & (t <= rmax);
    const Float8 candidate = hit ? t : none;
    o = candidate < o ? candidate : o;
    Store8(out + g * kLanes, o);
    group_max[g] = Max8(o);
  }
}

// Groups [g0, g1) against a circle centred at (cx, cy) with d2 - r2 = |c|^2 - r^2 > 0.
[[gnu::target_clones("avx2", "default")]] void CircleKernel(
    const float* __restrict cs, const float* __restrict sn, float* __restrict out,
    float* __restrict group_max, int g0, int g1, float cx, float cy, float d2_minus_r2, float rmin,
    float rmax) {
  const Float8 none = Float8{} + kNoReturn;
  for (int g = g0; g < g1; ++g) {
    Float8 c, s, o;
    Load8(cs + g * kLanes, c);
    Load8(sn + g * kLanes, s);
    Load8(out + g * kLanes, o);
    const Float8 proj = c * cx + s * cy;
    const Float8 disc = proj * proj - d2_minus_r2;
    Float8 root = disc > 0.0f ? disc : Float8{};
    for (int j = 0; j < kLanes; ++j) root[j] = std::sqrt(root[j]);
    const Float8 t = proj - root;
    const auto hit = (disc >= 0.0f) & (proj > 0.0f) & (t >= rmin) & (t <= rmax);
    const Float8 candidate = hit ? t : none;
    o = candidate < o ? candidate : o;
    Store8(out + g * kLanes, o);
    group_max[g] = Max8(o);
  }
}

}  // namespace

void Lidar::CastEdge(std::int32_t id, Vec2 p, double c, double s, const Window* window,
                     float* out) {
  const WallIndex::Edge& g = index_.edges()[id];
  const double rx = g.a.x - p.x, ry = g.a.y - p.y;
  // Back faces and surfaces beyond range are skipped; cross / |e| is the perpendicular distance.
  const double cross = rx * g.e.y - ry * g.e.x;
  if (cross <= 0.0 || cross * g.inv_length > config_.range_max) return;
  // The start point and the edge in the robot frame.
  const double ax = c * rx + s * ry, ay = -s * rx + c * ry;
  const double ex = c * g.e.x + s * g.e.y, ey = -s * g.e.x + c * g.e.y;
  // The beams to test: the leaf's window when it has one (it holds the edge's, and the kernel's
  // test is exact on any beam), else the edge's own.
  double lo, hi;
  if (window != nullptr) {
    lo = window->lo, hi = window->hi;
  } else {
    lo = TableAngle(ay, ax);
    hi = TableAngle(ay + ey, ax + ex);
    if (hi < lo) hi += kTwoPi;
  }
  const auto rmin = static_cast<float>(config_.range_min);
  const auto rmax = static_cast<float>(config_.range_max);
  ForBeamRanges(lo, hi, [&](int b, int e) {
    work_.groups += (e + kGroup - 1) / kGroup - b / kGroup;
    EdgeKernel(cos_.data(), sin_.data(), out, group_max_.data(), b / kGroup,
               (e + kGroup - 1) / kGroup, static_cast<float>(ax), static_cast<float>(ay),
               static_cast<float>(ex), static_cast<float>(ey), static_cast<float>(cross), rmin,
               rmax);
  });
}

void Lidar::CastCircle(std::int32_t id, Vec2 p, double c, double s, float* out) {
  const Circle& k = index_.map().circles[id];
  const double rx = k.center.x - p.x, ry = k.center.y - p.y;
  const double d2 = rx * rx + ry * ry, r2 = k.radius * k.radius;
  if (d2 <= r2) return;
  const double d = std::sqrt(d2);
  if (d - k.radius > config_.range_max) return;
  const double cx = c * rx + s * ry, cy = -s * rx + c * ry;
  const double mid = TableAngle(cy, cx);
  const double half = std::asin(k.radius / d);
  const auto rmin = static_cast<float>(config_.range_min);
  const auto rmax = static_cast<float>(config_.range_max);
  ForBeamRanges(mid - half, mid + half, [&](int b, int e) {
    CircleKernel(cos_.data(), sin_.data(), out, group_max_.data(), b / kGroup,
                 (e + kGroup - 1) / kGroup, static_cast<float>(cx), static_cast<float>(cy),
                 static_cast<float>(d2 - r2), rmin, rmax);
  });
}

bool Lidar::WindowOpen(double lo, double hi, float distance) const {
  bool open = false;
  ForBeamRanges(lo, hi, [&](int b, int e) {
    // Whole groups by their maximum, the partial groups at the ends beam by beam.
    const int g0 = (b + kGroup - 1) / kGroup, g1 = e / kGroup;
    if (g0 >= g1) {
      for (int i = b; i < e && !open; ++i) open = ranges_[i] > distance;
      return;
    }
    for (int i = b; i < g0 * kGroup && !open; ++i) open = ranges_[i] > distance;
    for (int g = g0; g < g1 && !open; ++g) open = group_max_[g] > distance;
    for (int i = g1 * kGroup; i < e && !open; ++i) open = ranges_[i] > distance;
  });
  return open;
}

bool Lidar::NodeOpen(const WallIndex::Node& n, Vec2 p, double c, double s, float distance,
                     Window& window) const {
  // The two corners that bound the box's silhouette, clockwise end first, by where the sensor
  // lies around the box (column: left, over, right; row: below, beside, above).
  const int col = p.x < n.lo_x ? 0 : p.x > n.hi_x ? 2 : 1;
  const int row = p.y < n.lo_y ? 0 : p.y > n.hi_y ? 2 : 1;
  // Corners as (x is hi, y is hi) bits: 0 = (lo, lo), 1 = (hi, lo), 2 = (lo, hi), 3 = (hi, hi).
  static constexpr int kCorners[3][3][2] = {
      {{1, 2}, {1, 0}, {3, 0}}, {{0, 2}, {0, 0}, {3, 1}}, {{0, 3}, {2, 3}, {2, 1}}};
  const int k0 = kCorners[row][col][0], k1 = kCorners[row][col][1];
  const double x0 = (k0 & 1) ? n.hi_x : n.lo_x, y0 = (k0 & 2) ? n.hi_y : n.lo_y;
  const double x1 = (k1 & 1) ? n.hi_x : n.lo_x, y1 = (k1 & 2) ? n.hi_y : n.lo_y;
  const double rx0 = x0 - p.x, ry0 = y0 - p.y, rx1 = x1 - p.x, ry1 = y1 - p.y;
  window.lo = TableAngle(-s * rx0 + c * ry0, c * rx0 + s * ry0);
  window.hi = TableAngle(-s * rx1 + c * ry1, c * rx1 + s * ry1);
  if (window.hi < window.lo) window.hi += kTwoPi;
  return WindowOpen(window.lo, window.hi, distance);
}

void Lidar::CastTree(Vec2 p, double c, double s, float* r) {
  const std::vector<WallIndex::Node>& nodes = index_.nodes();
  const std::int32_t* items = index_.items().data();
  const auto range_max = static_cast<float>(config_.range_max);
  // Distance from the sensor to a node's box, shortened by a margin that covers the rounding
  // of the ranges the kernels compute, so that a skipped node can never hold a nearer return.
  const auto box_distance = [&](const WallIndex::Node& n) {
    const double dx = std::max({n.lo_x - p.x, p.x - n.hi_x, 0.0});
    const double dy = std::max({n.lo_y - p.y, p.y - n.hi_y, 0.0});
    const double d = std::sqrt(dx * dx + dy * dy);
    return static_cast<float>(d * (1.0 - 1e-5) - 1e-5);
  };
  int top = 0;
  stack_[top++] = {0, box_distance(nodes[0])};
  while (top > 0) {
    const Pending at = stack_[--top];
    const WallIndex::Node& n = nodes[at.node];
    if (at.distance > range_max) continue;
    Window window;
    const bool outside = at.distance > 0.0f;
    if (outside) {
      ++work_.nodes;
      if (!NodeOpen(n, p, c, s, at.distance, window)) continue;
    }
    if (n.count > 0) {
      for (std::int32_t k = n.first; k < n.first + n.count; ++k) {
        ++work_.items;
        if (items[k] >= 0) {
          CastEdge(items[k], p, c, s, outside ? &window : nullptr, r);
        } else {
          CastCircle(~items[k], p, c, s, r);
        }
      }
      continue;
    }
    // Nearer child on top, so that it is cast first.
    const float da = box_distance(nodes[n.first]), db = box_distance(nodes[n.first + 1]);
    if (da <= db) {
      stack_[top++] = {n.first + 1, db};
      stack_[top++] = {n.first, da};
    } else {
      stack_[top++] = {n.first, da};
      stack_[top++] = {n.first + 1, db};
    }
  }
}

void Lidar::AddNoise(float* r, Rng& noise) const {
  const int n = config_.num_beams;
  if (config_.noise_stddev > 0.0) {
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(r[i])) continue;
      const double v = r[i] + config_.noise_stddev * noise.Normal();
      r[i] = static_cast<float>(std::clamp(v, config_.range_min, config_.range_max));
    }
  }
  if (config_.dropout > 0.0) {
    const float dropped = config_.dropout_value == DropoutValue::kZero ? 0.0f : kNoReturn;
    for (int i = 0; i < n; ++i) {
      if (noise.Uniform() < config_.dropout) r[i] = dropped;
    }
  }
}

void Lidar::Scan(const Pose& pose, std::span<float> out, Rng* noise) {
  assert(static_cast<int>(out.size()) >= config_.num_beams);
  const int n = config_.num_beams;
  float* r = buffer_.data();
  std::fill(r, r + n, kNoReturn);
  std::fill(group_max_.begin(), group_max_.end(), kNoReturn);
  work_ = {};
  ranges_ = r;
  const Vec2 p{pose.x, pose.y};
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const std::int32_t *first = nullptr, *last = nullptr;
  if (config_.range_max <= index_.visible_set_range() &&
      index_.VisibleFrom(p, config_.range_min, first, last)) {
    // The cell's potentially visible set: every possible first return, nothing to cull.
    for (; first != last; ++first) {
      ++work_.items;
      if (*first >= 0) {
        CastEdge(*first, p, c, s, nullptr, r);
      } else {
        CastCircle(~*first, p, c, s, r);
      }
    }
  } else if (!index_.items().empty()) {
    CastTree(p, c, s, r);
  }
  r = std::copy(r, r + n, out.data()) - n;
  if (noise != nullptr && (config_.noise_stddev > 0.0 || config_.dropout > 0.0)) {
    AddNoise(r, *noise);
  }
}

DropoutValue ParseDropoutValue(const std::string& name) {
  if (name == "inf") return DropoutValue::kInfinity;
  if (name == "zero") return DropoutValue::kZero;
  throw InputError("", "inf or zero");
}

const char* DropoutValueName(DropoutValue v) { return v == DropoutValue::kZero ? "zero" : "inf"; }

}  // namespace wallfollow
