#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <wallfollow/lidar.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/reference_caster.hpp>
#include <wallfollow/rng.hpp>
#include <wallfollow/scenes.hpp>
#include <wallfollow/world.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

constexpr double kPi = std::numbers::pi;

// A wall along y = 0 (faces at y = +-0.05) from x = -5 to 5, and a post of radius 0.5 at (3, 3).
constexpr const char* kWallAndPost = R"(
wall_thickness: 0.1
walls:
  - points: [[-5, 0], [5, 0]]
obstacles:
  - [3, 3, 0.5]
)";

TEST(Lidar, HitsWallAtKnownDistance) {
  const Map m = ParseMap(kWallAndPost, "inline");
  const WallIndex index(m);
  Lidar lidar(index, LidarConfig{});
  std::vector<float> scan(360);
  // Robot at (0, 1) facing +x: the beam at -90 degrees (index 270) looks straight down.
  lidar.Scan({0, 1, 0}, scan);
  EXPECT_NEAR(scan[270], 0.95, 1e-6);
  // The beam at -45 degrees meets y = 0.05 at distance 0.95 * sqrt(2).
  EXPECT_NEAR(scan[315], 0.95 * std::sqrt(2.0), 1e-6);
  // Straight ahead there is nothing within 10 m: no return.
  EXPECT_TRUE(std::isinf(scan[0]));
  // Turning the robot by 90 degrees moves the wall to the beam at 180 degrees.
  lidar.Scan({0, 1, kPi / 2}, scan);
  EXPECT_NEAR(scan[180], 0.95, 1e-6);
}

TEST(Lidar, HitsCircleAtKnownDistance) {
  const Map m = ParseMap(kWallAndPost, "inline");
  const WallIndex index(m);
  Lidar lidar(index, LidarConfig{});
  std::vector<float> scan(360);
  lidar.Scan({0, 3, 0}, scan);
  EXPECT_NEAR(scan[0], 2.5, 1e-6);
  // Beam at 5 degrees: the chord distance b - sqrt(b^2 - (d^2 - r^2)).
  const double b = 3 * std::cos(5 * kPi / 180);
  EXPECT_NEAR(scan[5], b - std::sqrt(b * b - (9 - 0.25)), 1e-6);
}

TEST(Lidar, RespectsRangeLimits) {
  const Map m = ParseMap(kWallAndPost, "inline");
  const WallIndex index(m);
  LidarConfig cfg;
  cfg.range_max = 0.9;
  Lidar lidar(index, cfg);
  std::vector<float> scan(360);
  lidar.Scan({0, 1, 0}, scan);
  EXPECT_TRUE(std::isinf(scan[270]));
  cfg.range_max = 10;
  cfg.range_min = 1.0;
  Lidar near_blind(index, cfg);
  near_blind.Scan({0, 1, 0}, scan);
  EXPECT_TRUE(std::isinf(scan[270]));  // 0.95 m is inside the blind zone
  EXPECT_NEAR(scan[315], 0.95 * std::sqrt(2.0), 1e-6);
}

TEST(Lidar, NoiseIsSeededAndBounded) {
  const Map m = ParseMap(kWallAndPost, "inline");
  const WallIndex index(m);
  LidarConfig cfg;
  cfg.noise_stddev = 0.01;
  Lidar lidar(index, cfg);
  std::vector<float> a(360), b(360);
  Rng r1(5), r2(5);
  lidar.Scan({0, 1, 0}, a, &r1);
  lidar.Scan({0, 1, 0}, b, &r2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a[270], 0.95f);
  EXPECT_NEAR(a[270], 0.95, 0.06);
}

TEST(Lidar, FastAtan2IsAccurate) {
  double worst = 0;
  for (int k = 0; k < 100000; ++k) {
    const double a = -kPi + 2 * kPi * k / 100000.0;
    const double r = 0.1 + (k % 7);
    worst = std::max(worst, std::abs(FastAtan2(r * std::sin(a), r * std::cos(a)) -
                                     std::atan2(r * std::sin(a), r * std::cos(a))));
  }
  EXPECT_LT(worst, 2e-5);
}

