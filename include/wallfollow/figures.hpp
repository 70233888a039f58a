#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>
#include <wallfollow/controller.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/map.hpp>
#include <wallfollow/spaces.hpp>
#include <wallfollow/stats.hpp>
#include <wallfollow/trainer.hpp>
#include <wallfollow/world_tally.hpp>

namespace wallfollow {

// Visit counts of the robot's centre over a map, accumulated during training.
class VisitGrid {
 public:
  // A grid over `map`'s bounds with about `target_cells` cells along the longer side.
  explicit VisitGrid(const Map& map, int target_cells = 200);

  void Add(double x, double y) {
    const auto i = static_cast<int>((x - origin_.x) * inv_cell_);
    const auto j = static_cast<int>((y - origin_.y) * inv_cell_);
    if (i >= 0 && j >= 0 && i < cols_ && j < rows_) ++counts_[static_cast<size_t>(j) * cols_ + i];
  }

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double cell() const { return 1.0 / inv_cell_; }  // meters
  Vec2 origin() const { return origin_; }
  std::uint32_t at(int i, int j) const { return counts_[static_cast<size_t>(j) * cols_ + i]; }

 private:
  Vec2 origin_;
  double inv_cell_ = 1;  // 1/meters
  int cols_ = 1, rows_ = 1;
  std::vector<std::uint32_t> counts_;
};

// The greedy action of every state at one moment of training; -1 marks a state not yet visited.
struct QSnapshot {
  int episode = 0;    // the episode after which the table was taken (0-based)
  bool kept = false;  // the table validation kept (taken at `episode`), drawn as the last column
  std::array<int, kNumStates> greedy{};
};

// Records what the figures need while training runs: the visit grid and Q-table snapshots every
// `snapshot_every` episodes (and the last one).
class FigureRecorder : public TrainHooks {
 public:
  FigureRecorder(const Map& map, int snapshot_every = 10);
  // The heatmap shows the first world (the first --map); other worlds only mark states.
  void OnEpisodeBegin(int /*episode*/, int world) override { on_map_ = world == 0; }
  void OnStep(const Pose& pose, int state) override {
    if (on_map_) grid_.Add(pose.x, pose.y);
    visited_[state] = true;
  }
  void OnEpisode(const EpisodeRecord& record, const QTable& q) override;
  // Takes the final snapshot of `q`, the table the run hands over: with `kept_episode` >= 0 the
  // table validation kept from that episode (marked kept), else the last episode's table (unless
  // the last episode was a snapshot already).
  void Finish(int last_episode, const QTable& q, int kept_episode = -1);

  const VisitGrid& grid() const { return grid_; }
  const std::vector<QSnapshot>& snapshots() const { return snapshots_; }

