#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <wallfollow/controller.hpp>
#include <wallfollow/spaces.hpp>

namespace wallfollow {

Command PdWallFollower(const PdConfig& c, const Observation& o) {
  // The wall on the right: the nearer of the side sector and the diagonal one projected sideways.
  const double d = std::min(o.right, o.front_right * std::cos(std::numbers::pi / 4));
  Command cmd;
  if (o.front < c.front_guard) {
    cmd = {c.slow, c.w_max};
  } else if (!(d < c.lost_above)) {
    cmd.v = c.cruise;
    cmd.w = -c.cruise / c.search_radius;
  } else {
    const double e = d - c.target;
    cmd.w = -c.kp * e + c.kd * o.phi;
    // Slow down when the front is getting near or the turn is sharp.
    const double ahead = std::clamp((o.front - c.front_guard) / c.slow_over, 0.0, 1.0);
    cmd.v = c.slow + (c.cruise - c.slow) * ahead;
  }
  cmd.v = std::clamp(cmd.v, c.v_min, c.v_max);
  cmd.w = std::clamp(cmd.w, -c.w_max, c.w_max);
  return cmd;
}

PdConfig PdConfigFor(const PerceptionConfig& perception, const ActionSet& actions) {
  const PdConfig report;
  PdConfig c;
  c.target = (perception.close_below + perception.far_above) / 2;
  const double length = c.target / report.target;  // 1 for the report's bands
  c.v_min = c.slow = actions.linear[0];
  c.cruise = actions.linear[1];
  c.v_max = actions.linear[2];
  const double speed = c.cruise / report.cruise;  // 1 for the report's actions
  c.w_max = std::max(std::abs(actions.angular[0]), std::abs(actions.angular[2]));
  c.front_guard = report.front_guard * length;
  c.slow_over = report.slow_over * length;
  c.lost_above = report.lost_above * length;
  c.search_radius = report.search_radius * length;
  c.kd = report.kd * speed / length;
  c.kp = report.kp * speed / (length * length);
  return c;
}

namespace {

// The index of the entry of `values` nearest to x (ties: the lower index).
int Nearest(const std::array<double, 3>& values, double x) {
  int best = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(values[k] - x) < std::abs(values[best] - x)) best = k;
  }
  return best;
}

}  // namespace

int RuleAction(int state) {
  using enum DistanceBin;
  using enum Orientation;
  const auto [front, front_right, right, orientation] = BinsOf(state);
  const auto action = [](int speed, int turn) { return (3 * speed) + turn; };
  if (front == kClose || front_right == kClose) return action(0, 2);
  if (right == kClose) {  // away from the wall, unless already leaving it
    if (orientation == kLeftBiased) return front == kFar ? action(1, 1) : action(0, 1);
    return front == kFar ? action(1, 2) : action(0, 2);
  }
  if (front == kGood) return orientation == kRightBiased ? action(0, 2) : action(1, 2);
  if (right == kGood) {
    if (orientation == kAligned) return front_right == kFar ? action(2, 1) : action(1, 1);
    return orientation == kRightBiased ? action(1, 2) : action(1, 0);
  }
  if (front_right == kGood) return orientation == kLeftBiased ? action(1, 0) : action(1, 1);
  return front == kFar ? action(1, 0) : action(0, 0);  // the wall ended: turn round its end
}

int NearestAction(const ActionSet& actions, const Command& cmd) {
  return (3 * Nearest(actions.linear, cmd.v)) + Nearest(actions.angular, cmd.w);
}

}  // namespace wallfollow
