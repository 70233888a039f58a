#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/lidar.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/wall_index.hpp>
#include <wallfollow/world.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kStraightFast = 7;  // v = 0.8, w = 0
constexpr int kTurnLeftSlow = 2;  // v = 0.2, w = +pi/4

constexpr const char* kCorridor = R"(
wall_thickness: 0.1
walls:
  - points: [[-10, 0], [10, 0]]
  - points: [[-10, 3], [10, 3]]
starts:
  - [0, 1.5, 0]
)";

struct Fixture {
  Map map = ParseMap(kCorridor, "corridor");
  WallIndex index{map};
};

TEST(Env, APoseFloat32CannotHoldIsRefusedBeforeBox2DSeesIt) {
  Fixture f;
  Env env(f.index, EnvConfig{});
  EXPECT_THROW(env.ResetTo({0, 1.5, 1e300}), InputError);
  EXPECT_THROW(env.ResetTo({std::nan(""), 1.5, 0}), InputError);
  EXPECT_THROW(env.ResetTo({2e4, 1.5, 0}), InputError);
  env.ResetTo({0, 1.5, 0});  // and the env is still usable
  EXPECT_NEAR(env.pose().y, 1.5, 1e-6);
}

TEST(Env, DrivesAtTheCommandedVelocity) {
  Fixture f;
  Env env(f.index, EnvConfig{});
  env.ResetTo({0, 1.5, 0});
  for (int k = 0; k < 10; ++k) env.Step(kStraightFast);
  EXPECT_NEAR(env.pose().x, 0.8, 1e-4);
  EXPECT_NEAR(env.pose().y, 1.5, 1e-5);
  EnvConfig four;
  four.world.substeps = 4;
  Env fine(f.index, four);
  fine.ResetTo({0, 1.5, 0});
  for (int k = 0; k < 10; ++k) fine.Step(kTurnLeftSlow);
  EXPECT_NEAR(fine.pose().yaw, kPi / 4, 1e-4);
  // Each 0.025 s sub-step moves along the heading it starts with (40 sub-steps in 1 s).
  double x = 0, y = 1.5;
  for (int k = 0; k < 40; ++k) {
    x += 0.025 * 0.2 * std::cos(k * 0.025 * kPi / 4);
    y += 0.025 * 0.2 * std::sin(k * 0.025 * kPi / 4);
  }
  EXPECT_NEAR(fine.pose().x, x, 1e-5);
  EXPECT_NEAR(fine.pose().y, y, 1e-5);
  EXPECT_EQ(fine.steps(), 10);
}

// Where no wall is within reach of a step, World::Step skips Box2D's continuous collision: the
// robot moves exactly as with it, and where one is (a wall ahead) it still stops there.
TEST(World, StepsOutOfReachOfTheWallsMoveAsWithContinuousCollision) {
  const Map m = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  World a(m, WorldConfig{}), b(m, WorldConfig{});
  const Pose start{0.0, -3.25, 0.0};  // 0.71 m from the bottom wall
  a.Reset(start);
  b.Reset(start);
  for (int k = 0; k < 40; ++k) {
    const double v = 0.3, w = 0.4 * std::sin(0.3 * k);
    // The bound passed must hold: the robot is at least 0.5 m from every wall before the step.
    ASSERT_GE(ClearanceBruteForce(m, {b.pose().x, b.pose().y}), 0.5) << k;
    a.Step(v, w);
    b.Step(v, w, 0.5);
    const Pose pa = a.pose(), pb = b.pose();
    EXPECT_EQ(std::memcmp(&pa, &pb, sizeof pa), 0) << k;
  }
  // Driven at the right wall (its face at x = 3.96) from 0.3 m at 4 m/s, 0.4 m in the period:
  // within reach, so the time of impact stops the robot at the face instead of inside the wall.
  World c(m, WorldConfig{});
  c.Reset({3.66, -3.0, 0.0});
  c.Step(4.0, 0.0, 0.3);
  EXPECT_LT(c.pose().x, 3.96 - 0.09);
}

