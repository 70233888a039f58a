#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>
#include <wallfollow/figures.hpp>
#include <wallfollow/image.hpp>

#include "plot.hpp"
#include "render/gif.hpp"

namespace wallfollow {

using namespace plot;

AnimationRecorder::AnimationRecorder(std::int64_t max_steps, int beam_stride)
    : every_(static_cast<int>(std::max<std::int64_t>(
          2,
          (std::max<std::int64_t>(max_steps, 1) + kMaxAnimationFrames - 1) / kMaxAnimationFrames))),
      stride_(beam_stride) {}

void AnimationRecorder::operator()(const Env& env, const Command& command, const StepResult* step) {
  if (step == nullptr) return;  // the reset; frames start with the first step
  if (steps_++ % every_ != 0 || frames_.size() >= kMaxAnimationFrames) return;
  AnimationFrame f;
  f.pose = env.pose();
  f.state = env.observation().state();
  f.command = command;
  f.time_s = steps_ * env.config().world.control_period;
  const LidarConfig& lc = env.config().lidar;
  const auto scan = env.scan();
  for (int i = 0; i < lc.num_beams; i += stride_) {
    if (!std::isfinite(scan[i]) || scan[i] < lc.range_min) continue;
    const double a = f.pose.yaw + lc.angle_min + i * lc.angle_increment;
    f.hits.push_back({f.pose.x + scan[i] * std::cos(a), f.pose.y + scan[i] * std::sin(a)});
  }
  frames_.push_back(std::move(f));
}

namespace {

constexpr float kLeft = 60, kTop = 50, kPlot = 420;  // pixels
constexpr int kHoldCs = 300;  // hundredths of a second the outcome frame stays

// One frame: the walls, the goal, the beams, the path so far and the robot; `status` and `detail`
// below the plot.
void DrawFrame(Canvas& c, const MapPlot& plot, const Map& map, const Task& task,
               const AnimationFrame& f, const std::vector<Point>& path, const std::string& title,
               const std::string& status, const std::string& detail) {
  const WorldView& v = plot.view;
  c.Clear(kWhite);
  plot.Grid(c, kGrid);
  DrawWalls(c, map, v, kWall);
  DrawGoal(c, v, task.goal);
  for (const Vec2& hit : f.hits) {
    c.Lines({v(f.pose.x, f.pose.y), v(hit.x, hit.y)}, 1.0f, {250, 160, 160});
  }
  c.Lines(path, 3.0f, {31, 119, 180});
  std::vector<Point> body;
  constexpr double kRadius = 0.1;  // meters, the robot's base
  for (int i = 0; i < 24; ++i) {
    const double a = 2 * std::numbers::pi * i / 24;
    body.push_back(v(f.pose.x + kRadius * std::cos(a), f.pose.y + kRadius * std::sin(a)));
  }
  c.Polygon(body, {44, 160, 44});
  c.Lines({v(f.pose.x, f.pose.y),
           v(f.pose.x + 0.25 * std::cos(f.pose.yaw), f.pose.y + 0.25 * std::sin(f.pose.yaw))},
          2.5f, kBlack);
  plot.Finish(c);
  Title(c, title);
  c.Text(kLeft, kTop + kPlot + 42, status, kSmallFont, kBlack);
  c.Text(kLeft, kTop + kPlot + 60, detail, kSmallFont, kBlack);
}

}  // namespace

void WriteEvalAnimation(const std::string& path, const Map& map, const Task& task,
                        const TaskResult& result, const std::vector<AnimationFrame>& frames,
                        double seconds_per_frame) {
  const PixelFrame frame = TrajectoryFrame(task, result);
  const MapPlot plot(frame.lower_world, frame.upper_world, kLeft, kTop, kPlot, kPlot);
  std::vector<Point> path_so_far;
  auto c =
      render::MakeCanvas(static_cast<int>(kLeft + kPlot + 90), static_cast<int>(kTop + kPlot + 80));
  if (frames.empty()) return;
  render::GifWriter gif(path, c->width(), c->height());
  const int delay_cs = static_cast<int>(std::lround(seconds_per_frame * 100));
  char command[64];
  for (const AnimationFrame& f : frames) {
    path_so_far.push_back(plot.view(f.pose.x, f.pose.y));
    std::snprintf(command, sizeof command, "v %.2f m/s  w %+.2f rad/s", f.command.v, f.command.w);
    DrawFrame(*c, plot, map, task, f, path_so_far,
              task.name + "  t = " + Format(std::round(f.time_s * 10) / 10) + " s",
              "state " + StateName(f.state), command);
    gif.Add(c->Read(), delay_cs);
  }
  {
    // The outcome, held: where the run ended and how.
    const std::string outcome = result.success    ? "reached the goal"
                                : result.collided ? "collided"
                                                  : "timed out";
    const std::string when = " after " + Format(std::round(result.sim_time_s * 10) / 10) + " s";
    DrawFrame(*c, plot, map, task, frames.back(), path_so_far, task.name + ": " + outcome + when,
              outcome + when + ", " + Format(std::round(result.distance_m * 10) / 10) + " m",
              "mean distance error " +
                  Format(std::round(result.mean_abs_distance_error_m * 1000) / 1000) + " m");
    gif.Add(c->Read(), kHoldCs);
  }
  gif.Commit();
}

}  // namespace wallfollow
