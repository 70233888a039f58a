#include <algorithm>
#include <cmath>
#include <wallfollow/stats.hpp>

namespace wallfollow {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double h = static_cast<double>(v.size() - 1) * q / 100.0;
  const auto lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::vector<CurvePoint> LearningCurve(const std::vector<const ReturnSeries*>& runs) {
  size_t longest = 0;
  for (const ReturnSeries* r : runs) longest = std::max(longest, r->returns.size());
  std::vector<CurvePoint> curve;
  std::vector<double> v;
  for (size_t e = 0; e < longest; ++e) {
    CurvePoint p;
    p.episode = static_cast<int>(e);
    v.clear();
    int converged = 0;
    for (const ReturnSeries* r : runs) {
      if (r->returns.empty()) continue;
      v.push_back(r->returns[std::min(e, r->returns.size() - 1)]);
      p.runs_active += e < r->returns.size() ? 1 : 0;
      converged += r->converged && r->converged_episode <= static_cast<int>(e) ? 1 : 0;
    }
    const double n = static_cast<double>(v.size());
    double sum = 0, sq = 0;
    for (double x : v) sum += x;
    p.mean = sum / n;
    for (double x : v) sq += (x - p.mean) * (x - p.mean);
    const double se = v.size() > 1 ? std::sqrt(sq / (n - 1)) / std::sqrt(n) : 0.0;
    p.median = Percentile(v, 50);
    p.p2_5 = Percentile(v, 2.5);
    p.p97_5 = Percentile(v, 97.5);
    p.ci95_lo = p.mean - 1.96 * se;
    p.ci95_hi = p.mean + 1.96 * se;
    p.converged_fraction = converged / n;
    curve.push_back(p);
  }
  return curve;
}

}  // namespace wallfollow
