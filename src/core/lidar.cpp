// The LiDAR's scan driver: the beam tables, the choice of what to cast (the whole map, a cell's
// visible set or the tree), noise and dropout. The kernels are in lidar_caster.hpp.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <wallfollow/error.hpp>
#include <wallfollow/lidar.hpp>

#include "lidar_caster.hpp"
#include "ziggurat.hpp"

namespace wallfollow {
namespace {

// Angular padding around an item's computed interval, in beams: kBeamPad, plus the arctangents'
// error (1e-5 rad, with margin) and the float rounding of beam coordinates, which matter for very
// fine beams (Lidar::pad_). Beams outside the item are rejected by the exact test.
constexpr double kBeamPad = 0.05;
constexpr double kAngleError = 3e-5;    // radians
constexpr double kFloatError = 2.4e-7;  // relative, twice float's half ulp
// Maps of at most this many surfaces and circles are cast whole, without the tree.
constexpr std::size_t kCastWhole = 64;

}  // namespace

double TableAtan2(double y, double x) { return TableAngle(y, x); }

Lidar::Lidar(const WallIndex& index, const LidarConfig& config) : index_(index), config_(config) {
  assert(config.num_beams > 0 && config.angle_increment > 0);
  // The kernels rely on a finite range window (EdgeBeams).
  assert(config.range_min >= 0 && std::isfinite(config.range_max));
  inv_increment_ = 1.0 / config.angle_increment;
  period_ = kTwoPi * inv_increment_;
  assert(period_ < 1 << 24);  // beam coordinates fit a float's integers
  pad_ = kBeamPad + kAngleError * inv_increment_ + kFloatError * period_;
  for (int i = 0; i < config.num_beams; ++i) {
    const double a = config.angle_min + i * config.angle_increment;
    cos_.push_back(static_cast<float>(std::cos(a)));
    sin_.push_back(static_cast<float>(std::sin(a)));
  }
  // Whole groups: the padding beams have no direction (they never hit) and read 0, so that they
  // never raise a group's largest range.
  static_assert(kLanes == kGroup);
  const int groups = (config.num_beams + kGroup - 1) / kGroup;
  // One more group of such beams at the end, for runs of eight beams that start near the end.
  cos_.resize(static_cast<size_t>(groups + 1) * kGroup, 0.0f);
  sin_.resize(static_cast<size_t>(groups + 1) * kGroup, 0.0f);
  buffer_.assign(static_cast<size_t>(groups + 1) * kGroup, 0.0f);
  stack_.resize(static_cast<size_t>(index.depth()) + 2);
  // A small map is cast whole, without the tree: circles first, then every edge.
  const std::size_t items = index.map().circles.size() + index.edges().size();
  if (items <= kCastWhole) {
    whole_ = index.AllItems();
  } else if (!index.has_visible_sets() &&
             items <= static_cast<std::size_t>(std::max(index.list_cast_up_to(), 0))) {
    // Measured (issue 22): a generated 480-item occupancy-grid room scans in 15 us instead of
    // 50 us as a list, 1,048 scattered walls in 21 instead of 33 us, but a 3,766-item building
    // in 56 against the walk's 30 us: the default stays below that crossover.
    all_ = index.AllItems();
  }
  if (items <= kCastWhole) {
    path_ = "whole list";
  } else if (index.has_visible_sets() && config.range_max <= index.visible_set_range()) {
    path_ = "visible sets";
  } else if (!all_.empty()) {
    path_ = "list";
  }
  // The scratch table: a row per edge of the longest list cast, plus eight rows' slack (the first
  // pass writes whole groups of four or eight).
  rows_cap_ = std::max({static_cast<int>(whole_.size()), static_cast<int>(all_.size()),
                        index.max_visible_set_size()}) +
              8;
  rows_f_.assign(static_cast<size_t>(rows_cap_) * 7, 0.0f);
  rows_i_.assign(static_cast<size_t>(rows_cap_) * 2, 0);
}

namespace {

[[gnu::target_clones("avx2", "default")]] void CastTree(const LidarCaster& caster) {
  caster.Tree();
}

[[gnu::target_clones("avx2", "default")]] void CastList(const LidarCaster& caster,
                                                        const std::int32_t* first,
                                                        const std::int32_t* last) {
  caster.List(first, last);
}

}  // namespace

void Lidar::AddNoise(float* r, Rng& noise) const {
  const int n = config_.num_beams;
  // The stream in a local, so that its state stays in registers across the loops.
  Rng g = noise;
  if (config_.noise_stddev > 0.0) {
    const ZigguratLayers& z = Ziggurat();
    const double sd = config_.noise_stddev, lo = config_.range_min, hi = config_.range_max;
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(r[i])) continue;
      const double v = r[i] + sd * ZigguratNormal(g, z);
      r[i] = static_cast<float>(std::clamp(v, lo, hi));
    }
  }
  if (config_.dropout > 0.0) {
    const float dropped = config_.dropout_value == DropoutValue::kZero ? 0.0f : kNoReturn;
    // The gaps between dropped beams are geometric: one draw per dropped beam, not per beam.
    const double scale = 1.0 / std::log1p(-config_.dropout);  // -0 at dropout 1: no gaps
    const auto gap = [&] { return std::floor(std::log(1.0 - g.Uniform()) * scale); };
    for (double i = gap(); i < n; i += 1.0 + gap()) r[static_cast<int>(i)] = dropped;
  }
  noise = g;
}