// Checks our caster against Box2D on random free poses of `map`, skipping beams within 1 degree
// of grazing and corner hits.
void CompareWithBox2D(const Map& map, int poses, double range_max) {
  const WallIndex index(map);
  LidarConfig cfg;
  cfg.range_max = range_max;
  Rng rng(42);
  std::vector<Pose> at;
  while (static_cast<int>(at.size()) < poses) {
    const Pose p{rng.Uniform(map.lower.x, map.upper.x), rng.Uniform(map.lower.y, map.upper.y),
                 rng.Uniform(-kPi, kPi)};
    if (ClearanceBruteForce(map, {p.x, p.y}) >= 0.25) at.push_back(p);
  }
  const Agreement a = wallfollow::CompareWithBox2D(map, index, cfg, at);
  EXPECT_EQ(a.return_mismatches, 0);
  EXPECT_LE(a.max_abs_diff, 1e-4);
  EXPECT_LE(a.max_abs_diff_steep, 1e-4);
  // Against a double-precision cast: the float rounding of the ranges, grown near grazing.
  EXPECT_LE(a.max_abs_diff_exact, 5e-5);
  EXPECT_GT(a.compared, poses * 300);
}

// A wall from x = 0 to 5 along y = 0, drawn as ten 0.5 m pieces.
Map TenPieceWall() {
  std::string yaml = "walls:\n";
  for (int k = 0; k < 10; ++k) {
    yaml += "  - points: [[" + std::to_string(0.5 * k) + ", 0], [" + std::to_string(0.5 * (k + 1)) +
            ", 0]]\n";
  }
  return ParseMap(yaml, "pieces");
}

// The two indexes' scans agree (within float rounding) from three poses around that wall.
void ExpectSameScansBesideAWall(const WallIndex& a, const WallIndex& b) {
  Lidar la(a, LidarConfig{}), lb(b, LidarConfig{});
  std::vector<float> sa(360), sb(360);
  for (const Pose& p : {Pose{1.3, 0.8, 0.2}, Pose{6.0, -1.0, 2.0}, Pose{-0.7, 0.1, -1.0}}) {
    la.Scan(p, sa);
    lb.Scan(p, sb);
    for (int i = 0; i < 360; ++i) {
      if (std::isinf(sa[i]) || std::isinf(sb[i])) {
        EXPECT_EQ(sa[i], sb[i]) << i;
      } else {
        EXPECT_NEAR(sa[i], sb[i], 1e-5) << i;
      }
    }
  }
}

TEST(WallIndex, PiecewiseWallCastsLikeOneWall) {
  const Map one = ParseMap("walls:\n  - points: [[0, 0], [5, 0]]\n", "one");
  const Map pieces = TenPieceWall();
  EXPECT_EQ(pieces.surfaces.size(), 40u);
  // The hidden joints go, the long faces merge: the same four surfaces as the single wall.
  const WallIndex a(one), b(pieces);
  EXPECT_EQ(a.edges().size(), 4u);
  EXPECT_EQ(b.edges().size(), 4u);
  ExpectSameScansBesideAWall(a, b);
}

TEST(WallIndex, HiddenSurfacesBeyondTheTestBudgetStayAndCastTheSame) {
  const Map pieces = TenPieceWall();
  // With no test to spend, the 18 inner joints stay; the long faces still merge.
  const auto untested = VisibleSurfaces(pieces, 0);
  EXPECT_EQ(VisibleSurfaces(pieces).size(), 4u);
  EXPECT_EQ(untested.size(), 22u);
  const auto some = VisibleSurfaces(pieces, 40);
  EXPECT_GT(some.size(), 4u);
  EXPECT_LT(some.size(), 22u);
  // Casting against every kept surface reads what the single wall reads.
  Map kept;
  kept.surfaces = untested;
  ComputeBounds(kept);
  const Map one = ParseMap("walls:\n  - points: [[0, 0], [5, 0]]\n", "one");
  const WallIndex a(one), b(kept);
  EXPECT_EQ(b.edges().size(), 22u);
  ExpectSameScansBesideAWall(a, b);
}

TEST(WallIndex, KeepsSurfacesThatOnlyTouchABox) {
  // Two boxes side by side: the shared side is on both boxes' boundaries, never strictly inside
  // one, so both copies stay (a ray cannot reach them anyway; dropping them is not needed).
  Map m;
  m.boxes = {{{0.5, 0.5}, 0.5, 0.5, 0.0}, {{1.5, 0.5}, 0.5, 0.5, 0.0}};
  for (const Box& b : m.boxes) AppendBoxSurfaces(b, m.surfaces);
  ComputeBounds(m);
  const auto visible = VisibleSurfaces(m);
  // Top and bottom faces merge into one each; the two outer ends stay; the shared side stays twice.
  EXPECT_EQ(visible.size(), 6u);
}

