#include <algorithm>
#include <cmath>
#include <string>
#include <wallfollow/figures.hpp>

#include "plot.hpp"

namespace wallfollow {

using namespace plot;

namespace {

constexpr float kLeft = 70, kTop = 60, kPlot = 800;  // pixels
constexpr float kMarker = 9;                         // pixels, the least size of a start marker
constexpr double kCropMargin = 0.5;                  // meters around the known area
constexpr Rgb kUnknown{214, 208, 234};
constexpr Rgb kSuggested{230, 120, 20};
constexpr Rgb kGoal{31, 119, 180};

Vec2 CellCorner(const UnknownCells& u, double i, double row_from_bottom) {
  const double a = i * u.resolution, b = row_from_bottom * u.resolution;
  const double c = std::cos(u.origin.yaw), s = std::sin(u.origin.yaw);
  return {u.origin.x + c * a - s * b, u.origin.y + s * a + c * b};
}

// The box to show: the known cells (not unknown) of a grid map, else the map's bounds; grown to
// hold every start and task, with a margin.
void ViewBox(const Map& map, const UnknownCells* u, const std::vector<Pose>& suggested, Vec2& lo,
             Vec2& hi) {
  lo = map.lower;
  hi = map.upper;
  if (u != nullptr && u->width > 0) {
    lo = {1e300, 1e300};
    hi = {-1e300, -1e300};
    for (int j = 0; j < u->height; ++j) {
      for (int i = 0; i < u->width; ++i) {
        if (u->unknown[static_cast<size_t>(j) * u->width + i] != 0) continue;
        const double row = u->height - 1 - j;
        for (const Vec2 p : {CellCorner(*u, i, row), CellCorner(*u, i + 1, row + 1)}) {
          lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
          hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
        }
      }
    }
    if (lo.x > hi.x) {  // nothing known: show it all
      lo = map.lower;
      hi = map.upper;
    }
  }
  auto grow = [&](double x, double y) {
    lo = {std::min(lo.x, x), std::min(lo.y, y)};
    hi = {std::max(hi.x, x), std::max(hi.y, y)};
  };
  for (const Pose& s : map.starts) grow(s.x, s.y);
  for (const Pose& s : suggested) grow(s.x, s.y);
  for (const Task& t : map.tasks) {
    grow(t.start.x, t.start.y);
    grow(t.goal.center.x, t.goal.center.y);
  }
  lo = {lo.x - kCropMargin, lo.y - kCropMargin};
  hi = {hi.x + kCropMargin, hi.y + kCropMargin};
}

// Unknown cells as one polygon per run of a row (the origin's yaw turns them).
void DrawUnknown(Canvas& c, const WorldView& v, const UnknownCells& u) {
  for (int j = 0; j < u.height; ++j) {
    const double row = u.height - 1 - j;
    for (int i = 0; i < u.width;) {
      if (u.unknown[static_cast<size_t>(j) * u.width + i] == 0) {
        ++i;
        continue;
      }
      int end = i;
      while (end < u.width && u.unknown[static_cast<size_t>(j) * u.width + end] != 0) ++end;
      const Vec2 a = CellCorner(u, i, row), b = CellCorner(u, end, row),
                 d = CellCorner(u, end, row + 1), e = CellCorner(u, i, row + 1);
      c.Polygon({v(a.x, a.y), v(b.x, b.y), v(d.x, d.y), v(e.x, e.y)}, kUnknown);
      i = end;
    }
  }
}

void DrawLegend(Canvas& c, const UnknownCells* u, bool suggested) {
  float x = kLeft;
  const float y = kTop + kPlot + 50;
  auto swatch = [&](Rgb color, const std::string& label) {
    c.Rect(x, y - 7, x + 22, y + 7, color);
    c.Lines({{x, y - 7}, {x + 22, y - 7}, {x + 22, y + 7}, {x, y + 7}, {x, y - 7}}, 1, kAxis);
    c.Text(x + 30, y - 5, label, kSmallFont, kAxis);
    x += 30 + render::TextWidth(label, kSmallFont) + 24;
  };
  auto triangle = [&](Rgb color, const std::string& label) {
    c.Polygon({{x + 22, y}, {x + 2, y - 8}, {x + 2, y + 8}}, color);
    c.Text(x + 30, y - 5, label, kSmallFont, kAxis);
    x += 30 + render::TextWidth(label, kSmallFont) + 24;
  };
  swatch(kWall, "wall");
  swatch(kWhite, "free");
  if (u != nullptr) swatch(kUnknown, u->unknown_is_wall ? "unknown (a wall)" : "unknown (free)");
  triangle({44, 160, 44}, "start");
  if (suggested) triangle(kSuggested, "suggested start");
  c.Lines({{x + 2, y}, {x + 22, y}}, 2.5f, kGoal);
  c.Text(x + 30, y - 5, "task goal", kSmallFont, kAxis);
}

// Metre grid lines up to 100 m across, coarser ("nice") beyond.
double GridStep(Vec2 lo, Vec2 hi) {
  const double across = std::max(hi.x - lo.x, hi.y - lo.y);
  return across <= 100 ? 1.0 : 0.0;
}

}  // namespace

void WriteMapFigure(const std::string& path, const Map& map, const UnknownCells* unknown,
                    const std::vector<Pose>& suggested, const std::vector<Task>& suggested_tasks) {
  auto c =
      render::MakeCanvas(static_cast<int>(kLeft + kPlot + 40), static_cast<int>(kTop + kPlot + 80));
  c->Clear(kWhite);
  Vec2 lo, hi;
  ViewBox(map, unknown, suggested, lo, hi);
  MapPlot plot(lo, hi, kLeft, kTop, kPlot, kPlot);
  plot.step = GridStep(lo, hi);
  const WorldView& v = plot.view;
  plot.Grid(*c, kGrid);
  DrawWalls(*c, map, v, kWall);
  if (unknown != nullptr && unknown->width > 0) DrawUnknown(*c, v, *unknown);
  for (size_t k = 0; k < map.starts.size(); ++k) {
    DrawStart(*c, v, map.starts[k], kMarker);
    const Point p = v(map.starts[k].x, map.starts[k].y);
    c->Text(p.x + 8, p.y + 6, "s" + std::to_string(k), kSmallFont, {30, 110, 30});
  }
  for (size_t k = 0; k < suggested.size(); ++k) {
    DrawStart(*c, v, suggested[k], kMarker, kSuggested);
    const Point p = v(suggested[k].x, suggested[k].y);
    c->Text(p.x + 8, p.y + 6, std::to_string(k), kSmallFont, {170, 80, 0});
  }
  // A goal's name right of it, or left of it where it would run past the plot.
  const auto goal = [&](const Task& t, Rgb color) {
    DrawGoal(*c, v, t.goal, 5);
    const Point p = v(t.goal.center.x, t.goal.center.y);
    const float width = render::TextWidth(t.name, kSmallFont);
    c->Text(p.x + 8 + width > plot.right ? p.x - 8 - width : p.x + 8, p.y - 20, t.name, kSmallFont,
            color);
  };
  for (const Task& t : suggested_tasks) goal(t, {170, 80, 0});
  for (const Task& t : map.tasks) {
    goal(t, kGoal);
    DrawStart(*c, v, t.start, kMarker);
  }
  plot.Finish(*c);
  Title(*c, map.name + ": walls, starts and tasks (grid lines " +
                (plot.step > 0 ? Format(plot.step) + " m)" : "in metres)"));
  DrawLegend(*c, unknown, !suggested.empty());
  Save(*c, path);
}

}  // namespace wallfollow
