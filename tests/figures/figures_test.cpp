#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <wallfollow/env.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/image.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/wall_index.hpp>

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
// White, or the light metre grid drawn under the data.
bool IsBackground(const std::uint8_t* p) {
  return IsWhite(p) || (p[0] == 225 && p[1] == 225 && p[2] == 225);
}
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
  EXPECT_TRUE(IsBackground(px(1.3, 0.5)));
  EXPECT_TRUE(IsBackground(px(1.3, -0.6)));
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
  EXPECT_EQ(ReadPng(dir_ / "curve.png").height, kLineFigureHeight);
}

// The pixel of data value (x, y) in a per-episode figure, with the figure's own layout.
struct LinePlotPixels {
  double x1, lo, hi;
  int X(double x) const {
    return static_cast<int>(
        std::lround(kLinePlot.left + x / x1 * (kLinePlot.right - kLinePlot.left)));
  }
  int Y(double y) const {
    return static_cast<int>(
        std::lround(kLinePlot.bottom - (y - lo) / (hi - lo) * (kLinePlot.bottom - kLinePlot.top)));
  }
};

// Whether a pixel within `r` of (x, y) is not white.
bool InkNear(const RgbImage& img, int x, int y, int r = 2) {
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (!IsWhite(img.at(x + dx, y + dy))) return true;
    }
  }
  return false;
}

TEST_F(Figures, RewardCurveStaysVisibleEverywhereInThePlot) {
  // Returns that stay low for 90 episodes, where the old legend sat, then reach the threshold.
  std::vector<EpisodeRecord> episodes(200);
  for (int k = 0; k < 200; ++k) {
    episodes[k].episode = k;
    episodes[k].episode_return = k < 90 ? -10000.0 + 20.0 * k : 50000.0;
  }
  WriteRewardFigure(dir_ / "r.png", episodes, 50000, -1);
  const RgbImage img = ReadPng(dir_ / "r.png");
  ASSERT_EQ(img.width, kLineFigureWidth);
  const double pad = kLinePlotPad * (60000.0 + 1);
  const LinePlotPixels px{199, -10000 - pad, 50000 + pad};
  for (int k = 2; k < 88; k += 3) {
    EXPECT_TRUE(InkNear(img, px.X(k), px.Y(episodes[k].episode_return))) << "episode " << k;
    // Just above the curve, the plot is empty: nothing is drawn over the data area there.
    const int above = px.Y(episodes[k].episode_return) - 40;
    const std::uint8_t* p = img.at(px.X(k), above);
    EXPECT_TRUE(IsBackground(p)) << "episode " << k;
  }
}

TEST_F(Figures, TheKeptTableIsTheLastColumnUnderItsOwnEpisode) {
  const Map map = ParseMap(kWall, "wall");
  QTable learner, kept;
  learner.at(40, 2) = 1;  // the learner's last table turns left in state 40
  kept.at(40, 6) = 1;     // the kept one, from episode 12, turns right
  FigureRecorder rec(map);
  rec.OnStep({0, 1, 0}, 40);
  EpisodeRecord record;
  for (int e = 0; e < 25; ++e) {
    record.episode = e;
    rec.OnEpisode(record, e < 13 ? kept : learner);
  }
  rec.Finish(24, kept, 12);
  ASSERT_EQ(rec.snapshots().size(), 4u);  // episodes 0, 10, 20, then the kept table
  const QSnapshot& last = rec.snapshots().back();
  EXPECT_TRUE(last.kept);
  EXPECT_EQ(last.episode, 12);
  EXPECT_EQ(last.greedy[40], 6);
  EXPECT_EQ(last.greedy[41], -1);  // never visited
  EXPECT_FALSE(rec.snapshots()[2].kept);
  // Without a kept table the last episode's table closes the figure, as before.
  FigureRecorder plain(map);
  for (int e = 0; e < 25; ++e) {
    record.episode = e;
    plain.OnEpisode(record, learner);
  }
  plain.Finish(24, learner);
  EXPECT_EQ(plain.snapshots().back().episode, 24);
  EXPECT_FALSE(plain.snapshots().back().kept);
  WriteQTableEvolutionFigure(dir_ / "q.png", rec.snapshots(), ActionSet{});
  EXPECT_GT(ReadPng(dir_ / "q.png").height, 81 * 10);
}

TEST_F(Figures, RewardFigureMarksTheKeptTablesEpisode) {
  std::vector<EpisodeRecord> episodes(200);
  for (int k = 0; k < 200; ++k) {
    episodes[k].episode = k;
    episodes[k].episode_return = 20000;
  }
  const auto purple_in_column = [](const RgbImage& img, int x) {
    int n = 0;
    for (int y = static_cast<int>(kLinePlot.top); y < static_cast<int>(kLinePlot.bottom); ++y) {
      for (int dx = -1; dx <= 1; ++dx) {
        const std::uint8_t* p = img.at(x + dx, y);
        n += p[0] > 120 && p[0] < 175 && p[1] < 130 && p[2] > 160 ? 1 : 0;
      }
    }
    return n;
  };
  const LinePlotPixels px{199, 0, 1};
  WriteRewardFigure(dir_ / "kept.png", episodes, 50000, -1, {}, 150);
  WriteRewardFigure(dir_ / "none.png", episodes, 50000, -1);
  EXPECT_GT(purple_in_column(ReadPng(dir_ / "kept.png"), px.X(150)), 100);
  EXPECT_EQ(purple_in_column(ReadPng(dir_ / "none.png"), px.X(150)), 0);
}