TEST(Lidar, AgreesWithBox2DRayCastOnLargeMaze) {
  CompareWithBox2D(LoadMap(testing::SourcePath("maps/largemaze.yaml")), 200, 10.0);
}

TEST(Lidar, AgreesWithBox2DRayCastOnAGriddedMap) {
  // Enough walls that the tree has many levels and culls.
  std::string yaml = "walls:\n  - points: [[0, 0], [20, 0], [20, 20], [0, 20], [0, 0]]\n";
  Rng rng(3);
  for (int k = 0; k < 150; ++k) {
    const double x = rng.Uniform(1, 19), y = rng.Uniform(1, 19), a = rng.Uniform(0, kPi);
    yaml += "  - {center: [" + std::to_string(x) + ", " + std::to_string(y) +
            "], length: 0.8, angle: " + std::to_string(a) + "}\n";
  }
  yaml += "obstacles:\n  - [5, 5, 0.4]\n  - [15, 12, 0.3]\n";
  const Map m = ParseMap(yaml, "inline");
  const WallIndex index(m);
  EXPECT_GT(index.nodes().size(), 1u);
  CompareWithBox2D(m, 100, 10.0);
}

TEST(Lidar, TableAtan2IsAccurate) {
  double worst = 0;
  for (int k = 0; k < 100000; ++k) {
    const double a = -kPi + 2 * kPi * k / 100000.0, r = 0.1 + (k % 7);
    double d = TableAtan2(r * std::sin(a), r * std::cos(a)) - a;
    d -= 2 * kPi * std::round(d / (2 * kPi));
    worst = std::max(worst, std::abs(d));
  }
  EXPECT_LT(worst, 2e-5);
  EXPECT_EQ(TableAtan2(0, 0), 0.0);
}

// A 20 m x 20 m SLAM-like building (the bench's slam60 generator at a third of the size).
Map SlamLikeMap(const std::string& extra = "") {
  constexpr int kSize = 400;
  return ParseRosMap("image: b.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n" + extra, "b.yaml",
                     kSize, kSize, GenerateSlamImage(kSize, kSize, 0.05, 11));
}

// Random poses at least `clearance` from every solid.
std::vector<Pose> FreePoses(const Map& map, const WallIndex& index, int n, double clearance,
                            std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Pose> at;
  while (static_cast<int>(at.size()) < n) {
    const Pose p{rng.Uniform(map.lower.x, map.upper.x), rng.Uniform(map.lower.y, map.upper.y),
                 rng.Uniform(-kPi, kPi)};
    if (index.Clearance({p.x, p.y}) >= clearance) at.push_back(p);
  }
  return at;
}

// Scans through the visible sets equal the full tree walk bit for bit, and do less work: a set
// cast tests each of its items once, fewer than the items and nodes the walk tests.
void ExpectSetsEqualTreeWalk(const Map& map, double cell, double clearance) {
  WallIndexConfig off, on;
  off.visible_sets_from = 0;
  off.list_cast_up_to = 0;  // the tree walk
  on.visible_sets_from = 1;
  on.visible_set_cell = cell;
  const WallIndex tree(map, off), sets(map, on);
  ASSERT_FALSE(tree.has_visible_sets());
  ASSERT_TRUE(sets.has_visible_sets());
  Lidar a(tree, LidarConfig{}), b(sets, LidarConfig{});
  std::vector<float> sa(360), sb(360);
  long long differing = 0, tree_work = 0, set_items = 0;
  for (const Pose& p : FreePoses(map, tree, 1500, clearance, 5)) {
    a.Scan(p, sa);
    b.Scan(p, sb);
    tree_work += a.last_work().items + a.last_work().nodes;
    set_items += b.last_work().items;
    for (int i = 0; i < 360; ++i) differing += std::memcmp(&sa[i], &sb[i], sizeof(float)) != 0;
  }
  EXPECT_EQ(differing, 0) << "beams that differ, cell " << cell;
  EXPECT_LT(set_items, tree_work);
}

TEST(VisibleSets, ScansEqualTheTreeWalkOnASlamLikeMap) {
  const Map m = SlamLikeMap();
  // Poses down to range_min from a wall, and cells of several sizes.
  for (double cell : {0.5, 0.3, 1.1}) ExpectSetsEqualTreeWalk(m, cell, 0.2);
  // A simplified boundary strays from the solids; the sets allow for it.
  ExpectSetsEqualTreeWalk(SlamLikeMap("simplify: 0.025\n"), 0.5, 0.2);
}

