#include <wallfollow/figures.hpp>

#include "plot.hpp"

namespace wallfollow {

using namespace plot;

void WriteMapFigure(const std::string& path, const Map& map) {
  constexpr float kPlot = 640;
  auto c = render::MakeCanvas(static_cast<int>(70 + kPlot + 40), static_cast<int>(60 + kPlot + 50));
  c->Clear(kWhite);
  const double margin = 0.05 * std::max(map.upper.x - map.lower.x, map.upper.y - map.lower.y) + 0.2;
  const MapPlot plot({map.lower.x - margin, map.lower.y - margin},
                     {map.upper.x + margin, map.upper.y + margin}, 70, 60, kPlot, kPlot);
  plot.Grid(*c, kGrid);
  DrawWalls(*c, map, plot.view, kWall);
  for (const Pose& s : map.starts) DrawStart(*c, plot.view, s);
  for (const Task& t : map.tasks) {
    DrawGoal(*c, plot.view, t.goal);
    DrawStart(*c, plot.view, t.start);
    const Point p = plot.view(t.goal.center.x, t.goal.center.y);
    c->Text(p.x + 8, p.y - 20, t.name, kSmallFont, {31, 119, 180});
  }
  plot.Finish(*c);
  Title(*c, map.name + ": walls, starts (green) and tasks (blue goal)");
  Save(*c, path);
}

}  // namespace wallfollow
