#include <algorithm>
#include <cmath>
#include <limits>
#include <wallfollow/controller.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/start_suggest.hpp>

namespace wallfollow {
namespace {

constexpr double kSampleStep = 0.1;     // meters between candidate positions
constexpr double kTolerance = 0.05;     // meters: how far the clearance may be from the distance
constexpr double kAhead = 1.0;          // meters of wall on the right ahead of the start
constexpr double kGradientStep = 0.05;  // meters, for the direction to the nearest wall
constexpr double kProbeTime = 20.0;     // simulated seconds of the PD run that places the goal
constexpr double kMinGoalGap = 2.0;     // meters from start to goal for a task worth running
constexpr double kGoalRadius = 0.5;     // meters
constexpr double kTimeFactor = 3.0;     // the task's time limit over the PD controller's time
constexpr double kMinSpread = 0.5;      // meters: no two suggestions nearer than this
constexpr double kMaxSamples = 4e6;     // candidate positions: coarser on maps over 200 m wide

// m/s, the report's fastest action, at which kMinGoalGap and kGoalRadius hold as they are.
constexpr double kReferenceSpeed = 0.8;

// Positions `distance` from the nearest wall, heading so that the wall is on the right, where the
// wall goes on (at about the same distance) for kAhead. The nearest wall's direction is the
// clearance's downhill gradient, so rough SLAM walls work as well as straight ones.
std::vector<Pose> Candidates(const WallIndex& index, double distance) {
  std::vector<Pose> out;
  const Map& m = index.map();
  const auto clearance = [&](double x, double y) { return index.Clearance({x, y}); };
  // Bounded in time whatever the map's extent (walls kilometres apart).
  const double w = m.upper.x - m.lower.x, h = m.upper.y - m.lower.y;
  const double step = std::max(kSampleStep, std::sqrt(w * h / kMaxSamples));
  for (double y = m.lower.y + step / 2; y < m.upper.y; y += step) {
    for (double x = m.lower.x + step / 2; x < m.upper.x; x += step) {
      if (std::abs(clearance(x, y) - distance) > kTolerance) continue;
      const double gx = clearance(x + kGradientStep, y) - clearance(x - kGradientStep, y);
      const double gy = clearance(x, y + kGradientStep) - clearance(x, y - kGradientStep);
      const double g = std::hypot(gx, gy);
      if (g < 1e-9) continue;
      // The wall lies along w = -gradient; the heading h with w on its right, (h.y, -h.x) = w.
      const double hx = gy / g, hy = -gx / g;
      bool follows = true;
      for (double t : {0.5 * kAhead, kAhead}) {
        const double c = clearance(x + hx * t, y + hy * t);
        follows = follows && c >= distance - 2 * kTolerance && c <= distance + 4 * kTolerance;
      }
      if (follows) out.push_back({x, y, std::atan2(hy, hx)});
    }
  }
  return out;
}

// Farthest-point selection: the first candidate, then each time the one farthest from all chosen.
std::vector<Pose> Spread(const std::vector<Pose>& candidates, int count) {
  std::vector<Pose> chosen;
  if (candidates.empty() || count <= 0) return chosen;
  std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::infinity());
  size_t next = 0;
  while (static_cast<int>(chosen.size()) < count) {
    chosen.push_back(candidates[next]);
    double best = 0;
    for (size_t k = 0; k < candidates.size(); ++k) {
      const double d =
          std::hypot(candidates[k].x - chosen.back().x, candidates[k].y - chosen.back().y);
      nearest[k] = std::min(nearest[k], d);
      if (nearest[k] > best) {
        best = nearest[k];
        next = k;
      }
    }
    if (best < kMinSpread) break;  // every candidate is next to a chosen one
  }
  return chosen;
}

// The factor on kMinGoalGap and kGoalRadius for a robot slower than the report's: 1 for the
// Triton, 0.275 for a TurtleBot3 Burger (0.22 m/s), which the PD controller takes about 1.9 m in
// 20 s.
double LengthScale(const EnvConfig& config) {
  const auto& v = config.actions.linear;
  return std::min(1.0, *std::max_element(v.begin(), v.end()) / kReferenceSpeed);
}

}  // namespace

double SuggestMinGoalGap(const EnvConfig& config) { return kMinGoalGap * LengthScale(config); }

std::vector<SuggestedStart> SuggestStarts(const WallIndex& index, const EnvConfig& config,
                                          int count, double distance) {
  std::vector<SuggestedStart> out;
  Env env(index, config);
  PdConfig pd = PdConfigFor(config.perception, config.actions);
  pd.target = distance;
  const Controller controller = PdController(pd);
  for (const Pose& p : Spread(Candidates(index, distance), count)) {
    SuggestedStart s;
    s.start = p;
    s.clearance = index.Clearance({p.x, p.y});
    // A goal nobody reaches: the run lasts kProbeTime unless it collides.
    Task probe{
        "probe", p, {{index.map().upper.x + 1e3, index.map().upper.y + 1e3}, 1e-3}, kProbeTime};
    const TaskResult r = EvaluateTask(env, controller, probe);
    const Pose& end = r.trajectory.back();
    if (!r.collided && std::hypot(end.x - p.x, end.y - p.y) >= SuggestMinGoalGap(config)) {
      s.has_task = true;
      // At least turtlebot3_world's 0.25 m.
      s.goal = {{end.x, end.y}, kGoalRadius * std::max(0.5, LengthScale(config))};
      s.time_limit = kTimeFactor * kProbeTime;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace wallfollow
