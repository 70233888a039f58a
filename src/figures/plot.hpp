#pragma once

// The plotting layer shared by the figures: colours and colour maps, "nice" ticks, number labels,
// data axes with a legend, and world-to-pixel views of a map with its walls, goals and starts.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>
#include <wallfollow/map.hpp>

#include "render/canvas.hpp"

namespace wallfollow::plot {

using render::Canvas;
using render::Point;
using render::Rgb;

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kAxis{40, 40, 40};
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kWall{60, 60, 60};
constexpr float kFont = 2.0f;       // text scale: 14-pixel glyphs
constexpr float kSmallFont = 1.5f;  // tick labels

// The line colours of the per-episode figures.
constexpr Rgb kRawColor{158, 202, 225};
constexpr Rgb kMeanColor{8, 81, 156};
constexpr Rgb kBandColor{230, 236, 245};
constexpr Rgb kThresholdColor{214, 39, 40};

// The colour a fraction t in [0, 1] of the way from a to b.
Rgb Lerp(Rgb a, Rgb b, double t);

// Piecewise-linear colour map through `stops`, t in [0, 1].
template <size_t N>
Rgb ColorMap(const Rgb (&stops)[N], double t) {
  t = std::clamp(t, 0.0, 1.0) * (N - 1);
  const auto k = std::min(static_cast<size_t>(t), N - 2);
  return Lerp(stops[k], stops[k + 1], t - k);
}

inline constexpr Rgb kViridis[] = {
    {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
inline constexpr Rgb kInferno[] = {
    {0, 0, 4}, {87, 16, 110}, {188, 55, 84}, {249, 142, 9}, {252, 255, 164}};

// "Nice" tick values covering [lo, hi].
std::vector<double> Ticks(double lo, double hi, int target = 6);
// A short label for a tick or a value ("0.5", "1e+06"; never "-0").
std::string Format(double v);

// A plot area with data-to-pixel transforms, axes, ticks and labels.
struct Axes {
  float left, top, right, bottom;  // pixels
  double x0, x1, y0, y1;           // data range

  float X(double x) const {
    return left + static_cast<float>((x - x0) / (x1 - x0)) * (right - left);
  }
  float Y(double y) const {
    return bottom - static_cast<float>((y - y0) / (y1 - y0)) * (bottom - top);
  }

  void Draw(Canvas& c, const std::string& title, const std::string& xlabel,
            const std::string& ylabel) const;
};

// Maps world coordinates onto a pixel rectangle with equal scale on both axes (y up).
struct WorldView {
  double scale = 1;  // pixels per meter
  float ox = 0, oy = 0;
  Vec2 lower;

  WorldView(Vec2 lo, Vec2 hi, float left, float top, float width, float height);
  Point operator()(double x, double y) const {
    return {ox + static_cast<float>((x - lower.x) * scale),
            oy - static_cast<float>((y - lower.y) * scale)};
  }
};

// A map drawn in metres inside a pixel rectangle: equal scale on both axes, a light grid at
// "nice" metre ticks, and everything outside the rectangle painted over before the frame, the
// tick labels, the title and any legend are drawn, so that walls beyond the view never cross them.
struct MapPlot {
  float left, top, right, bottom;  // pixels
  WorldView view;
  double step = 0;  // meters between grid lines; 0: about eight "nice" ticks across

  MapPlot(Vec2 lo, Vec2 hi, float l, float t, float w, float h)
      : left(l), top(t), right(l + w), bottom(t + h), view(lo, hi, l, t, w, h) {}
  double WorldX(float px) const { return view.lower.x + (px - view.ox) / view.scale; }
  double WorldY(float py) const { return view.lower.y + (view.oy - py) / view.scale; }

  // Grid lines at `step` (or nice) metres; with a step, labels at multiples that stay 40 px apart.
  std::vector<double> TicksX() const;
  std::vector<double> TicksY() const;
  bool Labelled(double t) const;
  void Grid(Canvas& c, Rgb color) const;
  // Paints the margins white, then draws the frame and the metre tick labels.
  void Finish(Canvas& c) const;
};

// The figure's title, centred at the top.
void Title(Canvas& c, const std::string& title);
// The map's boxes and circles, filled.
void DrawWalls(Canvas& c, const Map& map, const WorldView& v, Rgb color);
// Reads the canvas back and writes it as a PNG (atomically).
void Save(Canvas& c, const std::string& path);

// The axes of a per-episode figure: episodes 0..n-1 across, the values and the threshold up.
Axes LineAxes(const std::vector<double>& lo, const std::vector<double>& hi, double threshold);
// The threshold, dashed across the plot and labelled in the right margin.
void ThresholdLine(Canvas& c, const Axes& ax, double threshold);

struct LegendItem {
  std::string label;
  Rgb color;
  bool box;  // a filled box (a band) rather than a line
};
// Rows of items below the x-axis label, outside the plot area (a new row when one is full).
void Legend(Canvas& c, const Axes& ax, const std::vector<LegendItem>& items);

// A goal circle, outlined, at least `min_px` pixels in radius, with a cross at its centre if
// `min_px` > 0.
void DrawGoal(Canvas& c, const WorldView& v, const Circle& goal, float min_px = 0);
// A start pose: a triangle pointing along the heading, 0.25 m long but at least `min_px` pixels.
void DrawStart(Canvas& c, const WorldView& v, const Pose& s, float min_px = 0,
               Rgb color = {44, 160, 44});

}  // namespace wallfollow::plot
