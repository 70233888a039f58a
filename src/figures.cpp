#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <wallfollow/figures.hpp>
#include <wallfollow/image.hpp>

#include "render/canvas.hpp"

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

void WriteRewardFigure(const std::string& path, const std::vector<EpisodeRecord>& episodes,
                       double threshold, int converged_episode) {
  auto c = render::MakeCanvas(1000, 560);
  c->Clear(kWhite);
  double lo = threshold, hi = threshold;
  for (const auto& e : episodes) {
    lo = std::min(lo, e.episode_return);
    hi = std::max(hi, e.episode_return);
  }
  const double pad = 0.05 * (hi - lo + 1);
  const Axes ax{110,      60,      970,
                480,      0,       std::max<double>(1, static_cast<double>(episodes.size()) - 1),
                lo - pad, hi + pad};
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
  c->Lines(raw, 1.0f, {158, 202, 225});
  c->Lines(avg, 2.5f, {8, 81, 156});
  // The threshold, dashed.
  for (double x = ax.left; x < ax.right; x += 16) {
    c->Lines({{static_cast<float>(x), ax.Y(threshold)},
              {static_cast<float>(std::min<double>(x + 9, ax.right)), ax.Y(threshold)}},
             2.0f, {214, 39, 40});
  }
  if (converged_episode >= 0) {
    c->Lines({{ax.X(converged_episode), ax.top}, {ax.X(converged_episode), ax.bottom}}, 2.0f,
             {44, 160, 44});
    c->Text(ax.X(converged_episode) - 200, ax.top + 8,
            "converged at " + std::to_string(converged_episode), kSmallFont, {44, 120, 44});
  }
  // Legend, on a white box.
  const float lx = ax.left + 14, ly = ax.bottom - 70;
  c->Rect(lx - 6, ly - 12, lx + 300, ly + 52, kWhite);
  c->Lines({{lx, ly}, {lx + 30, ly}}, 1.0f, {158, 202, 225});
  c->Text(lx + 38, ly - 5, "return", kSmallFont, kAxis);
  c->Lines({{lx, ly + 20}, {lx + 30, ly + 20}}, 2.5f, {8, 81, 156});
  c->Text(lx + 38, ly + 15, "moving average (20)", kSmallFont, kAxis);
  c->Lines({{lx, ly + 40}, {lx + 30, ly + 40}}, 2.0f, {214, 39, 40});
  c->Text(lx + 38, ly + 35, "threshold " + Format(threshold), kSmallFont, kAxis);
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
  constexpr int kPlot = 640;
  auto c = render::MakeCanvas(kPlot + 220, kPlot + 100);
  c->Clear(kWhite);
  const std::string title = "Robot positions during training (visits, log scale)";
  c->Text((kPlot + 220) / 2.0f - render::TextWidth(title, kFont) / 2, 14, title, kFont, kBlack);
  const Vec2 hi{grid.origin().x + grid.cols() * grid.cell(),
                grid.origin().y + grid.rows() * grid.cell()};
  const WorldView v(grid.origin(), hi, 40, 60, kPlot, kPlot);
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
  DrawWalls(*c, map, v, {150, 150, 150});
  // Colour bar with log ticks.
  const float bx = kPlot + 70, by0 = 80, by1 = 60 + kPlot - 20;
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
  c->Text(40, 60 + kPlot + 12, scale_label, kSmallFont, kAxis);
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
  constexpr int kPlot = 600;
  const WorldView v(lo, hi, 30, 60, kPlot, kPlot);
  PixelFrame f;
  f.width = kPlot + 200;
  f.height = kPlot + 100;
  f.scale = v.scale;
  f.ox = v.ox;
  f.oy = v.oy;
  f.lower = v.lower;
  return f;
}

