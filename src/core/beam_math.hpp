// The LiDAR caster's scalar and vector helpers: the table arctangent, floor and ceil without libm,
// and eight-lane loads, stores and maxima. Private to src/core, for lidar_caster.hpp.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

namespace wallfollow {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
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

// floor and ceil to int without libm (SSE2 has no rounding instruction).
inline int FloorInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i ? 1 : 0);
}
inline int CeilInt(double x) {
  const int i = static_cast<int>(x);
  return i + (x > i ? 1 : 0);
}

// Eight beams at a time, with GCC/Clang vector extensions (two SSE registers or one AVX one).
using Float8 = float __attribute__((vector_size(32)));

// Vectors go by reference: passing them by value would depend on the target's vector ABI.
inline void Load8(const float* p, Float8& v) { std::memcpy(&v, p, sizeof v); }

inline void Store8(float* p, const Float8& v) { std::memcpy(p, &v, sizeof v); }

inline float Max8(const Float8& in) {
  // A tree of maxima: halves, quarters, pairs.
  Float8 v = in;
  const Float8 h = __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3);
  v = v > h ? v : h;
  const Float8 q = __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5);
  v = v > q ? v : q;
  return std::max(v[0], v[1]);
}

}  // namespace

}  // namespace wallfollow
