#include <algorithm>
#include <cmath>
#include <string>
#include <wallfollow/figures.hpp>

#include "plot.hpp"

namespace wallfollow {

using namespace plot;

namespace {

constexpr int kWindow = 20;  // episodes of the moving average

// One series of the figure: the episodes of one world (or of all), light raw returns and a dark
// moving average over its own last kWindow episodes.
struct Series {
  std::string label;
  Rgb raw, mean;
  std::vector<Point> raw_points, mean_points;
};

// Map worlds get warm colours, the generated courses the blue of the single-world figure.
constexpr Rgb kMapRaw[] = {{253, 190, 133}, {188, 189, 220}, {199, 233, 192}};
constexpr Rgb kMapMean[] = {{217, 72, 1}, {84, 39, 143}, {35, 139, 69}};

std::string Label(const WorldTally& t) {
  const int percent =
      t.episodes > 0 ? static_cast<int>(std::lround(100.0 * t.collisions / t.episodes)) : 0;
  return t.name + " (" + std::to_string(t.episodes) + " episodes, " + std::to_string(percent) +
         "% collided)";
}

std::vector<Series> MakeSeries(const std::vector<EpisodeRecord>& episodes,
                               const std::vector<WorldTally>& worlds, const Axes& ax) {
  std::vector<Series> out;
  std::vector<const WorldTally*> groups;
  if (worlds.size() < 2) {
    out.push_back({"return", kRawColor, kMeanColor, {}, {}});
    groups.push_back(nullptr);
  } else {
    size_t maps = 0;
    for (const WorldTally& t : worlds) {
      const size_t m = std::min<size_t>(maps, std::size(kMapRaw) - 1);
      out.push_back({Label(t),
                     t.generated ? kRawColor : kMapRaw[m],
                     t.generated ? kMeanColor : kMapMean[m],
                     {},
                     {}});
      groups.push_back(&t);
      maps += t.generated ? 0 : 1;
    }
  }
  std::vector<std::vector<double>> windows(out.size());
  std::vector<double> sums(out.size(), 0.0);
  for (size_t k = 0; k < episodes.size(); ++k) {
    const EpisodeRecord& e = episodes[k];
    for (size_t g = 0; g < out.size(); ++g) {
      if (groups[g] != nullptr && !groups[g]->Covers(e.world)) continue;
      auto& w = windows[g];
      w.push_back(e.episode_return);
      sums[g] += e.episode_return;
      if (w.size() > kWindow) sums[g] -= w[w.size() - kWindow - 1];
      out[g].raw_points.push_back({ax.X(k), ax.Y(e.episode_return)});
      const double n = static_cast<double>(std::min<size_t>(w.size(), kWindow));
      out[g].mean_points.push_back({ax.X(k), ax.Y(sums[g] / n)});
    }
  }
  return out;
}

void ConvergedMark(Canvas& c, const Axes& ax, int converged_episode) {
  const float x = ax.X(converged_episode);
  c.Lines({{x, ax.top}, {x, ax.bottom}}, 2.0f, {44, 160, 44});
  // Above the plot, in the band between the title and the frame.
  const std::string s = "converged at episode " + std::to_string(converged_episode);
  const float w = render::TextWidth(s, kSmallFont);
  c.Text(std::clamp(x - w / 2, ax.left, ax.right - w), ax.top - 16, s, kSmallFont, {44, 120, 44});
}

// The episode whose table validation kept: a dashed line, labelled inside the plot's top so
// that it never covers the converged label above the frame.
void KeptMark(Canvas& c, const Axes& ax, int kept_episode) {
  constexpr Rgb kKept{148, 103, 189};
  const float x = ax.X(kept_episode);
  constexpr float kDash = 8;
  for (float y = ax.top; y < ax.bottom; y += 2 * kDash) {
    c.Lines({{x, y}, {x, std::min(y + kDash, ax.bottom)}}, 2.0f, kKept);
  }
  const std::string s = "kept the table of episode " + std::to_string(kept_episode);
  const float w = render::TextWidth(s, kSmallFont);
  c.Text(std::clamp(x + 6, ax.left, ax.right - w - 4), ax.top + 4, s, kSmallFont, kKept);
}

}  // namespace

void WriteRewardFigure(const std::string& path, const std::vector<EpisodeRecord>& episodes,
                       double threshold, int converged_episode,
                       const std::vector<WorldTally>& worlds, int kept_episode) {
  auto c = render::MakeCanvas(kLineFigureWidth, kLineFigureHeight);
  c->Clear(kWhite);
  std::vector<double> returns;
  for (const auto& e : episodes) returns.push_back(e.episode_return);
  const Axes ax = LineAxes(returns, {}, threshold);
  ax.Draw(*c,
          worlds.size() < 2 ? "Cumulative reward per episode"
                            : "Cumulative reward per episode, per world",
          "episode", "return");
  const std::vector<Series> series = MakeSeries(episodes, worlds, ax);
  for (const Series& s : series) c->Lines(s.raw_points, 1.0f, s.raw);
  for (const Series& s : series) c->Lines(s.mean_points, 2.5f, s.mean);
  ThresholdLine(*c, ax, threshold);
  if (converged_episode >= 0) ConvergedMark(*c, ax, converged_episode);
  if (kept_episode >= 0) KeptMark(*c, ax, kept_episode);
  std::vector<LegendItem> legend;
  if (series.size() == 1) {
    legend = {{"return", kRawColor, false}, {"moving average (20)", kMeanColor, false}};
  } else {
    for (const Series& s : series) legend.push_back({s.label, s.mean, false});
  }
  legend.push_back({"threshold", kThresholdColor, false});
  Legend(*c, ax, legend);
  if (series.size() > 1) {
    c->Text(ax.left, ax.bottom + 100,
            "light: each episode's return; dark: its world's moving average (20)", kSmallFont,
            kAxis);
  }
  Save(*c, path);
}

}  // namespace wallfollow
