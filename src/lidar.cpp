#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <wallfollow/lidar.hpp>

namespace wallfollow {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Angular padding, in beams, around an item's computed interval; covers FastAtan2's error. Beams
// outside the item are rejected by the exact test.
constexpr double kBeamPad = 0.05;
constexpr float kNoReturn = std::numeric_limits<float>::infinity();

}  // namespace

double FastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay);
  if (mx == 0.0) return 0.0;
  const double a = std::min(ax, ay) / mx;
  const double s = a * a;
  // Minimax polynomial for atan on [0, 1].
  double r = ((((((-0.0040540580 * s + 0.0218612288) * s - 0.0559098861) * s + 0.0964200441) * s -
                0.1390853351) *
                   s +
               0.1994653599) *
                  s -
              0.3332985605) *
                 s * a +
             a;
  if (ay > ax) r = std::numbers::pi / 2 - r;
  if (x < 0) r = std::numbers::pi - r;
  return y < 0 ? -r : r;
}

Lidar::Lidar(const WallIndex& index, const LidarConfig& config) : index_(index), config_(config) {
  assert(config.num_beams > 0 && config.angle_increment > 0);
  inv_increment_ = 1.0 / config.angle_increment;
  for (int i = 0; i < config.num_beams; ++i) {
    const double a = config.angle_min + i * config.angle_increment;
    cos_.push_back(static_cast<float>(std::cos(a)));
    sin_.push_back(static_cast<float>(std::sin(a)));
  }
  stamp_.assign(index.edges().size() + index.map().circles.size(), 0);
}

template <typename Fn>
void Lidar::ForBeamRanges(double lo, double hi, Fn&& fn) const {
  const int n = config_.num_beams;
  // Beam coordinates of the interval, with lo shifted into [0, period).
  const double period = kTwoPi * inv_increment_;
  double f = (lo - config_.angle_min) * inv_increment_;
  f -= std::floor(f / period) * period;
  const double g = f + (hi - lo) * inv_increment_;
  // Near angle_min + 2 pi the interval also covers beams one period away.
  for (int wrap = -1; wrap <= 1; ++wrap) {
    const int i0 = std::max(static_cast<int>(std::ceil(f + wrap * period - kBeamPad)), 0);
    const int i1 = std::min(static_cast<int>(std::floor(g + wrap * period + kBeamPad)), n - 1);
    if (i0 <= i1) fn(i0, i1 + 1);
  }
}

namespace {

// Beams [b, e) against one edge, in the robot frame: the edge starts at (ax, ay) and runs along
// (ex, ey); cross = ax * ey - ay * ex > 0. Branch-free so that the compiler vectorises it.
void EdgeKernel(const float* __restrict cs, const float* __restrict sn, float* __restrict out,
                int b, int e, float ax, float ay, float ex, float ey, float cross, float rmin) {
  for (int i = b; i < e; ++i) {
    const float denom = cs[i] * ey - sn[i] * ex;
    const float u = ax * sn[i] - ay * cs[i];  // the hit's edge parameter times denom
    const float t = cross / denom;
    const bool hit = (denom > 0.0f) & (u >= 0.0f) & (u <= denom) & (t >= rmin);
    out[i] = std::min(out[i], hit ? t : kNoReturn);
  }
}

// Beams [b, e) against a circle centred at (cx, cy) with d2 - r2 = |c|^2 - r^2 > 0.
void CircleKernel(const float* __restrict cs, const float* __restrict sn, float* __restrict out,
                  int b, int e, float cx, float cy, float d2_minus_r2, float rmin) {
  for (int i = b; i < e; ++i) {
    const float proj = cs[i] * cx + sn[i] * cy;
    const float disc = proj * proj - d2_minus_r2;
    const float t = proj - std::sqrt(std::max(disc, 0.0f));
    const bool hit = (disc >= 0.0f) & (proj > 0.0f) & (t >= rmin);
    out[i] = std::min(out[i], hit ? t : kNoReturn);
  }
}

}  // namespace

