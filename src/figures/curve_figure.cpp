#include <wallfollow/figures.hpp>

#include "plot.hpp"

namespace wallfollow {

using namespace plot;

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

}  // namespace wallfollow
