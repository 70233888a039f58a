#pragma once

#include <array>
#include <numbers>
#include <string>

namespace wallfollow {

// The discrete state and action spaces. Their index orders are a file format (Q-tables are
// exchanged in them) and never change silently.

// Distance bins of a sector minimum.
enum class DistanceBin : int { kClose = 0, kGood = 1, kFar = 2 };
// Relative orientation of the wall on the right (see Perception for the sign convention).
enum class Orientation : int { kLeftBiased = 0, kAligned = 1, kRightBiased = 2 };

constexpr int kNumStates = 81;
constexpr int kNumActions = 9;

// State index ((front * 3 + front_right) * 3 + right) * 3 + orientation, in 0..80.
constexpr int StateIndex(DistanceBin front, DistanceBin front_right, DistanceBin right,
                         Orientation orientation) {
  return ((static_cast<int>(front) * 3 + static_cast<int>(front_right)) * 3 +
          static_cast<int>(right)) *
             3 +
         static_cast<int>(orientation);
}

// The bins of a state index, the inverse of StateIndex.
struct StateBins {
  DistanceBin front, front_right, right;
  Orientation orientation;
};
constexpr StateBins BinsOf(int state) {
  return {static_cast<DistanceBin>(state / 27), static_cast<DistanceBin>(state / 9 % 3),
          static_cast<DistanceBin>(state / 3 % 3), static_cast<Orientation>(state % 3)};
}

// The nine (v, w) commands. Action index 3 * iv + iw.
struct ActionSet {
  std::array<double, 3> linear = {0.2, 0.5, 0.8};                                      // m/s
  std::array<double, 3> angular = {-std::numbers::pi / 4, 0.0, std::numbers::pi / 4};  // rad/s

  double v(int action) const { return linear[action / 3]; }
  double w(int action) const { return angular[action % 3]; }
};

// The name of a state, front/front_right/right/orientation: "Close/Good/Far/aligned".
std::string StateName(int state);
// "v0.2_w-0.785" style name of an action.
std::string ActionName(const ActionSet& actions, int action);

}  // namespace wallfollow