TEST(VisibleSets, SplitCellsCastFewerItemsAndScanLikeTheTreeWalk) {
  // 1.1 m cells on the 20 m building, split in quarters (and those again) where their sets hold
  // more than 40 items: smaller sets where a scan looks them up, the tree walk's ranges bit for
  // bit.
  const Map m = SlamLikeMap();
  WallIndexConfig walk, whole, split;
  walk.visible_sets_from = 0;
  walk.list_cast_up_to = 0;
  whole.visible_sets_from = split.visible_sets_from = 1;
  whole.visible_set_cell = split.visible_set_cell = 1.1;
  whole.visible_set_split_from = 0;
  split.visible_set_split_from = 40;
  const WallIndex tree(m, walk), a_index(m, whole), b_index(m, split);
  EXPECT_LT(b_index.MeanVisibleSetSize(), 0.9 * a_index.MeanVisibleSetSize());
  EXPECT_LT(b_index.max_visible_set_size(), a_index.max_visible_set_size());
  Lidar t(tree, LidarConfig{}), a(a_index, LidarConfig{}), b(b_index, LidarConfig{});
  std::vector<float> st(360), sa(360), sb(360);
  long long differing = 0, whole_items = 0, split_items = 0;
  for (const Pose& p : FreePoses(m, tree, 1500, 0.2, 12)) {
    t.Scan(p, st);
    a.Scan(p, sa);
    b.Scan(p, sb);
    whole_items += a.last_work().items;
    split_items += b.last_work().items;
    differing += std::memcmp(st.data(), sb.data(), sizeof(float) * 360) != 0;
    differing += std::memcmp(st.data(), sa.data(), sizeof(float) * 360) != 0;
  }
  EXPECT_EQ(differing, 0);
  EXPECT_LT(static_cast<double>(split_items), 0.9 * static_cast<double>(whole_items));
}

TEST(VisibleSets, ScansEqualTheTreeWalkInDoublePrecisionOnAMapTooBigForFloats) {
  // A 160 m x 160 m building at 0.4 m: its surfaces reach past kFloatFrameExtent from the centre,
  // so both casts work in double precision.
  constexpr int kSize = 400;
  const Map m = ParseRosMap("image: b.pgm\nresolution: 0.4\norigin: [0.0, 0.0, 0.0]\n", "b.yaml",
                            kSize, kSize, GenerateSlamImage(kSize, kSize, 0.4, 11));
  ASSERT_TRUE(WallIndex(m).float_edges().empty());
  ExpectSetsEqualTreeWalk(m, 2.0, 0.2);
}