 private:
  QSnapshot Snapshot(int episode, const QTable& q) const;
  VisitGrid grid_;
  int every_;
  std::array<bool, kNumStates> visited_{};
  bool on_map_ = true;
  std::vector<QSnapshot> snapshots_;
};

// The layout of the per-episode figures (reward, curve), for tests that look at their pixels: the
// plot area in pixels, and the share of the value range added above and below.
struct PlotRect {
  float left, top, right, bottom;  // pixels
};
constexpr int kLineFigureWidth = 1000, kLineFigureHeight = 600;  // pixels
constexpr PlotRect kLinePlot{110, 60, 860, 470};
constexpr double kLinePlotPad = 0.05;
// The heatmap's plot area: a square of kHeatmapPlot pixels at (left, top).
constexpr int kHeatmapLeft = 70, kHeatmapTop = 60, kHeatmapPlot = 640;
// The trajectory figure's plot area: a square of kTrajectoryPlot pixels at (left, top).
constexpr int kTrajectoryLeft = 70, kTrajectoryTop = 60, kTrajectoryPlot = 600;

// Each writer renders off-screen (OSMesa) and writes a PNG atomically. They throw
// std::runtime_error if rendering is impossible (no OSMesa context); callers warn and go on.

// Fig. 4: return per episode, its moving average, the threshold and the converged episode. With
// two or more `worlds` (a --map and the generated courses), one colour per world: its episodes'
// returns and their moving average, and a legend with its episodes and collisions. With
// `kept_episode` >= 0, the episode whose table validation kept is marked too.
void WriteRewardFigure(const std::string& path, const std::vector<EpisodeRecord>& episodes,
                       double threshold, int converged_episode,
                       const std::vector<WorldTally>& worlds = {}, int kept_episode = -1);
// Fig. 5: the greedy action of each state (rows) at each snapshot (columns); a kept snapshot's
// column is labelled "kept" with its episode.
void WriteQTableEvolutionFigure(const std::string& path, const std::vector<QSnapshot>& snapshots,
                                const ActionSet& actions);
// Fig. 6: the walls and the visit density (log colour scale, with a colour bar), titled with the
// map's name and, under the title, `caption` (see HeatmapCaption).
void WriteHeatmapFigure(const std::string& path, const Map& map, const VisitGrid& grid,
                        const std::string& caption = "");
// The heatmap's caption when training also ran elsewhere (`tallies`: the first --map's first):
// how many of the episodes the heatmap counts ("330 of the 1725 episodes ran on this map ...");
// empty when every episode ran on the first map.
std::string HeatmapCaption(const std::vector<WorldTally>& tallies);
// Where a trajectory figure puts world points: pixel = (ox + (x - lower.x) * scale,
// oy - (y - lower.y) * scale), in an image of width x height pixels (row 0 at the top).
struct PixelFrame {
  int width = 0, height = 0;      // pixels
  double scale = 1;               // pixels per meter
  double ox = 0, oy = 0;          // pixels
  Vec2 lower;                     // meters, the world point at (ox, oy)
  Vec2 lower_world, upper_world;  // meters, the world box the plot is fitted to
  double PixelX(double x) const { return ox + (x - lower.x) * scale; }
  double PixelY(double y) const { return oy - (y - lower.y) * scale; }
};
// The view follows the robot (start, path and goal with a 1 m margin), not the whole map.
PixelFrame TrajectoryFrame(const Task& task, const TaskResult& result);

// Fig. 7: a course's walls, start pose, goal circle and the trajectory coloured by time.
void WriteTrajectoryFigure(const std::string& path, const Map& map, const Task& task,
                           const TaskResult& result);
// One recorded step of an evaluation run, for animations.
struct AnimationFrame {
  Pose pose;
  std::vector<Vec2> hits;  // meters, world-frame end points of the drawn beams (finite ones)
  int state = 0;
  Command command;
  double time_s = 0;  // simulated seconds
};

// Records the frames of an evaluation (pass it as EvaluateTask's observer): every second step,
// or fewer when the run may be long, so that a run of up to `max_steps` steps records at most
// kMaxAnimationFrames; with every `beam_stride`-th LiDAR beam.
constexpr int kMaxAnimationFrames = 1000;
class AnimationRecorder {
 public:
  explicit AnimationRecorder(std::int64_t max_steps, int beam_stride = 6);
  void operator()(const Env& env, const Command& command, const StepResult* step);
  const std::vector<AnimationFrame>& frames() const { return frames_; }
  int every_steps() const { return every_; }  // steps per recorded frame

 private:
  int every_, stride_, steps_ = 0;
  std::vector<AnimationFrame> frames_;
};

// An animated GIF of an evaluation run: the walls around the path in metres, the path so far, the
// robot with its LiDAR beams, and a label with the time, the state and the command. One frame per
// recorded step, played in real time, each written as it is drawn (one image in memory). Throws
// OutputError if the file cannot be written, leaving none.
void WriteEvalAnimation(const std::string& path, const Map& map, const Task& task,
                        const TaskResult& result, const std::vector<AnimationFrame>& frames,
                        double seconds_per_frame);

// The unknown cells of an occupancy-grid map, for its preview: row 0 is the top of the image.
struct UnknownCells {
  int width = 0, height = 0;          // cells
  double resolution = 0;              // meters per cell
  Pose origin;                        // the lower-left cell's corner (map_server's origin)
  bool unknown_is_wall = true;        // how the import treated them
  std::vector<std::uint8_t> unknown;  // row-major, 1 = unknown
};

// A map for picking poses: cropped to the known area (the cells that are not `unknown`, or the
// map's bounds) with every start and task, metre grid lines (1 m up to 100 m across), walls, free
// space and unknown cells in three colours, the starts (numbered s0, s1, ...), the tasks (start,
// goal and name) and `suggested` starts (numbered 0, 1, ...), markers at a visible size, and a
// legend.
// `suggested_tasks` (wallfollow-map --suggest's tasks) get their goal circles, labelled with
// their names in the suggestions' colour, so a pasted task's goal can be checked before pasting.
void WriteMapFigure(const std::string& path, const Map& map, const UnknownCells* unknown = nullptr,
                    const std::vector<Pose>& suggested = {},
                    const std::vector<Task>& suggested_tasks = {});
// A sweep's mean return per episode with its 95 % confidence band.
void WriteCurveFigure(const std::string& path, const std::vector<CurvePoint>& curve,
                      double threshold);

}  // namespace wallfollow
