#include "plot.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <wallfollow/figures.hpp>
#include <wallfollow/image.hpp>

namespace wallfollow::plot {

Rgb Lerp(Rgb a, Rgb b, double t) {
  auto mix = [&](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + (y - x) * std::clamp(t, 0.0, 1.0)));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

std::vector<double> Ticks(double lo, double hi, int target) {
  if (!(hi > lo)) hi = lo + 1;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * mag;
  std::vector<double> out;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push_back(v);
  return out;
}

std::string Format(double v) {
  if (std::abs(v) < 1e-12) v = 0;  // no "-0" tick labels
  char buf[32];
  if (std::abs(v) >= 1e5 || (std::abs(v) < 1e-3 && v != 0)) {
    std::snprintf(buf, sizeof buf, "%.0e", v);
  } else {
    std::snprintf(buf, sizeof buf, "%g", v);
  }
  return buf;
}

void Axes::Draw(Canvas& c, const std::string& title, const std::string& xlabel,
                const std::string& ylabel) const {
  for (double t : Ticks(x0, x1)) {
    c.Lines({{X(t), top}, {X(t), bottom}}, 1, kGrid);
    c.Lines({{X(t), bottom}, {X(t), bottom + 6}}, 1, kAxis);
    const std::string s = Format(t);
    c.Text(X(t) - render::TextWidth(s, kSmallFont) / 2, bottom + 10, s, kSmallFont, kAxis);
  }
  for (double t : Ticks(y0, y1)) {
    c.Lines({{left, Y(t)}, {right, Y(t)}}, 1, kGrid);
    c.Lines({{left - 6, Y(t)}, {left, Y(t)}}, 1, kAxis);
    const std::string s = Format(t);
    c.Text(left - 10 - render::TextWidth(s, kSmallFont), Y(t) - 5, s, kSmallFont, kAxis);
  }
  c.Lines({{left, top}, {left, bottom}, {right, bottom}, {right, top}, {left, top}}, 1.5f, kAxis);
  c.Text((left + right) / 2 - render::TextWidth(title, kFont) / 2, top - 30, title, kFont, kBlack);
  c.Text((left + right) / 2 - render::TextWidth(xlabel, kFont) / 2, bottom + 34, xlabel, kFont,
         kAxis);
  c.Text(8, top - 30, ylabel, kFont, kAxis);
}

WorldView::WorldView(Vec2 lo, Vec2 hi, float left, float top, float width, float height)
    : lower(lo) {
  const double w = std::max(hi.x - lo.x, 1e-6), h = std::max(hi.y - lo.y, 1e-6);
  scale = std::min(width / w, height / h);
  ox = left + static_cast<float>((width - w * scale) / 2);
  oy = top + static_cast<float>((height + h * scale) / 2);
}

std::vector<double> MapPlot::TicksX() const {
  if (step <= 0) return Ticks(WorldX(left), WorldX(right), 8);
  std::vector<double> out;
  for (double t = std::ceil(WorldX(left) / step) * step; t <= WorldX(right); t += step) {
    out.push_back(t);
  }
  return out;
}

std::vector<double> MapPlot::TicksY() const {
  if (step <= 0) return Ticks(WorldY(bottom), WorldY(top), 8);
  std::vector<double> out;
  for (double t = std::ceil(WorldY(bottom) / step) * step; t <= WorldY(top); t += step) {
    out.push_back(t);
  }
  return out;
}

bool MapPlot::Labelled(double t) const {
  if (step <= 0) return true;
  const auto every = static_cast<long>(std::ceil(40.0 / (step * view.scale)));
  return std::lround(t / step) % std::max(1L, every) == 0;
}

void MapPlot::Grid(Canvas& c, Rgb color) const {
  for (double t : TicksX()) {
    const float x = view(t, 0).x;
    c.Lines({{x, top}, {x, bottom}}, 1, color);
  }
  for (double t : TicksY()) {
    const float y = view(0, t).y;
    c.Lines({{left, y}, {right, y}}, 1, color);
  }
}

void MapPlot::Finish(Canvas& c) const {
  const auto w = static_cast<float>(c.width()), h = static_cast<float>(c.height());
  c.Rect(0, 0, w, top, kWhite);
  c.Rect(0, bottom, w, h, kWhite);
  c.Rect(0, top, left, bottom, kWhite);
  c.Rect(right, top, w, bottom, kWhite);
  c.Lines({{left, top}, {left, bottom}, {right, bottom}, {right, top}, {left, top}}, 1.5f, kAxis);
  for (double t : TicksX()) {
    const float x = view(t, 0).x;
    const bool label = Labelled(t);
    c.Lines({{x, bottom}, {x, bottom + (label ? 5.0f : 3.0f)}}, 1, kAxis);
    if (!label) continue;
    const std::string s = Format(t);
    c.Text(x - render::TextWidth(s, kSmallFont) / 2, bottom + 9, s, kSmallFont, kAxis);
  }
  for (double t : TicksY()) {
    const float y = view(0, t).y;
    const bool label = Labelled(t);
    c.Lines({{left - (label ? 5.0f : 3.0f), y}, {left, y}}, 1, kAxis);
    if (!label) continue;
    const std::string s = Format(t);
    c.Text(left - 9 - render::TextWidth(s, kSmallFont), y - 5, s, kSmallFont, kAxis);
  }
  c.Text((left + right) / 2 - render::TextWidth("x (m)", kSmallFont) / 2, bottom + 26, "x (m)",
         kSmallFont, kAxis);
  c.Text(4, top - 18, "y (m)", kSmallFont, kAxis);
}

void Title(Canvas& c, const std::string& title) {
  c.Text(c.width() / 2.0f - render::TextWidth(title, kFont) / 2, 14, title, kFont, kBlack);
}

void DrawWalls(Canvas& c, const Map& map, const WorldView& v, Rgb color) {
  for (const Box& b : map.boxes) {
    const auto k = BoxCorners(b);
    c.Polygon({v(k[0].x, k[0].y), v(k[1].x, k[1].y), v(k[2].x, k[2].y), v(k[3].x, k[3].y)}, color);
  }
  for (const Circle& k : map.circles) {
    std::vector<Point> pts;
    for (int i = 0; i < 48; ++i) {
      const double a = 2 * std::numbers::pi * i / 48;
      pts.push_back(v(k.center.x + k.radius * std::cos(a), k.center.y + k.radius * std::sin(a)));
    }
    c.Polygon(pts, color);
  }
}

void Save(Canvas& c, const std::string& path) { WritePng(path, c.Read()); }

Axes LineAxes(const std::vector<double>& lo, const std::vector<double>& hi, double threshold) {
  double min = threshold, max = threshold;
  for (double v : lo) min = std::min(min, v);
  for (double v : hi.empty() ? lo : hi) max = std::max(max, v);
  const double pad = kLinePlotPad * (max - min + 1);
  const PlotRect r = kLinePlot;
  return {r.left,    r.top,    r.right,
          r.bottom,  0,        std::max<double>(1, static_cast<double>(lo.size()) - 1),
          min - pad, max + pad};
}

void ThresholdLine(Canvas& c, const Axes& ax, double threshold) {
  const float y = ax.Y(threshold);
  for (double x = ax.left; x < ax.right; x += 16) {
    c.Lines(
        {{static_cast<float>(x), y}, {static_cast<float>(std::min<double>(x + 9, ax.right)), y}},
        2.0f, kThresholdColor);
  }
  c.Text(ax.right + 8, y - 14, "threshold", kSmallFont, kThresholdColor);
  c.Text(ax.right + 8, y + 4, Format(threshold), kSmallFont, kThresholdColor);
}

void Legend(Canvas& c, const Axes& ax, const std::vector<LegendItem>& items) {
  float x = ax.left;
  float y = ax.bottom + 62;
  for (const LegendItem& it : items) {
    const float width = 38 + render::TextWidth(it.label, kSmallFont);
    if (x > ax.left && x + width > static_cast<float>(c.width()) - 10) {  // a new row
      x = ax.left;
      y += 20;
    }
    if (it.box) {
      c.Rect(x, y - 6, x + 30, y + 6, it.color);
    } else {
      c.Lines({{x, y}, {x + 30, y}}, 2.5f, it.color);
    }
    c.Text(x + 38, y - 5, it.label, kSmallFont, kAxis);
    x += width + 28;
  }
}

void DrawGoal(Canvas& c, const WorldView& v, const Circle& goal, float min_px) {
  const double r = std::max(goal.radius, min_px / v.scale);
  std::vector<Point> ring;
  for (int i = 0; i <= 64; ++i) {
    const double a = 2 * std::numbers::pi * i / 64;
    ring.push_back(v(goal.center.x + r * std::cos(a), goal.center.y + r * std::sin(a)));
  }
  c.Lines(ring, 2.5f, {31, 119, 180});
  if (min_px > 0) {
    const Point p = v(goal.center.x, goal.center.y);
    c.Lines({{p.x - 4, p.y}, {p.x + 4, p.y}}, 1.5f, {31, 119, 180});
    c.Lines({{p.x, p.y - 4}, {p.x, p.y + 4}}, 1.5f, {31, 119, 180});
  }
}

void DrawStart(Canvas& c, const WorldView& v, const Pose& s, float min_px, Rgb color) {
  const double r = std::max(0.25, min_px / v.scale), yaw = s.yaw;
  c.Polygon({v(s.x + r * std::cos(yaw), s.y + r * std::sin(yaw)),
             v(s.x + r * 0.6 * std::cos(yaw + 2.4), s.y + r * 0.6 * std::sin(yaw + 2.4)),
             v(s.x + r * 0.6 * std::cos(yaw - 2.4), s.y + r * 0.6 * std::sin(yaw - 2.4))},
            color);
}

}  // namespace wallfollow::plot
