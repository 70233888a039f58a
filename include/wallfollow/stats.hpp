#pragma once

#include <vector>

namespace wallfollow {

// The returns of one training run, for learning curves.
struct ReturnSeries {
  std::vector<double> returns;  // per episode, reward units
  bool converged = false;
  int converged_episode = -1;  // 0-based
};

// The per-episode learning curve across runs of one combination. A run that has stopped
// (converged) contributes its last return to later episodes.
struct CurvePoint {
  int episode = 0;
  int runs_active = 0;              // runs still training at this episode
  double mean = 0, median = 0;      // reward units
  double p2_5 = 0, p97_5 = 0;       // percentiles (linear interpolation)
  double ci95_lo = 0, ci95_hi = 0;  // mean +- 1.96 standard errors
  double converged_fraction = 0;    // runs converged at or before this episode
};
std::vector<CurvePoint> LearningCurve(const std::vector<const ReturnSeries*>& runs);

// Percentile q in [0, 100] of `v` with linear interpolation (numpy's default).
double Percentile(std::vector<double> v, double q);

}  // namespace wallfollow
