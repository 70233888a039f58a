#include <gtest/gtest.h>

#include <wallfollow/reward.hpp>

namespace wallfollow {
namespace {

Observation Obs(DistanceBin front, DistanceBin front_right, DistanceBin right, Orientation o) {
  Observation obs;
  obs.front_bin = front;
  obs.front_right_bin = front_right;
  obs.right_bin = right;
  obs.orientation = o;
  return obs;
}

constexpr auto kC = DistanceBin::kClose;
constexpr auto kG = DistanceBin::kGood;
constexpr auto kF = DistanceBin::kFar;

TEST(Reward, GoodAndAlignedEarnsTenPlusStreak) {
  const RewardConfig c;
  const Observation o = Obs(kF, kG, kG, Orientation::kAligned);
  EXPECT_TRUE(IsWallFollowing(o));
  EXPECT_DOUBLE_EQ(Reward(c, o, 1, false), 10 + 10);
  EXPECT_DOUBLE_EQ(Reward(c, o, 7, false), 10 + 70);
}

TEST(Reward, CloseSectorCostsFiveUnlessGoodAndAligned) {
  const RewardConfig c;
  EXPECT_DOUBLE_EQ(Reward(c, Obs(kC, kF, kF, Orientation::kAligned), 0, false), -5);
  EXPECT_DOUBLE_EQ(Reward(c, Obs(kF, kC, kF, Orientation::kLeftBiased), 0, false), -5);
  // Good-and-aligned takes precedence over a Close front.
  EXPECT_DOUBLE_EQ(Reward(c, Obs(kC, kF, kG, Orientation::kAligned), 0, false), 10);
  EXPECT_DOUBLE_EQ(Reward(c, Obs(kF, kF, kF, Orientation::kAligned), 0, false), 0);
}

TEST(Reward, StreakCountsItselfAndResets) {
  const Observation follow = Obs(kF, kF, kG, Orientation::kRightBiased);
  const Observation blocked = Obs(kC, kF, kG, Orientation::kAligned);
  const Observation lost = Obs(kF, kF, kF, Orientation::kAligned);
  EXPECT_EQ(NextStreak(follow, 0), 1);
  EXPECT_EQ(NextStreak(follow, 4), 5);
  EXPECT_EQ(NextStreak(blocked, 4), 0);
  EXPECT_EQ(NextStreak(lost, 4), 0);
}

TEST(Reward, CollisionAddsTheBigPenalty) {
  const RewardConfig c;
  EXPECT_DOUBLE_EQ(Reward(c, Obs(kC, kC, kC, Orientation::kAligned), 0, true), -5 - 10000);
}

TEST(Reward, ProgressPaysForSpeedOnlyWhileFollowing) {
  RewardConfig c;
  const Observation follow = Obs(kF, kG, kG, Orientation::kAligned);
  const Observation lost = Obs(kF, kF, kF, Orientation::kAligned);
  // Off by default: the speed changes nothing (the report's reward).
  EXPECT_EQ(Reward(c, follow, 3, false, 0.8), Reward(c, follow, 3, false, 0.2));
  c.progress = 25;
  EXPECT_DOUBLE_EQ(Reward(c, follow, 3, false, 0.8), 10 + 30 + 20);
  EXPECT_DOUBLE_EQ(Reward(c, follow, 3, false, 0.2), 10 + 30 + 5);
  EXPECT_DOUBLE_EQ(Reward(c, lost, 0, false, 0.8), 0);
}

TEST(Reward, FrontPenaltyChargesSpeedTowardsAWallAhead) {
  RewardConfig c;
  const Observation open = Obs(kF, kG, kG, Orientation::kAligned);
  const Observation ahead = Obs(kG, kF, kG, Orientation::kAligned);
  const Observation close = Obs(kC, kF, kF, Orientation::kAligned);
  // Off by default: a wall ahead costs nothing (the report's reward).
  EXPECT_EQ(Reward(c, ahead, 3, false, 0.8), Reward(c, ahead, 3, false, 0.2));
  c.front_penalty = 50;
  EXPECT_DOUBLE_EQ(Reward(c, ahead, 3, false, 0.8), 10 + 30 - 40);
  EXPECT_DOUBLE_EQ(Reward(c, ahead, 3, false, 0.2), 10 + 30 - 10);
  EXPECT_DOUBLE_EQ(Reward(c, close, 0, false, 0.2), -5 - 10);
  EXPECT_DOUBLE_EQ(Reward(c, open, 3, false, 0.8), 10 + 30);
}

TEST(Reward, StreakCapBoundsTheStreakTerm) {
  RewardConfig c;
  const Observation follow = Obs(kF, kG, kG, Orientation::kAligned);
  EXPECT_DOUBLE_EQ(Reward(c, follow, 500, false), 10 + 5000);
  c.streak_cap = 20;
  EXPECT_DOUBLE_EQ(Reward(c, follow, 500, false), 10 + 200);
  EXPECT_DOUBLE_EQ(Reward(c, follow, 20, false), 10 + 200);
  EXPECT_DOUBLE_EQ(Reward(c, follow, 7, false), 10 + 70);
}

}  // namespace
}  // namespace wallfollow
