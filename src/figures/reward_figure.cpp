#include <algorithm>
#include <string>
#include <wallfollow/figures.hpp>

#include "plot.hpp"

namespace wallfollow {

using namespace plot;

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

}  // namespace wallfollow
