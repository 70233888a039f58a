#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>
#include <wallfollow/figures.hpp>

#include "plot.hpp"

namespace wallfollow {

using namespace plot;

std::string HeatmapCaption(const std::vector<WorldTally>& tallies) {
  int total = 0;
  for (const WorldTally& t : tallies) total += t.episodes;
  if (tallies.empty() || tallies.front().episodes == total) return "";
  return std::to_string(tallies.front().episodes) + " of the " + std::to_string(total) +
         " episodes ran on this map; the others' positions are not counted";
}

void WriteHeatmapFigure(const std::string& path, const Map& map, const VisitGrid& grid,
                        const std::string& caption) {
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
  // The map's name when it fits: a SLAM map's heatmap is not the largemaze's.
  const std::string named =
      "Robot positions on " + map.name + " during training (visits, log scale)";
  Title(*c, !map.name.empty() && render::TextWidth(named, kFont) < c->width() - 20
                ? named
                : "Robot positions during training (visits, log scale)");
  if (!caption.empty()) {
    c->Text(c->width() / 2.0f - render::TextWidth(caption, kSmallFont) / 2, 36, caption, kSmallFont,
            kAxis);
  }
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

}  // namespace wallfollow