// A scan of only the items that the full scan hits is the full scan, bit for bit; a scan of all
// but one of them differs; no items give no returns.
void ExpectScanOfHitItemsIsTheScan(const Map& map, const WallIndexConfig& config = {}) {
  const WallIndex index(map, config);
  Lidar lidar(index, LidarConfig{});
  std::vector<float> full(360), part(360);
  const std::vector<std::int32_t> all = index.AllItems();
  long long differing = 0, hits = 0, poses_with_hits = 0, unchanged_without_one = 0;
  for (const Pose& p : FreePoses(map, index, 30, 0.2, 7)) {
    lidar.Scan(p, full);
    // Every item alone: hit where it gives some beam the full scan's return.
    std::vector<std::int32_t> hit;
    for (const std::int32_t e : all) {
      lidar.ScanOnly(p, std::span(&e, 1), part);
      for (int i = 0; i < 360; ++i) {
        if (std::isfinite(full[i]) && part[i] == full[i]) {
          hit.push_back(e);
          break;
        }
      }
    }
    lidar.ScanOnly(p, hit, part);
    for (int i = 0; i < 360; ++i) differing += std::memcmp(&full[i], &part[i], sizeof(float)) != 0;
    // Every item at once (on the building, in pieces that fit the scratch table): the same scan.
    lidar.ScanOnly(p, all, part);
    for (int i = 0; i < 360; ++i) differing += std::memcmp(&full[i], &part[i], sizeof(float)) != 0;
    if (hit.empty()) continue;
    ++poses_with_hits;
    hits += static_cast<long long>(hit.size());
    hit.erase(hit.begin() + static_cast<std::ptrdiff_t>(hit.size() / 2));
    lidar.ScanOnly(p, hit, part);
    unchanged_without_one += std::memcmp(full.data(), part.data(), 360 * sizeof(float)) == 0;
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(poses_with_hits, 20);
  EXPECT_EQ(unchanged_without_one, 0);
  // A scan hits fewer items than the map holds.
  EXPECT_LT(hits, poses_with_hits * static_cast<long long>(all.size()));
  lidar.ScanOnly({1, 1, 0}, {}, part);
  for (int i = 0; i < 360; ++i) EXPECT_TRUE(std::isinf(part[i])) << i;
}

TEST(Lidar, ScansOnlyTheGivenItems) {
  // Single precision, from visible sets: a 20 m building; and without sets, cast by the tree,
  // whose scratch table holds only eight rows.
  ExpectScanOfHitItemsIsTheScan(SlamLikeMap());
  WallIndexConfig tree;
  tree.visible_sets_from = 0;
  tree.list_cast_up_to = 0;
  ExpectScanOfHitItemsIsTheScan(SlamLikeMap(), tree);
  // Double precision, cast whole: a wall and a post, and the large maze.
  ExpectScanOfHitItemsIsTheScan(ParseMap(kWallAndPost, "inline"));
  ExpectScanOfHitItemsIsTheScan(LoadMap(testing::SourcePath("maps/largemaze.yaml")));
}

TEST(WallIndex, KeepsSurfacesInSinglePrecisionNearTheCentre) {
  const Map m = SlamLikeMap();
  const WallIndex index(m);
  ASSERT_EQ(index.float_edges().size(), index.edges().size());
  const Vec2 o = index.float_origin();
  EXPECT_DOUBLE_EQ(o.x, 0.5 * (m.lower.x + m.upper.x));
  double worst = 0;
  for (size_t k = 0; k < index.edges().size(); ++k) {
    const WallIndex::Edge& g = index.edges()[k];
    const WallIndex::FloatEdge& f = index.float_edges()[k];
    worst = std::max({worst, std::abs(f.ax - (g.a.x - o.x)), std::abs(f.ay - (g.a.y - o.y)),
                      std::abs(f.ex - g.e.x), std::abs(f.ey - g.e.y)});
  }
  // The map spans 20 m: a float's half ulp at 10 m.
  EXPECT_LE(worst, 4.8e-7);
}

// 120 free-standing walls and 20 posts in a 15 m room.
Map FreeStandingWallsAndPosts() {
  std::string yaml = "walls:\n  - points: [[0, 0], [15, 0], [15, 15], [0, 15], [0, 0]]\n";
  Rng rng(8);
  for (int k = 0; k < 120; ++k) {
    yaml += "  - {center: [" + std::to_string(rng.Uniform(1, 14)) + ", " +
            std::to_string(rng.Uniform(1, 14)) +
            "], length: 0.9, angle: " + std::to_string(rng.Uniform(0, kPi)) + "}\n";
  }
  yaml += "obstacles:\n";
  for (int k = 0; k < 20; ++k) {
    yaml += "  - [" + std::to_string(rng.Uniform(1, 14)) + ", " +
            std::to_string(rng.Uniform(1, 14)) + ", 0.25]\n";
  }
  return ParseMap(yaml, "inline");
}

TEST(VisibleSets, ScansEqualTheTreeWalkAmongFreeStandingWallsAndPosts) {
  ExpectSetsEqualTreeWalk(FreeStandingWallsAndPosts(), 0.5, 0.2);
}

// A map without visible sets and of at most list_cast_up_to items is cast as one list of all its
// items, not by the tree walk: the same ranges bit for bit, without visiting a node.
TEST(Lidar, CastsAMidSizedMapWithoutSetsAsOneListLikeTheTreeWalk) {
  for (const Map& m : {SlamLikeMap(), FreeStandingWallsAndPosts()}) {
    WallIndexConfig walk, list;
    walk.visible_sets_from = list.visible_sets_from = 0;
    walk.list_cast_up_to = 0;
    list.list_cast_up_to = 1 << 20;
    const WallIndex a_index(m, walk), b_index(m, list);
    ASSERT_GT(a_index.edges().size() + m.circles.size(), 64u);  // not cast whole
    Lidar a(a_index, LidarConfig{}), b(b_index, LidarConfig{});
    std::vector<float> sa(360), sb(360);
    long long differing = 0, walk_nodes = 0, list_nodes = 0;
    for (const Pose& p : FreePoses(m, a_index, 1000, 0.2, 9)) {
      a.Scan(p, sa);
      b.Scan(p, sb);
      walk_nodes += a.last_work().nodes;
      list_nodes += b.last_work().nodes;
      EXPECT_EQ(b.last_work().items, static_cast<int>(b_index.AllItems().size()));
      for (int i = 0; i < 360; ++i) differing += std::memcmp(&sa[i], &sb[i], sizeof(float)) != 0;
    }
    EXPECT_EQ(differing, 0);
    EXPECT_GT(walk_nodes, 0);
    EXPECT_EQ(list_nodes, 0);
  }
  // The default threshold covers a generated occupancy-grid room, not a big building.
  EXPECT_GE(WallIndexConfig{}.list_cast_up_to, 600);
}

TEST(VisibleSets, FallBackToTheTreeWhereTheyDoNotApply) {
  const Map m = SlamLikeMap();
  WallIndexConfig off, on;
  off.visible_sets_from = 0;
  off.list_cast_up_to = 0;  // the tree walk
  on.visible_sets_from = 1;
  const WallIndex tree(m, off), sets(m, on);
  const std::int32_t *first = nullptr, *last = nullptr;
  // Off the grid, and nearer to a wall than range_min: no set.
  EXPECT_FALSE(sets.VisibleFrom({m.lower.x - 1, m.lower.y - 1}, 0.2, first, last));
  const Pose near = FreePoses(m, tree, 1, 0.05, 3).front();
  const double clearance = tree.Clearance({near.x, near.y});
  EXPECT_EQ(sets.VisibleFrom({near.x, near.y}, clearance + 0.01, first, last), false);
  // A LiDAR reaching further than the sets serve, or with range_min 0, scans the same either way.
  for (const double range_max : {10.0, 25.0}) {
    LidarConfig config;
    config.range_max = range_max;
    config.range_min = range_max > 20 ? 0.2 : 0.0;
    Lidar a(tree, config), b(sets, config);
    std::vector<float> sa(360), sb(360);
    for (const Pose& p : FreePoses(m, tree, 300, 0.02, 4)) {
      a.Scan(p, sa);
      b.Scan(p, sb);
      ASSERT_EQ(std::memcmp(sa.data(), sb.data(), sizeof(float) * 360), 0) << range_max;
    }
  }
}

TEST(VisibleSets, CellsAreTheSmallestWithinTheBuildBudget) {
  // A 20 m x 20 m building: the smallest automatic cell; the 60 m one, too many items for that
  // and, at the next rung, too many free cells (each costs its depth buffer besides its
  // candidates, kEstimatePerBuiltCell): two rungs up the ladder (0.25 m, 0.35 m, 0.5 m).
  const WallIndex small(SlamLikeMap());
  EXPECT_EQ(small.visible_set_cell(), kMinAutoVisibleSetCell);
  const Map big = GenerateBenchScene("slam60");
  const WallIndex large(big);
  EXPECT_NEAR(large.visible_set_cell(), 0.5, 0.01);
  EXPECT_LE(large.visible_set_cells(), 14400 * 1.02);
  // An explicit cell is kept.
  WallIndexConfig config;
  config.visible_set_cell = 0.4;
  EXPECT_EQ(WallIndex(SlamLikeMap(), config).visible_set_cell(), 0.4);
}

TEST(VisibleSets, AFineGridGetsCellsBelowTheUsualSmallest) {
  // The same kind of building at 2 cm (20 m x 20 m), turned 0.5 rad to the grid (its walls
  // staircases, as olin_ac109's; drawn square to it, its 156 surfaces are too few for sets to pay
  // at that rung): the rung below 0.25 m that keeps eight grid cells (0.18 m), and its scans are
  // the tree walk's bit for bit.
  constexpr int kSize = 1000;
  const Map fine =
      ParseRosMap("image: b.pgm\nresolution: 0.02\norigin: [0.0, 0.0, 0.0]\n", "b.yaml", kSize,
                  kSize, GenerateSlamImage(kSize, kSize, 0.02, 11, 0.5));
  const WallIndex index(fine);
  ASSERT_TRUE(index.has_visible_sets());
  EXPECT_NEAR(index.visible_set_cell(), kMinAutoVisibleSetCell / std::numbers::sqrt2, 1e-9);
  EXPECT_GE(index.visible_set_cell(), kGridCellsPerVisibleSetCell * 0.02);
  ExpectSetsEqualTreeWalk(fine, index.visible_set_cell(), 0.2);
  // At 5 cm the ladder starts at kMinAutoVisibleSetCell (CellsAreTheSmallestWithinTheBuildBudget).
}

// A ROS map in a wide border of unknown (a SLAM grid allocated far larger than what was seen),
// which the import makes solid: no surface on the image's edge (no one inside sees it), the
// cells it gets without the border (sets pay as densely where its items are), the same ranges.
TEST(VisibleSets, AMapInAWideUnknownBorderGetsTheCellsItGetsWithoutIt) {
  constexpr int kSize = 400;
  const std::vector<std::uint8_t> building = GenerateSlamImage(kSize, kSize, 0.05, 11);
  const auto padded = [&](int pad) {
    const int side = kSize + 2 * pad;
    std::vector<std::uint8_t> gray(static_cast<std::size_t>(side) * side, 205);
    for (int r = 0; r < kSize; ++r) {
      std::copy_n(building.begin() + static_cast<std::ptrdiff_t>(r) * kSize, kSize,
                  gray.begin() + static_cast<std::ptrdiff_t>(r + pad) * side + pad);
    }
    const std::string origin = std::to_string(-pad * 0.05);
    return ParseRosMap(
        "image: b.pgm\nresolution: 0.05\norigin: [" + origin + ", " + origin + ", 0.0]\n", "b.yaml",
        side, side, gray);
  };
  const Map near = padded(2), wide = padded(400);  // 20.2 m and 60 m across
  ASSERT_EQ(near.import.edge_cells, 0);
  EXPECT_EQ(near.surfaces.size(), wide.surfaces.size());
  for (const Surface& s : wide.surfaces) {
    for (const Vec2 p : {s.a, s.b}) {
      ASSERT_GT(std::min({p.x - wide.lower.x, p.y - wide.lower.y, wide.upper.x - p.x,
                          wide.upper.y - p.y}),
                1.0);
    }
  }
  const WallIndex a(near), b(wide);
  ASSERT_TRUE(a.has_visible_sets());
  EXPECT_EQ(a.visible_set_cell(), kMinAutoVisibleSetCell);
  EXPECT_EQ(b.visible_set_cell(), a.visible_set_cell());
  Lidar la(a, LidarConfig{}), lb(b, LidarConfig{});
  std::vector<float> ra(360), rb(360);
  for (const Pose& p : FreePoses(near, a, 200, 0.2, 5)) {
    la.Scan(p, ra);
    lb.Scan(p, rb);
    ASSERT_EQ(ra, rb);
  }
}

TEST(VisibleSets, AreSkippedWhereTheyCannotPay) {
  // 80 short walls spread over 400 m x 400 m: even at the largest automatic cell (2 m) a grid of
  // 40,000 cells for almost nothing in each (a fuzz finding, as a ROS map rotated into a huge
  // bounding box). The tree serves it.
  std::string yaml = "walls:\n";
  Rng rng(4);
  for (int k = 0; k < 80; ++k) {
    yaml += "  - {center: [" + std::to_string(rng.Uniform(0, 400)) + ", " +
            std::to_string(rng.Uniform(0, 400)) + "], length: 1.0, angle: 0.3}\n";
  }
  const Map m = ParseMap(yaml, "sparse");
  const WallIndex index(m);
  EXPECT_GE(index.edges().size() + m.circles.size(), 65u);
  EXPECT_FALSE(index.has_visible_sets());
  EXPECT_EQ(index.visible_set_build_s(), 0.0);
}

TEST(Lidar, AgreesWithBox2DRayCastOnASlamLikeMap) {
  CompareWithBox2D(SlamLikeMap("simplify: 0\n"), 60, 10.0);
}

// The default import keeps the LiDAR's surfaces within one cell of the occupied cells (Box2D's
// boxes): every return of ours lies within a cell of a solid's boundary, every return of Box2D's
// within a cell of our surfaces, and a beam returns in both casts or in neither, apart from
// beams that pass within a cell of a corner or through a gap of a few cells, which the one-cell
// tolerance may narrow or widen (0.2 % of the beams here).
// The cast is chosen up front from the map and its index, and says which it is (the bench
// reports it per map).
TEST(Lidar, SaysWhichCastItChoseUpFront) {
  const Map small = ParseMap(kWallAndPost, "inline");
  const WallIndex small_index(small);
  EXPECT_STREQ(Lidar(small_index, LidarConfig{}).path(), "whole list");
  const Map m = SlamLikeMap();
  const WallIndex with_sets(m);
  ASSERT_TRUE(with_sets.has_visible_sets());
  EXPECT_STREQ(Lidar(with_sets, LidarConfig{}).path(), "visible sets");
  // A range beyond what the sets serve: the tree.
  LidarConfig far;
  far.range_max = with_sets.visible_set_range() + 1;
  EXPECT_STREQ(Lidar(with_sets, far).path(), "tree");
  // Without sets: one list of at most list_cast_up_to items, else the tree.
  WallIndexConfig no_sets;
  no_sets.visible_sets_from = 0;
  ASSERT_LE(with_sets.edges().size() + m.circles.size(),
            static_cast<std::size_t>(no_sets.list_cast_up_to));
  const WallIndex list(m, no_sets);
  EXPECT_STREQ(Lidar(list, LidarConfig{}).path(), "list");
  no_sets.list_cast_up_to = 0;
  const WallIndex tree(m, no_sets);
  EXPECT_STREQ(Lidar(tree, LidarConfig{}).path(), "tree");
}

TEST(Lidar, AgreesWithBox2DWithinOneCellOnTheDefaultImport) {
  const Map m = SlamLikeMap();
  ASSERT_EQ(m.import.simplify, 0.05);
  const WallIndex index(m);
  const LidarConfig cfg;
  const World world(m, WorldConfig{});
  Lidar lidar(index, cfg);
  std::vector<float> ours(cfg.num_beams), theirs(cfg.num_beams);
  double worst_ours = 0, worst_theirs = 0;
  long long compared = 0, one_sided = 0;
  for (const Pose& p : FreePoses(m, index, 40, 0.3, 13)) {
    lidar.Scan(p, ours);
    Box2DScan(world, p, cfg, theirs);
    for (int i = 0; i < cfg.num_beams; ++i) {
      const double a = p.yaw + cfg.angle_min + i * cfg.angle_increment;
      const auto at = [&](float r) { return Vec2{p.x + r * std::cos(a), p.y + r * std::sin(a)}; };
      if (std::isfinite(ours[i])) {
        worst_ours = std::max(worst_ours, std::abs(ClearanceBruteForce(m, at(ours[i]))));
      }
      if (std::isfinite(theirs[i])) {
        double nearest = 1e9;
        const Vec2 q = at(theirs[i]);
        for (const WallIndex::Edge& g : index.edges()) {
          const double len2 = g.e.x * g.e.x + g.e.y * g.e.y;
          const double u =
              std::clamp(((q.x - g.a.x) * g.e.x + (q.y - g.a.y) * g.e.y) / len2, 0.0, 1.0);
          nearest = std::min(nearest, std::hypot(q.x - g.a.x - u * g.e.x, q.y - g.a.y - u * g.e.y));
        }
        worst_theirs = std::max(worst_theirs, nearest);
      }
      // A return near the end of the range may fall beyond it in the other cast.
      const float r = std::isfinite(ours[i]) ? ours[i] : theirs[i];
      one_sided += std::isfinite(ours[i]) != std::isfinite(theirs[i]) &&
                   r < static_cast<float>(cfg.range_max) - 0.5f;
      ++compared;
    }
  }
  EXPECT_LE(worst_ours, 0.05 + 1e-4);
  EXPECT_LE(worst_theirs, 0.05 + 1e-4);
  EXPECT_LE(one_sided, compared / 200);
}

TEST(Lidar, AgreesWithADoublePrecisionCastOnA60mBuilding) {
  // Box2D keeps world coordinates in float32: 60 m from the origin its own error near grazing
  // exceeds 1e-4 m, so away from grazing (5 degrees) and against an exact cast instead. This map
  // is cast in single precision (float surfaces relative to its centre): a float's rounding on a
  // long wall, a few 1e-6 m across it, grows to 5-8e-5 m along a beam 1 degree from grazing.
  // The bench's slam60 image, imported with exact cell edges (Box2D casts on the cells).
  const Map m =
      ParseRosMap("image: b.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nsimplify: 0\n",
                  "b.yaml", 1200, 1200, GenerateSlamImage(1200, 1200, 0.05, 60));
  const WallIndex index(m);
  ASSERT_FALSE(index.float_edges().empty());
  const Agreement a =
      wallfollow::CompareWithBox2D(m, index, LidarConfig{}, FreePoses(m, index, 40, 0.3, 9));
  EXPECT_EQ(a.return_mismatches, 0);
  EXPECT_LE(a.max_abs_diff_steep, 1e-4);
  EXPECT_LE(a.max_abs_diff_exact, 1e-4);
  EXPECT_GT(a.compared, 40 * 300);
}

}  // namespace
}  // namespace wallfollow