void WriteTrajectoryFigure(const std::string& path, const Map& map, const Task& task,
                           const TaskResult& result) {
  const PixelFrame frame = TrajectoryFrame(task, result);
  constexpr int kPlot = 600;
  auto c = render::MakeCanvas(frame.width, frame.height);
  c->Clear(kWhite);
  const std::string title = task.name + ": " +
                            (result.success    ? "reached the goal"
                             : result.collided ? "collided"
                                               : "timed out") +
                            " in " + Format(result.sim_time_s) + " s";
  c->Text(frame.width / 2.0f - render::TextWidth(title, kFont) / 2, 14, title, kFont, kBlack);
  WorldView v({0, 0}, {1, 1}, 0, 0, 1, 1);
  v.scale = frame.scale;
  v.ox = static_cast<float>(frame.ox);
  v.oy = static_cast<float>(frame.oy);
  v.lower = frame.lower;
  DrawWalls(*c, map, v, kWall);
  // Goal circle.
  std::vector<Point> ring;
  for (int i = 0; i <= 64; ++i) {
    const double a = 2 * std::numbers::pi * i / 64;
    ring.push_back(v(task.goal.center.x + task.goal.radius * std::cos(a),
                     task.goal.center.y + task.goal.radius * std::sin(a)));
  }
  c->Lines(ring, 2.5f, {31, 119, 180});
  // The path, coloured by time.
  std::vector<Point> pts;
  std::vector<Rgb> colors;
  const size_t n = result.trajectory.size();
  for (size_t k = 0; k < n; ++k) {
    pts.push_back(v(result.trajectory[k].x, result.trajectory[k].y));
    colors.push_back(ColorMap(kViridis, n > 1 ? static_cast<double>(k) / (n - 1) : 0.0));
  }
  c->Lines(pts, 4.0f, kBlack, colors);
  // Start pose: a triangle pointing along the heading.
  const double r = 0.25, yaw = task.start.yaw;
  c->Polygon({v(task.start.x + r * std::cos(yaw), task.start.y + r * std::sin(yaw)),
              v(task.start.x + r * 0.6 * std::cos(yaw + 2.4),
                task.start.y + r * 0.6 * std::sin(yaw + 2.4)),
              v(task.start.x + r * 0.6 * std::cos(yaw - 2.4),
                task.start.y + r * 0.6 * std::sin(yaw - 2.4))},
             {44, 160, 44});
  if (result.collided && n > 0) {
    const Point p = pts.back();
    c->Lines({{p.x - 10, p.y - 10}, {p.x + 10, p.y + 10}}, 4.0f, {214, 39, 40});
    c->Lines({{p.x - 10, p.y + 10}, {p.x + 10, p.y - 10}}, 4.0f, {214, 39, 40});
  }
  // Time colour bar and legend.
  const float bx = kPlot + 60, by0 = 90, by1 = 400;
  for (int k = 0; k < 100; ++k) {
    const float y = by0 + (by1 - by0) * k / 100.0f;
    c->Rect(bx, y, bx + 22, y + (by1 - by0) / 100.0f + 0.5f, ColorMap(kViridis, k / 99.0));
  }
  c->Text(bx - 6, by0 - 22, "time (s)", kSmallFont, kAxis);
  c->Text(bx + 28, by0 - 4, "0", kSmallFont, kAxis);
  c->Text(bx + 28, by1 - 8, Format(result.sim_time_s), kSmallFont, kAxis);
  c->Polygon({{bx + 11, 430}, {bx, 446}, {bx + 22, 446}}, {44, 160, 44});
  c->Text(bx + 30, 434, "start", kSmallFont, kAxis);
  c->Lines({{bx, 470}, {bx + 22, 470}}, 2.5f, {31, 119, 180});
  c->Text(bx + 30, 464, "goal", kSmallFont, kAxis);
  c->Lines({{bx + 4, 490}, {bx + 18, 504}}, 3.0f, {214, 39, 40});
  c->Lines({{bx + 4, 504}, {bx + 18, 490}}, 3.0f, {214, 39, 40});
  c->Text(bx + 30, 492, "collision", kSmallFont, kAxis);
  Save(*c, path);
}

void WriteCurveFigure(const std::string& path, const std::vector<CurvePoint>& curve,
                      double threshold) {
  auto c = render::MakeCanvas(1000, 560);
  c->Clear(kWhite);
  double lo = threshold, hi = threshold;
  for (const auto& p : curve) {
    lo = std::min({lo, p.ci95_lo, p.p2_5});
    hi = std::max({hi, p.ci95_hi, p.p97_5});
  }
  const double pad = 0.05 * (hi - lo + 1);
  const Axes ax{110,      60,      970,
                480,      0,       std::max<double>(1, static_cast<double>(curve.size()) - 1),
                lo - pad, hi + pad};
  ax.Draw(*c, "Mean return across runs (95% confidence band)", "episode", "return");
  // Bands as quads between consecutive episodes.
  for (size_t k = 1; k < curve.size(); ++k) {
    c->Polygon({{ax.X(k - 1), ax.Y(curve[k - 1].p2_5)},
                {ax.X(k), ax.Y(curve[k].p2_5)},
                {ax.X(k), ax.Y(curve[k].p97_5)},
                {ax.X(k - 1), ax.Y(curve[k - 1].p97_5)}},
               {230, 236, 245});
  }
  for (size_t k = 1; k < curve.size(); ++k) {
    c->Polygon({{ax.X(k - 1), ax.Y(curve[k - 1].ci95_lo)},
                {ax.X(k), ax.Y(curve[k].ci95_lo)},
                {ax.X(k), ax.Y(curve[k].ci95_hi)},
                {ax.X(k - 1), ax.Y(curve[k - 1].ci95_hi)}},
               {158, 202, 225});
  }
  std::vector<Point> mean;
  for (size_t k = 0; k < curve.size(); ++k) mean.push_back({ax.X(k), ax.Y(curve[k].mean)});
  c->Lines(mean, 2.5f, {8, 81, 156});
  c->Lines({{ax.left, ax.Y(threshold)}, {ax.right, ax.Y(threshold)}}, 1.5f, {214, 39, 40});
  const float lx = ax.left + 14, ly = ax.bottom - 70;
  c->Rect(lx - 6, ly - 12, lx + 360, ly + 52, kWhite);
  c->Lines({{lx, ly}, {lx + 30, ly}}, 2.5f, {8, 81, 156});
  c->Text(lx + 38, ly - 5, "mean", kSmallFont, kAxis);
  c->Rect(lx, ly + 14, lx + 30, ly + 26, {158, 202, 225});
  c->Text(lx + 38, ly + 15, "95% confidence interval", kSmallFont, kAxis);
  c->Rect(lx, ly + 34, lx + 30, ly + 46, {230, 236, 245});
  c->Text(lx + 38, ly + 35, "2.5-97.5 percentiles of runs", kSmallFont, kAxis);
  Save(*c, path);
}

}  // namespace wallfollow
