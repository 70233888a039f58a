// A box with its rotation computed once, for signed distances. Private to src/core: map.cpp's
// DistanceToBox, the wall index's clearance grid and its hidden-surface test all measure a box
// with this one formula, so their distances agree bit for bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <wallfollow/map.hpp>

namespace wallfollow {

struct BoxFrame {
  Vec2 center;             // meters
  double cos = 1.0;        // of the box's angle
  double sin = 0.0;        // of the box's angle
  double half_length = 0;  // meters
  double half_width = 0;   // meters

  static BoxFrame Of(const Box& b) {
    return {b.center, std::cos(b.angle), std::sin(b.angle), b.half_length, b.half_width};
  }

  // Signed distance from `p` to the box, meters (negative inside).
  double Distance(Vec2 p) const {
    const double dx = p.x - center.x, dy = p.y - center.y;
    const double qu = std::abs(cos * dx + sin * dy) - half_length;
    const double qw = std::abs(-sin * dx + cos * dy) - half_width;
    const double ou = std::max(qu, 0.0), ow = std::max(qw, 0.0);
    return std::sqrt(ou * ou + ow * ow) + std::min(std::max(qu, qw), 0.0);
  }
};

}  // namespace wallfollow
