#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <wallfollow/figures.hpp>
#include <wallfollow/image.hpp>
#include <wallfollow/map_loader.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

// A 0.2 m thick wall along y = 0 from x = -1 to 4.
constexpr const char* kWall = R"(
walls:
  - {points: [[-1, 0], [4, 0]], thickness: 0.2}
tasks:
  - {name: line, start: [0, 1, 0], goal: [3, 1, 0.3], time_limit: 10}
)";

bool IsWhite(const std::uint8_t* p) { return p[0] > 245 && p[1] > 245 && p[2] > 245; }
bool IsDark(const std::uint8_t* p) { return p[0] < 90 && p[1] < 90 && p[2] < 90; }

class Figures : public ::testing::Test {
 protected:
  // The renderer must never need a display.
  void SetUp() override { unsetenv("DISPLAY"); }
  testing::TempDir dir_;
};

TEST_F(Figures, TrajectoryPixelsShowWallsPathAndBackground) {
  const Map map = ParseMap(kWall, "wall");
  const Task& task = map.tasks[0];
  TaskResult result;
  result.name = task.name;
  for (int k = 0; k <= 30; ++k) result.trajectory.push_back({0.1 * k, 1.0, 0.0});
  result.steps = 30;
  result.sim_time_s = 3.0;
  result.reached_goal = result.success = true;
  WriteTrajectoryFigure(dir_ / "t.png", map, task, result);

  const RgbImage img = ReadPng(dir_ / "t.png");
  const PixelFrame f = TrajectoryFrame(task, result);
  ASSERT_EQ(img.width, f.width);
  ASSERT_EQ(img.height, f.height);
  auto px = [&](double x, double y) {
    return img.at(static_cast<int>(std::lround(f.PixelX(x))),
                  static_cast<int>(std::lround(f.PixelY(y))));
  };
  // Wall pixels are dark along the wall's centreline.
  for (double x : {-0.5, 0.5, 2.0, 3.5}) EXPECT_TRUE(IsDark(px(x, 0.0))) << "wall at x=" << x;
  // The path is coloured (neither background nor wall) where the robot went.
  for (double x : {0.5, 1.5, 2.5}) {
    const std::uint8_t* p = px(x, 1.0);
    EXPECT_FALSE(IsWhite(p)) << "path at x=" << x;
    EXPECT_FALSE(IsDark(p) && p[0] == p[1] && p[1] == p[2]) << "path at x=" << x;
  }
  // The path changes colour with time (viridis: purple early, yellow late).
  EXPECT_GT(px(2.9, 1.0)[1], px(0.2, 1.0)[1] + 40);
  // Background elsewhere: between the wall and the path, and below the wall.
  EXPECT_TRUE(IsWhite(px(1.5, 0.5)));
  EXPECT_TRUE(IsWhite(px(1.5, -0.6)));
}

TEST_F(Figures, CollisionIsMarkedInRed) {
  const Map map = ParseMap(kWall, "wall");
  TaskResult result;
  for (int k = 0; k <= 10; ++k) result.trajectory.push_back({1.0, 1.0 - 0.07 * k, -1.57});
  result.collided = true;
  WriteTrajectoryFigure(dir_ / "c.png", map, map.tasks[0], result);
  const RgbImage img = ReadPng(dir_ / "c.png");
  const PixelFrame f = TrajectoryFrame(map.tasks[0], result);
  const int cx = static_cast<int>(std::lround(f.PixelX(1.0))),
            cy = static_cast<int>(std::lround(f.PixelY(0.3)));
  int red = 0;
  for (int dy = -10; dy <= 10; ++dy) {
    for (int dx = -10; dx <= 10; ++dx) {
      const std::uint8_t* p = img.at(cx + dx, cy + dy);
      red += p[0] > 180 && p[1] < 90 && p[2] < 90 ? 1 : 0;
    }
  }
  EXPECT_GT(red, 20);
}

TEST_F(Figures, HeatmapIsBrightWhereTheRobotWent) {
  const Map map = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  FigureRecorder rec(map);
  for (int k = 0; k < 5000; ++k) rec.OnStep({-3.0 + 6.0 * (k % 100) / 100.0, -3.0, 0.0}, 40);
  VisitGrid grid = rec.grid();
  EXPECT_GT(grid.at(static_cast<int>((0.0 - grid.origin().x) / grid.cell()),
                    static_cast<int>((-3.0 - grid.origin().y) / grid.cell())),
            0u);
  WriteHeatmapFigure(dir_ / "h.png", map, grid);
  const RgbImage img = ReadPng(dir_ / "h.png");
  EXPECT_GT(img.width, 600);
  // Somewhere bright (visited) and mostly dark (unvisited) inside the plot.
  int bright = 0, dark = 0;
  for (int y = 60; y < 700; ++y) {
    for (int x = 40; x < 680; ++x) {
      const std::uint8_t* p = img.at(x, y);
      bright += p[0] > 200 && p[1] > 120 ? 1 : 0;
      dark += p[0] < 20 && p[1] < 20 ? 1 : 0;
    }
  }
  EXPECT_GT(bright, 50);
  EXPECT_GT(dark, 100000);
}

TEST_F(Figures, RewardQTableAndCurveFiguresDecode) {
  std::vector<EpisodeRecord> episodes(50);
  for (int k = 0; k < 50; ++k) {
    episodes[k].episode = k;
    episodes[k].episode_return = k < 40 ? -10000 : 60000;
  }
  WriteRewardFigure(dir_ / "r.png", episodes, 50000, 44);
  EXPECT_EQ(ReadPng(dir_ / "r.png").width, 1000);

  std::vector<QSnapshot> snaps(3);
  for (int k = 0; k < 3; ++k) {
    snaps[k].episode = 10 * k;
    for (int s = 0; s < kNumStates; ++s) snaps[k].greedy[s] = s < 20 * k ? s % 9 : -1;
  }
  WriteQTableEvolutionFigure(dir_ / "q.png", snaps, ActionSet{});
  const RgbImage q = ReadPng(dir_ / "q.png");
  EXPECT_GT(q.height, 81 * 10);

  std::vector<CurvePoint> curve(30);
  for (int k = 0; k < 30; ++k) {
    curve[k] = {k,        10,      -10000.0 + 2000 * k, -10000.0 + 2000 * k,
                -12000.0, 60000.0, -11000.0 + 2000 * k, -9000.0 + 2000 * k,
                k / 30.0};
  }
  WriteCurveFigure(dir_ / "curve.png", curve, 50000);
  EXPECT_EQ(ReadPng(dir_ / "curve.png").height, 560);
}

TEST_F(Figures, UnwritablePathIsAnError) {
  std::vector<EpisodeRecord> episodes(3);
  EXPECT_ANY_THROW(WriteRewardFigure(dir_ / "no/such/dir/r.png", episodes, 50000, -1));
}

}  // namespace
}  // namespace wallfollow
