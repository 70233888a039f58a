#pragma once

#include <wallfollow/perception.hpp>

namespace wallfollow {

// R = R_proximity + R_wall_following + R_collision, evaluated on the observation after a step.
struct RewardConfig {
  double good_aligned = 10.0;   // reward units: right sector Good and orientation aligned
  double close = -5.0;          // reward units: otherwise, if any sector is Close
  double follow_step = 10.0;    // reward units per step of the current wall-following streak
  double collision = -10000.0;  // reward units on collision
  double progress = 0.0;        // reward units per m/s of commanded speed on a wall-following step
  double front_penalty = 0.0;   // reward units per m/s of commanded speed, front Good or Close
  int streak_cap = 0;           // steps; the streak term pays for at most this many (0: no cap)
};

// Wall following: the right sector is Good and the front is not Close.
constexpr bool IsWallFollowing(const Observation& o) {
  return o.right_bin == DistanceBin::kGood && o.front_bin != DistanceBin::kClose;
}

// The streak after a step: one more if the step is wall following (it counts itself), else 0.
constexpr int NextStreak(const Observation& o, int streak) {
  return IsWallFollowing(o) ? streak + 1 : 0;
}

// The reward of a step that ended in `o` with the updated `streak`, commanded at `speed` m/s.
// The progress term (off in the report's reward) pays for speed along the wall, so that a table
// that follows walls at 0.8 m/s earns more than one that weaves along them at 0.2 m/s. The front
// penalty (off in the report's reward) charges for driving on with a wall within far_above
// ahead, per step in proportion to the speed: per metre driven towards it, however slowly. The
// streak cap bounds what keeping a streak alone is worth against it.
constexpr double Reward(const RewardConfig& c, const Observation& o, int streak, bool collided,
                        double speed = 0.0) {
  const double progress = c.progress != 0.0 && IsWallFollowing(o) ? c.progress * speed : 0.0;
  const double front =
      c.front_penalty != 0.0 && o.front_bin != DistanceBin::kFar ? c.front_penalty * speed : 0.0;
  const int paid_streak = c.streak_cap > 0 && streak > c.streak_cap ? c.streak_cap : streak;
  double proximity = 0.0;
  if (o.right_bin == DistanceBin::kGood && o.orientation == Orientation::kAligned) {
    proximity = c.good_aligned;
  } else if (o.front_bin == DistanceBin::kClose || o.front_right_bin == DistanceBin::kClose ||
             o.right_bin == DistanceBin::kClose) {
    proximity = c.close;
  }
  return proximity + c.follow_step * paid_streak + (collided ? c.collision : 0.0) + progress -
         front;
}

}  // namespace wallfollow
