#include <algorithm>
#include <cmath>
#include <limits>
#include <wallfollow/map.hpp>

#include "box_frame.hpp"

namespace wallfollow {

std::array<Vec2, 4> BoxCorners(const Box& box) {
  const double c = std::cos(box.angle), s = std::sin(box.angle);
  const Vec2 u{c * box.half_length, s * box.half_length};
  const Vec2 w{-s * box.half_width, c * box.half_width};
  const Vec2 k = box.center;
  return {{{k.x - u.x - w.x, k.y - u.y - w.y},
           {k.x + u.x - w.x, k.y + u.y - w.y},
           {k.x + u.x + w.x, k.y + u.y + w.y},
           {k.x - u.x + w.x, k.y - u.y + w.y}}};
}

void AppendBoxSurfaces(const Box& box, std::vector<Surface>& out) {
  // Corners counter-clockwise, so free space is on the right of each CCW edge; emit them reversed
  // (clockwise) so that free space is on the left of a -> b.
  const auto [p0, p1, p2, p3] = BoxCorners(box);
  out.push_back({p1, p0});
  out.push_back({p2, p1});
  out.push_back({p3, p2});
  out.push_back({p0, p3});
}

void ComputeBounds(Map& map) {
  double lx = std::numeric_limits<double>::infinity(), ly = lx, ux = -lx, uy = -lx;
  auto grow = [&](double x, double y) {
    lx = std::min(lx, x);
    ly = std::min(ly, y);
    ux = std::max(ux, x);
    uy = std::max(uy, y);
  };
  for (const Surface& s : map.surfaces) {
    grow(s.a.x, s.a.y);
    grow(s.b.x, s.b.y);
  }
  for (const Circle& c : map.circles) {
    grow(c.center.x - c.radius, c.center.y - c.radius);
    grow(c.center.x + c.radius, c.center.y + c.radius);
  }
  for (const Pose& p : map.starts) grow(p.x, p.y);
  for (const Task& t : map.tasks) {
    grow(t.start.x, t.start.y);
    grow(t.goal.center.x - t.goal.radius, t.goal.center.y - t.goal.radius);
    grow(t.goal.center.x + t.goal.radius, t.goal.center.y + t.goal.radius);
  }
  for (const Vec2& v : map.area) grow(v.x, v.y);
  if (lx > ux) lx = ly = ux = uy = 0.0;
  map.lower = {lx, ly};
  map.upper = {ux, uy};
}

bool InArea(const Map& map, Vec2 p) {
  // A convex polygon, counter-clockwise: p is on the left of (or on) every edge.
  const size_t n = map.area.size();
  for (size_t k = 0; k < n; ++k) {
    const Vec2 a = map.area[k], b = map.area[(k + 1) % n];
    if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) < 0) return false;
  }
  return true;
}

Map ScaledMap(const Map& map, double scale) {
  Map m = map;
  const auto scaled = [scale](Vec2 p) { return Vec2{p.x * scale, p.y * scale}; };
  for (Box& b : m.boxes) {
    b.center = scaled(b.center);
    b.half_length *= scale;
    b.half_width *= scale;
  }
  for (Circle& c : m.circles) {
    c.center = scaled(c.center);
    c.radius *= scale;
  }
  for (Surface& s : m.surfaces) s = {scaled(s.a), scaled(s.b)};
  for (Vec2& v : m.area) v = scaled(v);
  for (Pose& p : m.starts) p = {p.x * scale, p.y * scale, p.yaw};
  for (Task& t : m.tasks) {
    t.start = {t.start.x * scale, t.start.y * scale, t.start.yaw};
    t.goal = {scaled(t.goal.center), t.goal.radius * scale};
  }
  m.import.resolution *= scale;
  m.import.simplify *= scale;
  ComputeBounds(m);
  return m;
}

double DistanceToBox(const Box& box, Vec2 p) { return BoxFrame::Of(box).Distance(p); }

double ClearanceBruteForce(const Map& map, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box& b : map.boxes) best = std::min(best, DistanceToBox(b, p));
  for (const Circle& c : map.circles) {
    best = std::min(best, std::hypot(p.x - c.center.x, p.y - c.center.y) - c.radius);
  }
  return best;
}

}  // namespace wallfollow
