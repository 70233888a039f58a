#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>
#include <wallfollow/reference_caster.hpp>

namespace wallfollow {
namespace {

constexpr double kOnSurface = 1e-3;  // meters
// Beyond this incidence (radians) Box2D's float32 world coordinates stay within 1e-4 m on maps of
// tens of meters.
constexpr double kWellAway = 5.0 * std::numbers::pi / 180;

class ClosestStaticHit : public b2RayCastCallback {
 public:
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2&, float fraction) override {
    if (fixture->GetBody()->GetType() != b2_staticBody) return -1.0f;
    fraction_ = fraction;
    return fraction;
  }
  float fraction_ = 1.0f;
};

}  // namespace

void Box2DScan(const World& world, const Pose& pose, const LidarConfig& config,
               std::span<float> out) {
  const b2Vec2 from(static_cast<float>(pose.x), static_cast<float>(pose.y));
  for (int i = 0; i < config.num_beams; ++i) {
    const double a = pose.yaw + config.angle_min + i * config.angle_increment;
    const b2Vec2 to(static_cast<float>(pose.x + config.range_max * std::cos(a)),
                    static_cast<float>(pose.y + config.range_max * std::sin(a)));
    ClosestStaticHit hit;
    world.b2().RayCast(&hit, from, to);
    out[i] = hit.fraction_ < 1.0f ? static_cast<float>(hit.fraction_ * config.range_max)
                                  : std::numeric_limits<float>::infinity();
  }
}

void ExactScan(const WallIndex& index, const Pose& pose, const LidarConfig& config,
               std::span<float> out) {
  const auto& nodes = index.nodes();
  const auto& items = index.items();
  std::vector<std::int32_t> stack;
  for (int i = 0; i < config.num_beams; ++i) {
    const double a = pose.yaw + config.angle_min + i * config.angle_increment;
    const double dx = std::cos(a), dy = std::sin(a);
    double best = config.range_max;
    bool hit = false;
    stack.assign(items.empty() ? 0 : 1, 0);
    while (!stack.empty()) {
      const WallIndex::Node& n = nodes[stack.back()];
      stack.pop_back();
      // Slab test of the ray [0, best] against the node's box.
      double t0 = 0, t1 = best;
      const double lo[2] = {n.lo_x - pose.x, n.lo_y - pose.y};
      const double hi[2] = {n.hi_x - pose.x, n.hi_y - pose.y};
      const double d[2] = {dx, dy};
      for (int k = 0; k < 2 && t0 <= t1; ++k) {
        if (d[k] == 0) {
          if (lo[k] > 0 || hi[k] < 0) t0 = t1 + 1;
          continue;
        }
        double u = lo[k] / d[k], v = hi[k] / d[k];
        if (u > v) std::swap(u, v);
        t0 = std::max(t0, u), t1 = std::min(t1, v);
      }
      if (t0 > t1) continue;
      if (n.count == 0) {
        stack.push_back(n.first);
        stack.push_back(n.first + 1);
        continue;
      }
      for (std::int32_t k = n.first; k < n.first + n.count; ++k) {
        double t = -1;
        if (items[k] >= 0) {
          const WallIndex::Edge& g = index.edges()[items[k]];
          const double rx = g.a.x - pose.x, ry = g.a.y - pose.y;
          const double den = dx * g.e.y - dy * g.e.x;
          if (den <= 0) continue;
          const double u = (rx * dy - ry * dx) / den;
          if (u < 0 || u > 1) continue;
          t = (rx * g.e.y - ry * g.e.x) / den;
        } else {
          const Circle& c = index.map().circles[~items[k]];
          const double rx = c.center.x - pose.x, ry = c.center.y - pose.y;
          const double proj = rx * dx + ry * dy;
          const double disc = proj * proj - (rx * rx + ry * ry - c.radius * c.radius);
          if (disc < 0 || proj <= 0) continue;
          t = proj - std::sqrt(disc);
        }
        if (t >= config.range_min && t <= best) best = t, hit = true;
      }
    }
    out[i] = hit ? static_cast<float>(best) : std::numeric_limits<float>::infinity();
  }
}

