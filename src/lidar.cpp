#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
#include <wallfollow/error.hpp>
#include <wallfollow/lidar.hpp>

namespace wallfollow {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Angular padding, in beams, around an item's computed interval; covers FastAtan2's error. Beams
// outside the item are rejected by the exact test.
constexpr double kBeamPad = 0.05;
constexpr float kNoReturn = std::numeric_limits<float>::infinity();

}  // namespace

Lidar::Lidar(const WallIndex& index, const LidarConfig& config) : index_(index), config_(config) {
  assert(config.num_beams > 0 && config.angle_increment > 0);
  inv_increment_ = 1.0 / config.angle_increment;
  period_ = kTwoPi * inv_increment_;
  for (int i = 0; i < config.num_beams; ++i) {
    const double a = config.angle_min + i * config.angle_increment;
    cos_.push_back(static_cast<float>(std::cos(a)));
    sin_.push_back(static_cast<float>(std::sin(a)));
  }
  stamp_.assign(index.edges().size() + index.map().circles.size(), 0);
  open_.assign((config.num_beams + 63) / 64, 0);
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

// Beams [b, e) against one edge, in the robot frame: the edge starts at (ax, ay) and runs along
// (ex, ey); cross = ax * ey - ay * ex > 0. Branch-free so that the compiler vectorises it; the
// AVX2 clone is picked at load time where the CPU has it (same IEEE operations, same results).
[[gnu::target_clones("avx2", "default")]] void EdgeKernel(const float* __restrict cs,
                                                          const float* __restrict sn,
                                                          float* __restrict out, int b, int e,
                                                          float ax, float ay, float ex, float ey,
                                                          float cross, float rmin, float rmax) {
  for (int i = b; i < e; ++i) {
    const float denom = cs[i] * ey - sn[i] * ex;
    const float u = ax * sn[i] - ay * cs[i];  // the hit's edge parameter times denom
    const float t = cross / denom;
    const bool hit = (denom > 0.0f) & (u >= 0.0f) & (u <= denom) & (t >= rmin) & (t <= rmax);
    out[i] = std::min(out[i], hit ? t : kNoReturn);
  }
}

// Beams [b, e) against a circle centred at (cx, cy) with d2 - r2 = |c|^2 - r^2 > 0.
[[gnu::target_clones("avx2", "default")]] void CircleKernel(const float* __restrict cs,
                                                            const float* __restrict sn,
                                                            float* __restrict out, int b, int e,
                                                            float cx, float cy, float d2_minus_r2,
                                                            float rmin, float rmax) {
  for (int i = b; i < e; ++i) {
    const float proj = cs[i] * cx + sn[i] * cy;
    const float disc = proj * proj - d2_minus_r2;
    const float t = proj - std::sqrt(std::max(disc, 0.0f));
    const bool hit = (disc >= 0.0f) & (proj > 0.0f) & (t >= rmin) & (t <= rmax);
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
  const auto rmax = static_cast<float>(config_.range_max);
  ForBeamRanges(lo, hi, [&](int b, int e) {
    EdgeKernel(cos_.data(), sin_.data(), out, b, e, static_cast<float>(ax), static_cast<float>(ay),
               static_cast<float>(ex), static_cast<float>(ey), static_cast<float>(cross), rmin,
               rmax);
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
  const auto rmax = static_cast<float>(config_.range_max);
  ForBeamRanges(mid - half, mid + half, [&](int b, int e) {
    CircleKernel(cos_.data(), sin_.data(), out, b, e, static_cast<float>(cx),
                 static_cast<float>(cy), static_cast<float>(d2 - r2), rmin, rmax);
  });
}

bool Lidar::AnyOpen(int b, int e) const {
  // Bits [b, e) of open_, a word at a time.
  for (int w = b >> 6; w <= (e - 1) >> 6; ++w) {
    std::uint64_t bits = open_[w];
    if (w == b >> 6) bits &= ~std::uint64_t{0} << (b & 63);
    if (w == (e - 1) >> 6 && (e & 63) != 0) bits &= (std::uint64_t{1} << (e & 63)) - 1;
    if (bits != 0) return true;
  }
  return false;
}

void Lidar::CastCell(int cx, int cy, Vec2 p, double c, double s, float* r) {
  const auto num_edges = static_cast<std::int32_t>(index_.edges().size());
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
}

void Lidar::CastRings(const Pose& pose, double c, double s, float* r) {
  const int n = config_.num_beams;
  const Vec2 p{pose.x, pose.y};
  const int cols = index_.cols(), rows = index_.rows();
  // Rings of cells around the sensor's cell, nearest first. Every point of a cell in ring k is
  // at least (k - 1) cells away, so once every beam has a hit nearer than that, the scan is
  // complete; and from ring 2 on, a cell is skipped when every beam in its angular window
  // already has a hit nearer than that (it is occluded).
  const int cx = index_.CellX(pose.x), cy = index_.CellY(pose.y);
  const int max_ring = std::max({cx, cols - 1 - cx, cy, rows - 1 - cy});
  const double size = index_.cell_size();
  const Vec2 origin = index_.origin();
  const double half_diagonal = size * std::numbers::sqrt2 / 2;
  // open_ has a bit per beam whose current range exceeds the nearest distance of the ring
  // being cast. Ranges only shrink and that distance only grows, so bits only clear, and each
  // ring's update touches only the beams still open.
  const size_t words = open_.size();
  std::fill(open_.begin(), open_.end(), ~std::uint64_t{0});
  if (n % 64 != 0) open_[words - 1] = (std::uint64_t{1} << (n % 64)) - 1;
  for (int k = 0; k <= max_ring; ++k) {
    const auto visit = [&](int x, int y) {
      if (k >= 2) {
        const double dx = origin.x + (x + 0.5) * size - p.x;
        const double dy = origin.y + (y + 0.5) * size - p.y;
        const double ratio = half_diagonal / std::sqrt(dx * dx + dy * dy);  // <= 0.48
        const double half_width = ratio * (1.0 + 0.2 * ratio * ratio);      // >= asin(ratio)
        const double mid = FastAtan2(-s * dx + c * dy, c * dx + s * dy);
        bool open = false;
        ForBeamRanges(mid - half_width, mid + half_width,
                      [&](int b, int e) { open = open || AnyOpen(b, e); });
        if (!open) return;
      }
      CastCell(x, y, p, c, s, r);
    };
    const int x0 = cx - k, x1 = cx + k, y0 = cy - k, y1 = cy + k;
    for (int x = std::max(x0, 0); x <= std::min(x1, cols - 1); ++x) {
      if (y0 >= 0) visit(x, y0);
      if (y1 < rows && k > 0) visit(x, y1);
    }
    for (int y = std::max(y0 + 1, 0); y <= std::min(y1 - 1, rows - 1); ++y) {
      if (x0 >= 0) visit(x0, y);
      if (x1 < cols && k > 0) visit(x1, y);
    }
    const double reach = k * size;
    if (reach >= config_.range_max) break;
    const auto reach_f = static_cast<float>(reach);
    std::uint64_t any = 0;
    for (size_t w = 0; w < words; ++w) {
      for (std::uint64_t bits = open_[w]; bits != 0; bits &= bits - 1) {
        const int i = static_cast<int>(w * 64) + std::countr_zero(bits);
        if (r[i] <= reach_f) open_[w] &= ~(std::uint64_t{1} << (i & 63));
      }
      any |= open_[w];
    }
    if (any == 0) break;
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
  float* r = out.data();
  std::fill(r, r + config_.num_beams, kNoReturn);
  if (++scan_id_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    scan_id_ = 1;
  }
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  if (index_.cols() * index_.rows() == 1) {
    // One cell holds every item exactly once: no ring search, no stamps.
    const Vec2 p{pose.x, pose.y};
    const auto num_edges = static_cast<std::int32_t>(index_.edges().size());
    for (std::int32_t e = 0; e < num_edges; ++e) CastEdge(e, p, c, s, r);
    const auto num_circles = static_cast<std::int32_t>(index_.map().circles.size());
    for (std::int32_t k = 0; k < num_circles; ++k) CastCircle(k, p, c, s, r);
  } else {
    CastRings(pose, c, s, r);
  }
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
