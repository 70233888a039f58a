#include <algorithm>
#include <cmath>
#include <numbers>
#include <wallfollow/controller.hpp>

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
    const double ahead = std::clamp((o.front - c.front_guard) / 1.5, 0.0, 1.0);
    cmd.v = c.slow + (c.cruise - c.slow) * ahead;
  }
  cmd.v = std::clamp(cmd.v, c.v_min, c.v_max);
  cmd.w = std::clamp(cmd.w, -c.w_max, c.w_max);
  return cmd;
}

}  // namespace wallfollow
