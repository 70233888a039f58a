#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <wallfollow/figures.hpp>
#include <wallfollow/image.hpp>

#include "render/canvas.hpp"
#include "render/gif.hpp"

namespace wallfollow {
namespace {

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
constexpr double kVisitCell = 0.1;  // meters, the finest heatmap cell

Rgb Lerp(Rgb a, Rgb b, double t) {
  auto mix = [&](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + (y - x) * std::clamp(t, 0.0, 1.0)));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

// Piecewise-linear colour map through `stops`, t in [0, 1].
template <size_t N>
Rgb ColorMap(const Rgb (&stops)[N], double t) {
  t = std::clamp(t, 0.0, 1.0) * (N - 1);
  const auto k = std::min(static_cast<size_t>(t), N - 2);
  return Lerp(stops[k], stops[k + 1], t - k);
}

constexpr Rgb kViridis[] = {
    {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
constexpr Rgb kInferno[] = {
    {0, 0, 4}, {87, 16, 110}, {188, 55, 84}, {249, 142, 9}, {252, 255, 164}};

// "Nice" tick values covering [lo, hi].
std::vector<double> Ticks(double lo, double hi, int target = 6) {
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
    c.Text((left + right) / 2 - render::TextWidth(title, kFont) / 2, top - 30, title, kFont,
           kBlack);
    c.Text((left + right) / 2 - render::TextWidth(xlabel, kFont) / 2, bottom + 34, xlabel, kFont,
           kAxis);
    c.Text(8, top - 30, ylabel, kFont, kAxis);
  }
};

// Maps world coordinates onto a pixel rectangle with equal scale on both axes (y up).
struct WorldView {
  double scale = 1;  // pixels per meter
  float ox = 0, oy = 0;
  Vec2 lower;

  WorldView(Vec2 lo, Vec2 hi, float left, float top, float width, float height) : lower(lo) {
    const double w = std::max(hi.x - lo.x, 1e-6), h = std::max(hi.y - lo.y, 1e-6);
    scale = std::min(width / w, height / h);
    ox = left + static_cast<float>((width - w * scale) / 2);
    oy = top + static_cast<float>((height + h * scale) / 2);
  }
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

  MapPlot(Vec2 lo, Vec2 hi, float l, float t, float w, float h)
      : left(l), top(t), right(l + w), bottom(t + h), view(lo, hi, l, t, w, h) {}
  double WorldX(float px) const { return view.lower.x + (px - view.ox) / view.scale; }
  double WorldY(float py) const { return view.lower.y + (view.oy - py) / view.scale; }

  void Grid(Canvas& c, Rgb color) const {
    for (double t : Ticks(WorldX(left), WorldX(right), 8)) {
      const float x = view(t, 0).x;
      c.Lines({{x, top}, {x, bottom}}, 1, color);
    }
    for (double t : Ticks(WorldY(bottom), WorldY(top), 8)) {
      const float y = view(0, t).y;
      c.Lines({{left, y}, {right, y}}, 1, color);
    }
  }

  // Paints the margins white, then draws the frame and the metre tick labels.
  void Finish(Canvas& c) const {
    const auto w = static_cast<float>(c.width()), h = static_cast<float>(c.height());
    c.Rect(0, 0, w, top, kWhite);
    c.Rect(0, bottom, w, h, kWhite);
    c.Rect(0, top, left, bottom, kWhite);
    c.Rect(right, top, w, bottom, kWhite);
    c.Lines({{left, top}, {left, bottom}, {right, bottom}, {right, top}, {left, top}}, 1.5f, kAxis);
    for (double t : Ticks(WorldX(left), WorldX(right), 8)) {
      const float x = view(t, 0).x;
      const std::string s = Format(t);
      c.Lines({{x, bottom}, {x, bottom + 5}}, 1, kAxis);
      c.Text(x - render::TextWidth(s, kSmallFont) / 2, bottom + 9, s, kSmallFont, kAxis);
    }
    for (double t : Ticks(WorldY(bottom), WorldY(top), 8)) {
      const float y = view(0, t).y;
      const std::string s = Format(t);
      c.Lines({{left - 5, y}, {left, y}}, 1, kAxis);
      c.Text(left - 9 - render::TextWidth(s, kSmallFont), y - 5, s, kSmallFont, kAxis);
    }
    c.Text((left + right) / 2 - render::TextWidth("x (m)", kSmallFont) / 2, bottom + 26, "x (m)",
           kSmallFont, kAxis);
    c.Text(4, top - 18, "y (m)", kSmallFont, kAxis);
  }
};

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

// A distinct colour per action: hue by turn (right blue, straight green, left orange), darker
// for faster.
Rgb ActionColor(int action) {
  constexpr Rgb kHue[] = {{31, 119, 180}, {44, 160, 44}, {255, 127, 14}};
  const int iv = action / 3, iw = action % 3;
  return Lerp(kWhite, kHue[iw], 0.35 + 0.325 * iv);
}

}  // namespace

VisitGrid::VisitGrid(const Map& map, int target_cells) {
  const double w = std::max(map.upper.x - map.lower.x, 1e-3);
  const double h = std::max(map.upper.y - map.lower.y, 1e-3);
  // About the robot's size, but no more than target_cells along the longer side.
  const double cell = std::max(kVisitCell, std::max(w, h) / std::max(target_cells, 1));
  inv_cell_ = 1.0 / cell;
  origin_ = map.lower;
  cols_ = std::max(1, static_cast<int>(std::ceil(w / cell)));
  rows_ = std::max(1, static_cast<int>(std::ceil(h / cell)));
  counts_.assign(static_cast<size_t>(cols_) * rows_, 0);
}

FigureRecorder::FigureRecorder(const Map& map, int snapshot_every)
    : grid_(map), every_(std::max(1, snapshot_every)) {}

QSnapshot FigureRecorder::Snapshot(int episode, const QTable& q) const {
  QSnapshot s;
  s.episode = episode;
  for (int k = 0; k < kNumStates; ++k) s.greedy[k] = visited_[k] ? q.Greedy(k) : -1;
  return s;
}

void FigureRecorder::OnEpisode(const EpisodeRecord& record, const QTable& q) {
  if (record.episode % every_ == 0) snapshots_.push_back(Snapshot(record.episode, q));
}

void FigureRecorder::Finish(int last_episode, const QTable& q) {
  if (snapshots_.empty() || snapshots_.back().episode != last_episode) {
    snapshots_.push_back(Snapshot(last_episode, q));
  }
}

constexpr Rgb kRawColor{158, 202, 225};
constexpr Rgb kMeanColor{8, 81, 156};
constexpr Rgb kBandColor{230, 236, 245};
constexpr Rgb kThresholdColor{214, 39, 40};

// The axes of a per-episode figure: episodes 0..n-1 across, the values and the threshold up.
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

// The threshold, dashed across the plot and labelled in the right margin.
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

struct LegendItem {
  std::string label;
  Rgb color;
  bool box;  // a filled box (a band) rather than a line
};

// One row of items below the x-axis label, outside the plot area.
void Legend(Canvas& c, const Axes& ax, const std::vector<LegendItem>& items) {
  float x = ax.left;
  const float y = ax.bottom + 62;
  for (const LegendItem& it : items) {
    if (it.box) {
      c.Rect(x, y - 6, x + 30, y + 6, it.color);
    } else {
      c.Lines({{x, y}, {x + 30, y}}, 2.5f, it.color);
    }
    c.Text(x + 38, y - 5, it.label, kSmallFont, kAxis);
    x += 38 + render::TextWidth(it.label, kSmallFont) + 28;
  }
}

void DrawGoal(Canvas& c, const WorldView& v, const Circle& goal) {
  std::vector<Point> ring;
  for (int i = 0; i <= 64; ++i) {
    const double a = 2 * std::numbers::pi * i / 64;
    ring.push_back(
        v(goal.center.x + goal.radius * std::cos(a), goal.center.y + goal.radius * std::sin(a)));
  }
  c.Lines(ring, 2.5f, {31, 119, 180});
}

// A start pose: a triangle pointing along the heading.
void DrawStart(Canvas& c, const WorldView& v, const Pose& s) {
  const double r = 0.25, yaw = s.yaw;
  c.Polygon({v(s.x + r * std::cos(yaw), s.y + r * std::sin(yaw)),
             v(s.x + r * 0.6 * std::cos(yaw + 2.4), s.y + r * 0.6 * std::sin(yaw + 2.4)),
             v(s.x + r * 0.6 * std::cos(yaw - 2.4), s.y + r * 0.6 * std::sin(yaw - 2.4))},
            {44, 160, 44});
}

void WriteRewardFigure(const std::string& path, const std::vector<EpisodeRecord>& episodes,
                       double threshold, int converged_episode) {
  auto c = render::MakeCanvas(kLineFigureWidth, kLineFigureHeight);
  c->Clear(kWhite);
  std::vector<double> returns;
  for (const auto& e : episodes) returns.push_back(e.episode_return);
  const Axes ax = LineAxes(returns, {}, threshold);
  ax.Draw(*c, "Cumulative reward per episode", "episode", "return");
  std::vector<Point> raw, avg;
  double window_sum = 0;
  constexpr int kWindow = 20;
  for (size_t k = 0; k < episodes.size(); ++k) {
    raw.push_back({ax.X(k), ax.Y(episodes[k].episode_return)});
    window_sum += episodes[k].episode_return;
    if (k >= kWindow) window_sum -= episodes[k - kWindow].episode_return;
    avg.push_back({ax.X(k), ax.Y(window_sum / std::min<size_t>(k + 1, kWindow))});
  }
  c->Lines(raw, 1.0f, kRawColor);
  c->Lines(avg, 2.5f, kMeanColor);
  ThresholdLine(*c, ax, threshold);
  if (converged_episode >= 0) {
    const float x = ax.X(converged_episode);
    c->Lines({{x, ax.top}, {x, ax.bottom}}, 2.0f, {44, 160, 44});
    // Above the plot, in the band between the title and the frame.
    const std::string s = "converged at episode " + std::to_string(converged_episode);
    const float w = render::TextWidth(s, kSmallFont);
    c->Text(std::clamp(x - w / 2, ax.left, ax.right - w), ax.top - 16, s, kSmallFont,
            {44, 120, 44});
  }
  Legend(*c, ax,
         {{"return", kRawColor, false},
          {"moving average (20)", kMeanColor, false},
          {"threshold", kThresholdColor, false}});
  Save(*c, path);
}
void WriteQTableEvolutionFigure(const std::string& path, const std::vector<QSnapshot>& all,
                                const ActionSet& actions) {
  // At most 30 columns, evenly spaced, always including the last snapshot.
  std::vector<QSnapshot> cols;
  const size_t n = all.size(), keep = std::min<size_t>(n, 30);
  for (size_t k = 0; k < keep; ++k)
    cols.push_back(all[keep == 1 ? n - 1 : k * (n - 1) / (keep - 1)]);
  constexpr float kRow = 11, kLabel = 190, kTop = 70;
  const float cell_w =
      cols.empty() ? 20 : std::max(16.0f, 600.0f / static_cast<float>(cols.size()));
  const int width = static_cast<int>(kLabel + cell_w * std::max<size_t>(cols.size(), 1) + 250);
  const int height = static_cast<int>(kTop + kRow * kNumStates + 70);
  auto c = render::MakeCanvas(width, height);
  c->Clear(kWhite);
  const std::string title = "Greedy action per state during training";
  c->Text(width / 2.0f - render::TextWidth(title, kFont) / 2, 14, title, kFont, kBlack);
  c->Text(10, kTop - 22, "state: front/front_right/right/orientation", 1.3f, kAxis);
  constexpr const char* kBins = "CGF";
  constexpr const char* kOri[] = {"left", "algn", "right"};
  for (int s = 0; s < kNumStates; ++s) {
    char label[48];
    std::snprintf(label, sizeof label, "%2d %c/%c/%c/%s", s, kBins[s / 27], kBins[s / 9 % 3],
                  kBins[s / 3 % 3], kOri[s % 3]);
    c->Text(10, kTop + s * kRow + 1, label, 1.2f, kAxis);
  }
  for (size_t k = 0; k < cols.size(); ++k) {
    const float x = kLabel + k * cell_w;
    for (int s = 0; s < kNumStates; ++s) {
      const float y = kTop + s * kRow;
      const int a = cols[k].greedy[s];
      if (a < 0) {
        c->Rect(x, y, x + cell_w - 1, y + kRow - 1, {240, 240, 240});
        c->Lines({{x + 2, y + kRow - 3}, {x + cell_w - 3, y + 2}}, 1.0f, {200, 200, 200});
      } else {
        c->Rect(x, y, x + cell_w - 1, y + kRow - 1, ActionColor(a));
      }
    }
    const size_t every = std::max<size_t>(1, cols.size() / 8);
    const bool last = k + 1 == cols.size();
    if ((k % every == 0 && k + every / 2 + 1 < cols.size()) || last) {
      const std::string e = std::to_string(cols[k].episode);
      c->Text(x, kTop + kNumStates * kRow + 6, e, 1.3f, kAxis);
    }
  }
  const std::string xlabel = "episode";
  c->Text(kLabel + cell_w * cols.size() / 2 - render::TextWidth(xlabel, kFont) / 2,
          kTop + kNumStates * kRow + 30, xlabel, kFont, kAxis);
  // Legend of the nine (v, w) pairs and the unvisited mark.
  const float lx = kLabel + cell_w * cols.size() + 30;
  c->Text(lx, kTop, "action (v m/s, w rad/s)", 1.3f, kBlack);
  for (int a = 0; a < kNumActions; ++a) {
    const float y = kTop + 24 + a * 22;
    c->Rect(lx, y, lx + 18, y + 16, ActionColor(a));
    char label[48];
    std::snprintf(label, sizeof label, "%d: v %.1f, w %+.2f", a, actions.v(a), actions.w(a));
    c->Text(lx + 26, y + 2, label, 1.3f, kAxis);
  }
  const float uy = kTop + 24 + kNumActions * 22;
  c->Rect(lx, uy, lx + 18, uy + 16, {240, 240, 240});
  c->Text(lx + 26, uy + 2, "not visited yet", 1.3f, kAxis);
  Save(*c, path);
}

void WriteHeatmapFigure(const std::string& path, const Map& map, const VisitGrid& grid) {
  constexpr int kPlot = kHeatmapPlot;
  auto c = render::MakeCanvas(kPlot + 280, kPlot + 110);
  c->Clear(kWhite);
  const Vec2 hi{grid.origin().x + grid.cols() * grid.cell(),
                grid.origin().y + grid.rows() * grid.cell()};
  const double margin = 0.03 * std::max(hi.x - grid.origin().x, hi.y - grid.origin().y);
  const MapPlot plot({grid.origin().x - margin, grid.origin().y - margin},
                     {hi.x + margin, hi.y + margin}, kHeatmapLeft, kHeatmapTop, kPlot, kPlot);
  const WorldView& v = plot.view;
  std::uint32_t most = 1;
  for (int j = 0; j < grid.rows(); ++j)
    for (int i = 0; i < grid.cols(); ++i) most = std::max(most, grid.at(i, j));
  const double log_most = std::log1p(static_cast<double>(most));
  const Point p0 = v(grid.origin().x, grid.origin().y), p1 = v(hi.x, hi.y);
  c->Rect(p0.x, p1.y, p1.x, p0.y, kInferno[0]);
  for (int j = 0; j < grid.rows(); ++j) {
    for (int i = 0; i < grid.cols(); ++i) {
      const std::uint32_t n = grid.at(i, j);
      if (n == 0) continue;
      const Point a = v(grid.origin().x + i * grid.cell(), grid.origin().y + j * grid.cell());
      const Point b =
          v(grid.origin().x + (i + 1) * grid.cell(), grid.origin().y + (j + 1) * grid.cell());
      c->Rect(a.x, b.y, b.x + 0.5f, a.y + 0.5f, ColorMap(kInferno, std::log1p(n) / log_most));
    }
  }
  // On the dark background the metre grid is mid-grey.
  plot.Grid(*c, {70, 70, 80});
  DrawWalls(*c, map, v, {150, 150, 150});
  plot.Finish(*c);
  Title(*c, "Robot positions during training (visits, log scale)");
  // Colour bar with log ticks, right of the plot.
  const float bx = plot.right + 40, by0 = plot.top + 30, by1 = plot.bottom - 20;
  for (int k = 0; k < 200; ++k) {
    const float y = by1 - (by1 - by0) * k / 200.0f;
    c->Rect(bx, y - (by1 - by0) / 200.0f - 0.5f, bx + 24, y, ColorMap(kInferno, k / 199.0));
  }
  for (double t = 1; t <= most; t *= 10) {
    const float y = by1 - static_cast<float>(std::log1p(t) / log_most) * (by1 - by0);
    c->Lines({{bx + 24, y}, {bx + 30, y}}, 1, kAxis);
    c->Text(bx + 34, y - 5, Format(t), kSmallFont, kAxis);
  }
  c->Text(bx + 34, by0 - 5, Format(most) + " (max)", kSmallFont, kAxis);
  c->Text(bx - 10, by0 - 24, "visits", kSmallFont, kAxis);
  char scale_label[48];
  std::snprintf(scale_label, sizeof scale_label, "%.1f cm cells", grid.cell() * 100);
  c->Text(plot.right - render::TextWidth(scale_label, kSmallFont), plot.bottom + 26, scale_label,
          kSmallFont, kAxis);
  Save(*c, path);
}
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
  c->Lines({{bx + 4, ly + 60}, {bx + 18, ly + 74}}, 3.0f, {214, 39, 40});
  c->Lines({{bx + 4, ly + 74}, {bx + 18, ly + 60}}, 3.0f, {214, 39, 40});
  c->Text(bx + 30, ly + 62, "collision", kSmallFont, kAxis);
  Save(*c, path);
}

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
void WriteCurveFigure(const std::string& path, const std::vector<CurvePoint>& curve,
                      double threshold) {
  auto c = render::MakeCanvas(kLineFigureWidth, kLineFigureHeight);
  c->Clear(kWhite);
  std::vector<double> lo, hi;
  for (const auto& p : curve) {
    lo.push_back(std::min(p.ci95_lo, p.p2_5));
    hi.push_back(std::max(p.ci95_hi, p.p97_5));
  }
  const Axes ax = LineAxes(lo, hi, threshold);
  ax.Draw(*c, "Mean return across runs (95% confidence band)", "episode", "return");
  // Bands as quads between consecutive episodes.
  for (size_t k = 1; k < curve.size(); ++k) {
    c->Polygon({{ax.X(k - 1), ax.Y(curve[k - 1].p2_5)},
                {ax.X(k), ax.Y(curve[k].p2_5)},
                {ax.X(k), ax.Y(curve[k].p97_5)},
                {ax.X(k - 1), ax.Y(curve[k - 1].p97_5)}},
               kBandColor);
  }
  for (size_t k = 1; k < curve.size(); ++k) {
    c->Polygon({{ax.X(k - 1), ax.Y(curve[k - 1].ci95_lo)},
                {ax.X(k), ax.Y(curve[k].ci95_lo)},
                {ax.X(k), ax.Y(curve[k].ci95_hi)},
                {ax.X(k - 1), ax.Y(curve[k - 1].ci95_hi)}},
               kRawColor);
  }
  std::vector<Point> mean;
  for (size_t k = 0; k < curve.size(); ++k) mean.push_back({ax.X(k), ax.Y(curve[k].mean)});
  c->Lines(mean, 2.5f, kMeanColor);
  ThresholdLine(*c, ax, threshold);
  Legend(*c, ax,
         {{"mean", kMeanColor, false},
          {"95% confidence interval", kRawColor, true},
          {"2.5-97.5 percentiles of runs", kBandColor, true},
          {"threshold", kThresholdColor, false}});
  Save(*c, path);
}
void AnimationRecorder::operator()(const Env& env, const Command& command, const StepResult* step) {
  if (step == nullptr) return;  // the reset; frames start with the first step
  if (steps_++ % every_ != 0) return;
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

void WriteEvalAnimation(const std::string& path, const Map& map, const Task& task,
                        const TaskResult& result, const std::vector<AnimationFrame>& frames,
                        double seconds_per_frame) {
  constexpr float kLeft = 60, kTop = 50, kPlot = 420;
  const PixelFrame frame = TrajectoryFrame(task, result);
  const MapPlot plot(frame.lower_world, frame.upper_world, kLeft, kTop, kPlot, kPlot);
  const WorldView& v = plot.view;
  std::vector<RgbImage> images;
  std::vector<Point> path_so_far;
  auto c =
      render::MakeCanvas(static_cast<int>(kLeft + kPlot + 90), static_cast<int>(kTop + kPlot + 80));
  for (const AnimationFrame& f : frames) {
    c->Clear(kWhite);
    plot.Grid(*c, kGrid);
    DrawWalls(*c, map, v, kWall);
    DrawGoal(*c, v, task.goal);
    for (const Vec2& hit : f.hits) {
      c->Lines({v(f.pose.x, f.pose.y), v(hit.x, hit.y)}, 1.0f, {250, 160, 160});
    }
    path_so_far.push_back(v(f.pose.x, f.pose.y));
    c->Lines(path_so_far, 3.0f, {31, 119, 180});
    std::vector<Point> body;
    constexpr double kRadius = 0.1;  // meters, the robot's base
    for (int i = 0; i < 24; ++i) {
      const double a = 2 * std::numbers::pi * i / 24;
      body.push_back(v(f.pose.x + kRadius * std::cos(a), f.pose.y + kRadius * std::sin(a)));
    }
    c->Polygon(body, {44, 160, 44});
    c->Lines({v(f.pose.x, f.pose.y),
              v(f.pose.x + 0.25 * std::cos(f.pose.yaw), f.pose.y + 0.25 * std::sin(f.pose.yaw))},
             2.5f, kBlack);
    plot.Finish(*c);
    Title(*c, task.name + "  t = " + Format(std::round(f.time_s * 10) / 10) + " s");
    char label[96];
    std::snprintf(label, sizeof label, "state %s   v %.2f m/s  w %+.2f rad/s",
                  StateName(f.state).c_str(), f.command.v, f.command.w);
    c->Text(kLeft, kTop + kPlot + 50, label, kSmallFont, kBlack);
    images.push_back(c->Read());
  }
  render::WriteGif(path, images, static_cast<int>(std::lround(seconds_per_frame * 100)));
}

}  // namespace wallfollow