TEST(Env, CollidesWhenTheCentreComesWithinThirtyCentimetres) {
  Fixture f;
  Env env(f.index, EnvConfig{});
  // Heading straight down at the wall face y = 0.05, starting 0.75 m above it.
  env.ResetTo({0, 0.8, -kPi / 2});
  int steps = 0;
  bool collided = false;
  while (!collided && steps < 20) {
    collided = env.Step(kStraightFast).collided;
    ++steps;
  }
  EXPECT_TRUE(collided);
  // 0.08 m per step: after 5 steps the centre is 0.35 m above the face, after 6 it is 0.27 m.
  EXPECT_EQ(steps, 6);
  EXPECT_TRUE(env.Collides({0, 0.34}));
  EXPECT_FALSE(env.Collides({0, 0.36}));
}

TEST(Env, CollisionStepCarriesThePenalty) {
  Fixture f;
  Env env(f.index, EnvConfig{});
  env.ResetTo({0, 0.4, -kPi / 2});
  const StepResult r = env.Step(kStraightFast);
  EXPECT_TRUE(r.collided);
  EXPECT_LE(r.reward, -10000);
}

TEST(Env, EpisodesDoNotDependOnHistory) {
  Fixture f;
  Env fresh(f.index, EnvConfig{});
  Env used(f.index, EnvConfig{});
  used.ResetTo({2, 0.5, -1.0});
  for (int k = 0; k < 30; ++k) used.Step(k % 9);
  const Pose start{-1, 1.2, 0.3};
  fresh.ResetTo(start);
  used.ResetTo(start);
  for (int k = 0; k < 50; ++k) {
    const StepResult a = fresh.Step((k * 5) % 9);
    const StepResult b = used.Step((k * 5) % 9);
    ASSERT_EQ(a.reward, b.reward);
    ASSERT_EQ(fresh.pose().x, used.pose().x);
    ASSERT_EQ(fresh.pose().yaw, used.pose().yaw);
  }
}

TEST(Env, RandomSpawnsKeepTheirClearance) {
  Fixture f;
  EnvConfig cfg;
  cfg.spawn = SpawnMode::kRandom;
  Env env(f.index, cfg);
  Rng rng(9);
  for (int k = 0; k < 200; ++k) {
    env.Reset(rng);
    EXPECT_GE(ClearanceBruteForce(f.map, {env.pose().x, env.pose().y}), 0.6 - 1e-6);
  }
}

// A grid map draws random spawns in the clearance cells that can hold one, still uniformly over
// the points at least spawn_clearance from the walls: two rooms (one open to the image's right
// edge, beyond which is free) get spawns in proportion to those points' areas.
TEST(Env, RandomSpawnsOnAGridMapAreUniformOverTheFreePoints) {
  const int w = 100, h = 60;  // 5 m x 3 m at 5 cm
  std::vector<std::uint8_t> gray(w * h, 0);
  for (int y = 2; y < h - 2; ++y) {
    for (int x = 2; x < w; ++x) {
      if (x < 38 || x >= 42) gray[y * w + x] = 254;  // room A: x in [0.1, 1.9] m, B: from 2.1 m
    }
  }
  const Map map = ParseRosMap("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nunknown: free\n",
                              "m.yaml", w, h, gray);
  const WallIndex index(map);
  EnvConfig cfg;
  cfg.spawn = SpawnMode::kRandom;
  Env env(index, cfg);
  Rng rng(5);
  const int n = 4000;
  int in_b = 0;
  double x_b = 0;
  for (int k = 0; k < n; ++k) {
    const Pose p = env.RandomFreePose(rng);
    ASSERT_GE(ClearanceBruteForce(map, {p.x, p.y}), cfg.spawn_clearance);
    ASSERT_LT(p.x, map.upper.x);
    if (p.x > 2.0) ++in_b, x_b += p.x;
  }
  // Points 0.6 m from the walls: A 0.6 m x 1.6 m, B from 2.7 m to the bound at 5 m, 1.6 m high.
  const double area_a = 0.6 * 1.6, area_b = 2.3 * 1.6;
  EXPECT_NEAR(static_cast<double>(in_b) / n, area_b / (area_a + area_b), 0.03);
  EXPECT_NEAR(x_b / in_b, 0.5 * (2.7 + 5.0), 0.05);
}