TEST_F(Figures, CurveBandsAndThresholdLabelAreDrawn) {
  std::vector<CurvePoint> curve(100);
  for (int k = 0; k < 100; ++k) {
    curve[k].episode = k;
    curve[k].mean = -8000.0 + 50.0 * k;
    curve[k].ci95_lo = curve[k].mean - 500;
    curve[k].ci95_hi = curve[k].mean + 500;
    curve[k].p2_5 = curve[k].mean - 1500;
    curve[k].p97_5 = curve[k].mean + 1500;
  }
  WriteCurveFigure(dir_ / "c.png", curve, 50000);
  const RgbImage img = ReadPng(dir_ / "c.png");
  double lo = -9500, hi = 50000;
  const double pad = kLinePlotPad * (hi - lo + 1);
  const LinePlotPixels px{99, lo - pad, hi + pad};
  for (int k = 3; k < 97; k += 7) {
    const std::uint8_t* p = img.at(px.X(k), px.Y(curve[k].mean));
    EXPECT_TRUE(p[2] > 120 && p[0] < 60) << "mean line at episode " << k;
  }
  // The threshold is labelled in the right margin, in its red.
  int red = 0;
  for (int y = px.Y(50000) - 16; y < px.Y(50000) + 16; ++y) {
    for (int x = static_cast<int>(kLinePlot.right) + 6; x < kLineFigureWidth; ++x) {
      const std::uint8_t* p = img.at(x, y);
      red += p[0] > 180 && p[1] < 90 ? 1 : 0;
    }
  }
  EXPECT_GT(red, 30);
}

TEST_F(Figures, WallsBeyondTheViewNeverCrossTitleOrLegend) {
  // A wall far longer than the view, running under the title band and the legend column.
  const Map map = ParseMap(R"(
walls:
  - {points: [[-100, 0], [100, 0]]}
  - {points: [[5, -100], [5, 100]]}
tasks:
  - {name: long, start: [0, 0.75, 0], goal: [3, 0.75, 0.3], time_limit: 10}
)",
                           "long");
  TaskResult result;
  for (int k = 0; k <= 30; ++k) result.trajectory.push_back({0.1 * k, 0.75, 0.0});
  WriteTrajectoryFigure(dir_ / "t.png", map, map.tasks[0], result);
  const RgbImage img = ReadPng(dir_ / "t.png");
  const auto is_wall = [&](int x, int y) {
    const std::uint8_t* p = img.at(x, y);
    return p[0] == 60 && p[1] == 60 && p[2] == 60;
  };
  int outside = 0, inside = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const bool in_plot = x > kTrajectoryLeft && x < kTrajectoryLeft + kTrajectoryPlot &&
                           y > kTrajectoryTop && y < kTrajectoryTop + kTrajectoryPlot;
      (in_plot ? inside : outside) += is_wall(x, y) ? 1 : 0;
    }
  }
  EXPECT_GT(inside, 1000);
  EXPECT_EQ(outside, 0);
}

TEST_F(Figures, MapPreviewShowsStartsAndTasks) {
  const Map map = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  WriteMapFigure(dir_ / "m.png", map);
  const RgbImage img = ReadPng(dir_ / "m.png");
  int green = 0, blue = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      green += p[0] == 44 && p[1] == 160 && p[2] == 44 ? 1 : 0;
      blue += p[0] == 31 && p[1] == 119 && p[2] == 180 ? 1 : 0;
    }
  }
  EXPECT_GT(green, 8 * 30);  // eight start triangles and the task's start
  EXPECT_GT(blue, 100);      // the goal circle and its label
}

TEST_F(Figures, MapPreviewDrawsTheSuggestedTasksGoals) {
  const Map map = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  const auto blue_in = [](const RgbImage& img) {
    int blue = 0;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        const std::uint8_t* p = img.at(x, y);
        blue += p[0] == 31 && p[1] == 119 && p[2] == 180 ? 1 : 0;
      }
    }
    return blue;
  };
  const Pose start{-3.25, -2.5, 1.57};
  WriteMapFigure(dir_ / "plain.png", map, nullptr, {start});
  WriteMapFigure(dir_ / "goal.png", map, nullptr, {start},
                 {Task{"suggested_0", start, Circle{{-3.25, 1.0}, 0.5}, 60}});
  // A goal circle of 0.5 m is over 50 pixels of blue ring more than the preview without it.
  EXPECT_GT(blue_in(ReadPng(dir_ / "goal.png")), blue_in(ReadPng(dir_ / "plain.png")) + 50);
}

