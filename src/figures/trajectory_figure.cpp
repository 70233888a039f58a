#include <algorithm>
#include <string>
#include <vector>
#include <wallfollow/figures.hpp>

#include "plot.hpp"

namespace wallfollow {

using namespace plot;

PixelFrame TrajectoryFrame(const Task& task, const TaskResult& result) {
  // The walls near the path, the start and the goal, with a margin.
  Vec2 lo{task.goal.center.x - task.goal.radius, task.goal.center.y - task.goal.radius};
  Vec2 hi{task.goal.center.x + task.goal.radius, task.goal.center.y + task.goal.radius};
  auto grow = [&](double x, double y) {
    lo = {std::min(lo.x, x), std::min(lo.y, y)};
    hi = {std::max(hi.x, x), std::max(hi.y, y)};
  };
  for (const Pose& p : result.trajectory) grow(p.x, p.y);
  grow(task.start.x, task.start.y);
  lo = {lo.x - 1.0, lo.y - 1.0};
  hi = {hi.x + 1.0, hi.y + 1.0};
  const WorldView v(lo, hi, kTrajectoryLeft, kTrajectoryTop, kTrajectoryPlot, kTrajectoryPlot);
  PixelFrame f;
  f.width = kTrajectoryLeft + kTrajectoryPlot + 190;
  f.height = kTrajectoryTop + kTrajectoryPlot + 50;
  f.scale = v.scale;
  f.ox = v.ox;
  f.oy = v.oy;
  f.lower = v.lower;
  f.lower_world = lo;
  f.upper_world = hi;
  return f;
}
void WriteTrajectoryFigure(const std::string& path, const Map& map, const Task& task,
                           const TaskResult& result) {
  const PixelFrame frame = TrajectoryFrame(task, result);
  auto c = render::MakeCanvas(frame.width, frame.height);
  c->Clear(kWhite);
  const MapPlot plot(frame.lower_world, frame.upper_world, kTrajectoryLeft, kTrajectoryTop,
                     kTrajectoryPlot, kTrajectoryPlot);
  const WorldView& v = plot.view;
  plot.Grid(*c, kGrid);
  DrawWalls(*c, map, v, kWall);
  DrawGoal(*c, v, task.goal);
  // The path, coloured by time.
  std::vector<Point> pts;
  std::vector<Rgb> colors;
  const size_t n = result.trajectory.size();
  for (size_t k = 0; k < n; ++k) {
    pts.push_back(v(result.trajectory[k].x, result.trajectory[k].y));
    colors.push_back(ColorMap(kViridis, n > 1 ? static_cast<double>(k) / (n - 1) : 0.0));
  }
  c->Lines(pts, 4.0f, kBlack, colors);
  DrawStart(*c, v, task.start);
  if (result.collided && n > 0) {
    const Point p = pts.back();
    c->Lines({{p.x - 10, p.y - 10}, {p.x + 10, p.y + 10}}, 4.0f, {214, 39, 40});
    c->Lines({{p.x - 10, p.y + 10}, {p.x + 10, p.y - 10}}, 4.0f, {214, 39, 40});
  }
  plot.Finish(*c);
  Title(*c, task.name + ": " +
                (result.success    ? "reached the goal"
                 : result.collided ? "collided"
                                   : "timed out") +
                " in " + Format(result.sim_time_s) + " s");
  // Time colour bar and legend, right of the plot.
  const float bx = plot.right + 50, by0 = plot.top + 30, by1 = by0 + 300;
  for (int k = 0; k < 100; ++k) {
    const float y = by0 + (by1 - by0) * k / 100.0f;
    c->Rect(bx, y, bx + 22, y + (by1 - by0) / 100.0f + 0.5f, ColorMap(kViridis, k / 99.0));
  }
  c->Text(bx - 6, by0 - 22, "time (s)", kSmallFont, kAxis);
  c->Text(bx + 28, by0 - 4, "0", kSmallFont, kAxis);
  c->Text(bx + 28, by1 - 8, Format(result.sim_time_s), kSmallFont, kAxis);
  const float ly = by1 + 30;
  c->Polygon({{bx + 11, ly}, {bx, ly + 16}, {bx + 22, ly + 16}}, {44, 160, 44});
  c->Text(bx + 30, ly + 4, "start", kSmallFont, kAxis);
  c->Lines({{bx, ly + 40}, {bx + 22, ly + 40}}, 2.5f, {31, 119, 180});
  c->Text(bx + 30, ly + 34, "goal", kSmallFont, kAxis);
  if (result.collided) {  // the legend lists only what is drawn
    c->Lines({{bx + 4, ly + 60}, {bx + 18, ly + 74}}, 3.0f, {214, 39, 40});
    c->Lines({{bx + 4, ly + 74}, {bx + 18, ly + 60}}, 3.0f, {214, 39, 40});
    c->Text(bx + 30, ly + 62, "collision", kSmallFont, kAxis);
  }
  Save(*c, path);
}

}  // namespace wallfollow