double IncidenceSine(const WallIndex& index, Vec2 hit, double beam_angle) {
  // The tree's nodes within kOnSurface of the hit, then the same test as above on their items.
  double best = 0.0, nearest = kOnSurface;
  const auto& nodes = index.nodes();
  const auto& items = index.items();
  if (items.empty()) return 0.0;
  std::vector<std::int32_t> stack = {0};
  while (!stack.empty()) {
    const WallIndex::Node& n = nodes[stack.back()];
    stack.pop_back();
    if (hit.x < n.lo_x - kOnSurface || hit.x > n.hi_x + kOnSurface || hit.y < n.lo_y - kOnSurface ||
        hit.y > n.hi_y + kOnSurface) {
      continue;
    }
    if (n.count == 0) {
      stack.push_back(n.first);
      stack.push_back(n.first + 1);
      continue;
    }
    for (std::int32_t k = n.first; k < n.first + n.count; ++k) {
      if (items[k] < 0) {
        const Circle& c = index.map().circles[~items[k]];
        const double dx = hit.x - c.center.x, dy = hit.y - c.center.y, d = std::hypot(dx, dy);
        if (std::abs(d - c.radius) > nearest) continue;
        nearest = std::abs(d - c.radius);
        best = std::abs(std::cos(beam_angle) * dx + std::sin(beam_angle) * dy) / d;
        continue;
      }
      const WallIndex::Edge& g = index.edges()[items[k]];
      const double ex = g.e.x, ey = g.e.y, len = 1.0 / g.inv_length;
      const double u = ((hit.x - g.a.x) * ex + (hit.y - g.a.y) * ey) / (len * len);
      const double dist = std::abs((hit.x - g.a.x) * ey - (hit.y - g.a.y) * ex) / len;
      if (dist > nearest || u * len < -kOnSurface || (1 - u) * len < -kOnSurface) continue;
      if (u * len < kOnSurface || (1 - u) * len < kOnSurface) return 0.0;  // a corner
      nearest = dist;
      best = std::abs(std::cos(beam_angle) * ey - std::sin(beam_angle) * ex) / len;
    }
  }
  return best;
}

Agreement CompareWithBox2D(const Map& map, const WallIndex& index, const LidarConfig& config,
                           const std::vector<Pose>& poses) {
  Lidar lidar(index, config);
  const World world(map, WorldConfig{});
  std::vector<float> ours(config.num_beams), theirs(config.num_beams), exact(config.num_beams);
  Agreement out;
  for (const Pose& p : poses) {
    lidar.Scan(p, ours);
    Box2DScan(world, p, config, theirs);
    ExactScan(index, p, config, exact);
    for (int i = 0; i < config.num_beams; ++i) {
      if (std::isinf(ours[i]) || std::isinf(theirs[i])) {
        out.return_mismatches += std::isinf(ours[i]) != std::isinf(theirs[i]) ? 1 : 0;
        continue;
      }
      const double a = p.yaw + config.angle_min + i * config.angle_increment;
      const Vec2 q{p.x + theirs[i] * std::cos(a), p.y + theirs[i] * std::sin(a)};
      const Vec2 o{p.x + ours[i] * std::cos(a), p.y + ours[i] * std::sin(a)};
      const double incidence = std::min(IncidenceSine(index, q, a), IncidenceSine(index, o, a));
      if (incidence < std::sin(std::numbers::pi / 180)) continue;
      ++out.compared;
      out.max_abs_diff =
          std::max(out.max_abs_diff, static_cast<double>(std::abs(ours[i] - theirs[i])));
      if (!std::isinf(exact[i])) {
        out.max_abs_diff_exact =
            std::max(out.max_abs_diff_exact, static_cast<double>(std::abs(ours[i] - exact[i])));
      }
      if (incidence >= std::sin(kWellAway)) {
        out.max_abs_diff_steep =
            std::max(out.max_abs_diff_steep, static_cast<double>(std::abs(ours[i] - theirs[i])));
      }
    }
  }
  return out;
}

}  // namespace wallfollow