LidarCaster Lidar::Caster(const Pose& pose) {
  const int n = config_.num_beams;
  float* r = buffer_.data();
  std::fill(r, r + n, kNoReturn);
  work_ = {};
  // A map too big to cast whole is cast in single precision when the index holds its surfaces in
  // float and the sensor lies within the same extent of the centre (a small map keeps double, so
  // that its scans never change).
  const Vec2 from{pose.x - index_.float_origin().x, pose.y - index_.float_origin().y};
  const bool single = whole_.empty() && !index_.float_edges().empty() &&
                      std::abs(from.x) <= kFloatFrameExtent &&
                      std::abs(from.y) <= kFloatFrameExtent;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return LidarCaster{
      cos_.data(),
      sin_.data(),
      r,
      n,
      config_.angle_min,
      inv_increment_,
      period_,
      pad_,
      config_.range_max,
      static_cast<float>(config_.range_min),
      static_cast<float>(config_.range_max),
      index_.edges().data(),
      single ? index_.float_edges().data() : nullptr,
      index_.map().circles.data(),
      index_.nodes().data(),
      index_.items().data(),
      stack_.data(),
      &work_,
      {rows_f_.data(), rows_f_.data() + rows_cap_, rows_f_.data() + 2 * rows_cap_,
       rows_f_.data() + 3 * rows_cap_, rows_f_.data() + 4 * rows_cap_, rows_i_.data(),
       rows_i_.data() + rows_cap_, rows_f_.data() + 5 * rows_cap_, rows_f_.data() + 6 * rows_cap_},
      {pose.x, pose.y},
      c,
      s,
      static_cast<float>(from.x),
      static_cast<float>(from.y),
      static_cast<float>(c),
      static_cast<float>(s)};
}

void Lidar::Scan(const Pose& pose, std::span<float> out, Rng* noise) {
  assert(static_cast<int>(out.size()) >= config_.num_beams);
  const int n = config_.num_beams;
  const LidarCaster caster = Caster(pose);
  const std::int32_t *first = nullptr, *last = nullptr;
  if (!whole_.empty()) {
    CastList(caster, whole_.data(), whole_.data() + whole_.size());
  } else if (config_.range_max <= index_.visible_set_range() &&
             index_.VisibleFrom(caster.p, config_.range_min, first, last)) {
    // The cell's potentially visible set: every possible first return. Its lines are fetched
    // at once, not one miss after another.
    for (const char* line = reinterpret_cast<const char*>(first);
         line < reinterpret_cast<const char*>(last); line += 64) {
      __builtin_prefetch(line);
    }
    CastList(caster, first, last);
  } else if (!all_.empty()) {
    CastList(caster, all_.data(), all_.data() + all_.size());
  } else if (!index_.items().empty()) {
    CastTree(caster);
  }
  float* r = std::copy(buffer_.data(), buffer_.data() + n, out.data()) - n;
  if (noise != nullptr && (config_.noise_stddev > 0.0 || config_.dropout > 0.0)) {
    AddNoise(r, *noise);
  }
}

void Lidar::ScanOnly(const Pose& pose, std::span<const std::int32_t> items, std::span<float> out) {
  assert(static_cast<int>(out.size()) >= config_.num_beams);
  assert(std::is_sorted(items.begin(), items.end()));
  assert(items.empty() ||
         (items.front() >= -static_cast<std::int32_t>(index_.map().circles.size()) &&
          items.back() < static_cast<std::int32_t>(index_.edges().size())));
  const LidarCaster caster = Caster(pose);
  // In pieces that fit the scratch table: it keeps eight rows of slack beyond its longest list,
  // and has at least eight rows (a map without lists, cast by the tree, has no more).
  assert(rows_cap_ >= 8);
  const auto piece = static_cast<std::size_t>(std::max(rows_cap_ - 8, 8));
  for (std::size_t k = 0; k < items.size(); k += piece) {
    const std::size_t end = std::min(items.size(), k + piece);
    CastList(caster, items.data() + k, items.data() + end);
  }
  std::copy(buffer_.data(), buffer_.data() + config_.num_beams, out.data());
}

DropoutValue ParseDropoutValue(const std::string& name) {
  if (name == "inf") return DropoutValue::kInfinity;
  if (name == "zero") return DropoutValue::kZero;
  throw InputError("", "inf or zero");
}

const char* DropoutValueName(DropoutValue v) { return v == DropoutValue::kZero ? "zero" : "inf"; }

}  // namespace wallfollow