void Lidar::CastEdge(std::int32_t id, Vec2 p, double c, double s, float* out) const {
  const WallIndex::Edge& g = index_.edges()[id];
  const double rx = g.a.x - p.x, ry = g.a.y - p.y;
  // Back faces and surfaces beyond range are skipped; cross / |e| is the perpendicular distance.
  const double cross = rx * g.e.y - ry * g.e.x;
  if (cross <= 0.0 || cross * g.inv_length > config_.range_max) return;
  // The start point and the edge in the robot frame.
  const double ax = c * rx + s * ry, ay = -s * rx + c * ry;
  const double ex = c * g.e.x + s * g.e.y, ey = -s * g.e.x + c * g.e.y;
  const double lo = FastAtan2(ay, ax);
  double hi = FastAtan2(ay + ey, ax + ex);
  if (hi < lo) hi += kTwoPi;
  const auto rmin = static_cast<float>(config_.range_min);
  ForBeamRanges(lo, hi, [&](int b, int e) {
    EdgeKernel(cos_.data(), sin_.data(), out, b, e, static_cast<float>(ax), static_cast<float>(ay),
               static_cast<float>(ex), static_cast<float>(ey), static_cast<float>(cross), rmin);
  });
}

void Lidar::CastCircle(std::int32_t id, Vec2 p, double c, double s, float* out) const {
  const Circle& k = index_.map().circles[id];
  const double rx = k.center.x - p.x, ry = k.center.y - p.y;
  const double d2 = rx * rx + ry * ry, r2 = k.radius * k.radius;
  if (d2 <= r2) return;
  const double d = std::sqrt(d2);
  if (d - k.radius > config_.range_max) return;
  const double cx = c * rx + s * ry, cy = -s * rx + c * ry;
  const double mid = FastAtan2(cy, cx);
  const double half = std::asin(k.radius / d);
  const auto rmin = static_cast<float>(config_.range_min);
  ForBeamRanges(mid - half, mid + half, [&](int b, int e) {
    CircleKernel(cos_.data(), sin_.data(), out, b, e, static_cast<float>(cx),
                 static_cast<float>(cy), static_cast<float>(d2 - r2), rmin);
  });
}

void Lidar::Scan(const Pose& pose, std::span<float> out, Rng* noise) {
  assert(static_cast<int>(out.size()) >= config_.num_beams);
  const int n = config_.num_beams;
  float* r = out.data();
  std::fill(r, r + n, kNoReturn);
  if (++scan_id_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    scan_id_ = 1;
  }
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const Vec2 p{pose.x, pose.y};
  const auto num_edges = static_cast<std::int32_t>(index_.edges().size());
  auto cast_cell = [&](int cx, int cy) {
    for (const std::int32_t* it = index_.CellBegin(cx, cy); it != index_.CellEnd(cx, cy); ++it) {
      const std::int32_t id = *it;
      const std::int32_t slot = id >= 0 ? id : num_edges + ~id;
      if (stamp_[slot] == scan_id_) continue;
      stamp_[slot] = scan_id_;
      if (id >= 0) {
        CastEdge(id, p, c, s, r);
      } else {
        CastCircle(~id, p, c, s, r);
      }
    }
  };
  const int cols = index_.cols(), rows = index_.rows();
  if (cols * rows == 1) {
    cast_cell(0, 0);
  } else {
    // Rings of cells around the sensor's cell, nearest first. Everything in ring k + 1 is at
    // least k cells away, so once every beam has a hit nearer than that, the scan is complete.
    const int cx = index_.CellX(pose.x), cy = index_.CellY(pose.y);
    const int max_ring = std::max({cx, cols - 1 - cx, cy, rows - 1 - cy});
    for (int k = 0; k <= max_ring; ++k) {
      const int x0 = cx - k, x1 = cx + k, y0 = cy - k, y1 = cy + k;
      for (int x = std::max(x0, 0); x <= std::min(x1, cols - 1); ++x) {
        if (y0 >= 0) cast_cell(x, y0);
        if (y1 < rows && k > 0) cast_cell(x, y1);
      }
      for (int y = std::max(y0 + 1, 0); y <= std::min(y1 - 1, rows - 1); ++y) {
        if (x0 >= 0) cast_cell(x0, y);
        if (x1 < cols && k > 0) cast_cell(x1, y);
      }
      const double reach = k * index_.cell_size();
      if (reach >= config_.range_max) break;
      float farthest = 0.0f;
      for (int i = 0; i < n; ++i) farthest = std::max(farthest, r[i]);
      if (farthest <= reach) break;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (r[i] > config_.range_max) r[i] = kNoReturn;
  }
  if (config_.noise_stddev > 0.0 && noise != nullptr) {
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(r[i])) continue;
      const double v = r[i] + config_.noise_stddev * noise->Normal();
      r[i] = static_cast<float>(std::clamp(v, config_.range_min, config_.range_max));
    }
  }
}

}  // namespace wallfollow