TEST(HeatmapCaption, SaysHowManyEpisodesTheHeatmapCountsWhenTrainingRanElsewhereToo) {
  WorldTally map;
  map.episodes = 330;
  WorldTally generated;
  generated.generated = true;
  generated.episodes = 1395;
  EXPECT_EQ(HeatmapCaption({map, generated}),
            "330 of the 1725 episodes ran on this map; the others' positions are not counted");
  // The report's recipe trains on the map alone: every episode is counted.
  EXPECT_EQ(HeatmapCaption({map}), "");
}

TEST_F(Figures, HeatmapVisitsAtTheMapEdgeStayVisibleBesideTheColourBar) {
  const Map map = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  FigureRecorder rec(map);
  // Visits along the right wall, next to where the colour bar is drawn.
  for (int k = 0; k < 4000; ++k) rec.OnStep({3.8, -3.8 + 7.6 * (k % 400) / 400.0, 0.0}, 40);
  WriteHeatmapFigure(dir_ / "edge.png", map, rec.grid());
  const RgbImage img = ReadPng(dir_ / "edge.png");
  int bright_edge = 0, outside = 0;
  for (int y = kHeatmapTop; y < kHeatmapTop + kHeatmapPlot; ++y) {
    for (int x = kHeatmapLeft + kHeatmapPlot * 85 / 100; x < kHeatmapLeft + kHeatmapPlot; ++x) {
      const std::uint8_t* p = img.at(x, y);
      bright_edge += p[0] > 200 && p[1] > 120 ? 1 : 0;
    }
  }
  // Nothing of the plot leaks above the plot (the title band).
  for (int y = 0; y < kHeatmapTop - 20; ++y) {
    for (int x = kHeatmapLeft; x < kHeatmapLeft + kHeatmapPlot; ++x) {
      const std::uint8_t* p = img.at(x, y);
      outside += p[0] > 200 && p[1] > 120 && p[2] < 120 ? 1 : 0;
    }
  }
  EXPECT_GT(bright_edge, 500);
  EXPECT_EQ(outside, 0);
}

TEST_F(Figures, UnwritablePathIsAnError) {
  std::vector<EpisodeRecord> episodes(3);
  // Rendering works here (the other tests draw), so the failure must be the path's.
  WriteRewardFigure(dir_ / "ok.png", episodes, 50000, -1);
  try {
    WriteRewardFigure(dir_ / "no/such/dir/r.png", episodes, 50000, -1);
    FAIL() << "wrote into a missing folder";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/dir/r.png"), std::string::npos) << e.what();
  }
}

TEST_F(Figures, ALongRunsAnimationKeepsToTheFrameBudgetAndLeavesNoFileWhenItCannotWrite) {
  // A robot turning on the spot in a box never ends: a 1,000 s run, 10,000 steps.
  const Map map = ParseMap(R"(
walls:
  - {points: [[-2, -2], [2, -2], [2, 2], [-2, 2], [-2, -2]], thickness: 0.1}
tasks:
  - {name: spin, start: [0, 0, 0], goal: [1.5, 1.5, 0.2], time_limit: 1000}
)",
                           "box");
  const WallIndex index(map);
  Env env(index, EnvConfig{});
  const Task& task = map.tasks[0];
  const std::int64_t max_steps = 10000;
  AnimationRecorder recorder(max_steps);
  EXPECT_EQ(recorder.every_steps(), 10);
  const TaskResult result = EvaluateTask(
      env,
      [](const Observation&) {
        return Command{0.0, 1.0};
      },
      task, 0, true,
      [&](const Env& e, const Command& c, const StepResult* s) { recorder(e, c, s); });
  ASSERT_EQ(result.steps, max_steps);
  EXPECT_EQ(recorder.frames().size(), static_cast<size_t>(kMaxAnimationFrames));
  // Drawing is what takes time: a few of the frames show the writing.
  const std::vector<AnimationFrame> some(recorder.frames().begin(), recorder.frames().begin() + 8);
  const double per_frame = recorder.every_steps() * env.config().world.control_period;
  WriteEvalAnimation(dir_ / "a.gif", map, task, result, some, per_frame);
  EXPECT_GT(std::filesystem::file_size(dir_ / "a.gif"), 1000u);
  // A path that cannot be written is an OutputError naming it, with no file left behind.
  std::filesystem::create_directories(dir_.path() / "b.gif" / "busy");
  try {
    WriteEvalAnimation(dir_ / "b.gif", map, task, result, some, per_frame);
    FAIL() << "replaced a folder";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.gif"), std::string::npos) << e.what();
  }
  for (const auto& f : std::filesystem::directory_iterator(dir_.path())) {
    EXPECT_EQ(f.path().string().find(".tmp."), std::string::npos) << f.path();
  }
}

}  // namespace
}  // namespace wallfollow