// A ROS map whose origin turns it by 0.6 rad: its bounding box is twice its image, and a random
// spawn in the box's corners would start the robot outside the map (half of them did).
TEST(Env, RandomSpawnsOfAYawedGridMapKeepInsideItsImage) {
  const int n = 40;
  std::vector<std::uint8_t> gray(n * n, 254);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i == 0 || j == 0 || i == n - 1 || j == n - 1) gray[j * n + i] = 0;
    }
  }
  const Map map =
      ParseRosMap("image: m.pgm\nresolution: 0.25\norigin: [-5, -5, 0.6]\nunknown: free\n",
                  "m.yaml", n, n, gray);
  ASSERT_EQ(map.area.size(), 4u);
  EXPECT_FALSE(InArea(map, map.lower));
  EXPECT_TRUE(
      InArea(map, {0.5 * (map.area[0].x + map.area[2].x), 0.5 * (map.area[0].y + map.area[2].y)}));
  const WallIndex index(map);
  EnvConfig cfg;
  cfg.spawn = SpawnMode::kRandom;
  Env env(index, cfg);
  Rng rng(3);
  for (int k = 0; k < 300; ++k) {
    env.Reset(rng);
    ASSERT_TRUE(InArea(map, {env.pose().x, env.pose().y})) << k;
  }
}

TEST(Env, OriginModeUsesTheFirstStart) {
  Fixture f;
  EnvConfig cfg;
  cfg.spawn = SpawnMode::kOrigin;
  Env env(f.index, cfg);
  Rng rng(1);
  env.Reset(rng);
  EXPECT_NEAR(env.pose().x, 0, 1e-6);
  EXPECT_NEAR(env.pose().y, 1.5, 1e-6);
}

TEST(Env, StartsSpawnOnAMapWithoutStartsIsRandom) {
  const Map map =
      ParseMap("walls:\n  - points: [[-3, -3], [3, -3], [3, 3], [-3, 3], [-3, -3]]\n", "room");
  const WallIndex index(map);
  EnvConfig cfg;
  cfg.spawn = SpawnMode::kStarts;
  Env env(index, cfg);
  Rng a(1), b(2);
  env.Reset(a);
  const Pose first = env.pose();
  env.Reset(b);
  EXPECT_NE(first.x, env.pose().x);
  EXPECT_GE(ClearanceBruteForce(map, {env.pose().x, env.pose().y}), cfg.spawn_clearance);
  cfg.spawn = SpawnMode::kOrigin;
  Env origin(index, cfg);
  EXPECT_THROW(origin.Reset(a), InputError);
}

// With range noise and dropout, an environment's scans are its LiDAR's noisy scans from the
// stream ResetTo seeds, whether or not they are read.
TEST(Env, ANoisyScanReadsAsTheLidarsNoisyScan) {
  Fixture f;
  EnvConfig c;
  c.lidar.noise_stddev = 0.03;
  c.lidar.dropout = 0.1;
  Env env(f.index, c), unread(f.index, c);
  Lidar lidar(f.index, c.lidar);
  Rng rng(77);
  std::vector<float> want(360);
  env.ResetTo({0, 1.2, 0.3}, 77);
  unread.ResetTo({0, 1.2, 0.3}, 77);
  for (int step = 0; step < 40; ++step) {
    lidar.Scan(env.pose(), want, &rng);
    const auto got = env.scan();
    ASSERT_EQ(std::memcmp(want.data(), got.data(), want.size() * sizeof(float)), 0) << step;
    const StepResult a = env.Step(kTurnLeftSlow), b = unread.Step(kTurnLeftSlow);
    EXPECT_EQ(a.observation->state(), b.observation->state());
    EXPECT_EQ(a.observation->front, b.observation->front);
    EXPECT_EQ(a.observation->phi, b.observation->phi);
    EXPECT_EQ(a.reward, b.reward);
  }
  const auto a = env.scan(), b = unread.scan();
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace wallfollow
