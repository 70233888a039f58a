#include <gtest/gtest.h>

#include <wallfollow/error.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/sweep.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

TEST(Sweep, GridExpandsInOrderAndValidates) {
  const Config base;
  const auto combos = ExpandGrid({"train.alpha=0.1,0.2", "env.spawn=origin,random,starts"}, base);
  ASSERT_EQ(combos.size(), 6u);
  EXPECT_EQ(combos[0][0].second, "0.1");
  EXPECT_EQ(combos[0][1].second, "origin");
  EXPECT_EQ(combos[1][1].second, "random");
  EXPECT_EQ(combos[3][0].second, "0.2");
  EXPECT_THROW(ExpandGrid({"train.alpha=0.1,2"}, base), InputError);
  EXPECT_THROW(ExpandGrid({"train.nope=1"}, base), InputError);
  EXPECT_THROW(ExpandGrid({"train.alpha"}, base), InputError);
  const auto specs = PlanSweep(base, {"train.gamma=0.8,0.9"}, 3);
  ASSERT_EQ(specs.size(), 6u);
  EXPECT_EQ(specs[4].combo, 1);
  EXPECT_EQ(specs[4].config.train.seed, base.train.seed + 1);
  EXPECT_DOUBLE_EQ(specs[4].config.train.learner.gamma, 0.9);
}

TEST(Sweep, AGriddedSeedIsTheSeedTheRunsTrainWith) {
  const auto specs = PlanSweep(Config{}, {"train.seed=1,100"}, 2);
  ASSERT_EQ(specs.size(), 4u);
  EXPECT_EQ(specs[0].config.train.seed, 1u);
  EXPECT_EQ(specs[1].config.train.seed, 2u);
  EXPECT_EQ(specs[2].settings[0].second, "100");
  EXPECT_EQ(specs[2].config.train.seed, 100u);
  EXPECT_EQ(specs[3].config.train.seed, 101u);
}

TEST(Sweep, AKeyOrValueTwiceAndOversizedSweepsAreRefusedUpFront) {
  const Config base;
  EXPECT_THROW(ExpandGrid({"train.alpha=0.1,0.2", "train.alpha=0.3"}, base), InputError);
  EXPECT_THROW(ExpandGrid({"train.alpha=0.1,0.1"}, base), InputError);
  // A trailing comma is a value left out, not a grid of one value fewer.
  for (const char* left_out : {"train.alpha=0.1,", "train.alpha=,0.1", "train.alpha=0.1,,0.2"}) {
    EXPECT_THROW(ExpandGrid({left_out}, base), InputError) << left_out;
  }
  // 1000 x 1000 x 2 combinations are refused before they are expanded.
  std::string thousand;
  for (int k = 0; k < 1000; ++k) thousand += (k ? "," : "") + std::to_string(k + 1);
  EXPECT_THROW(ExpandGrid({"train.max_steps=" + thousand, "train.max_episodes=" + thousand,
                           "train.alpha=0.1,0.2"},
                          base),
               InputError);
  EXPECT_THROW(PlanSweep(base, {"train.alpha=0.1,0.2"}, 600000), InputError);
}

TEST(Sweep, RunSeedsThatWouldWrapAroundAreRefusedUpFront) {
  Config base;
  base.train.seed = 18446744073709551615u;
  EXPECT_EQ(PlanSweep(base, {}, 1).size(), 1u);
  EXPECT_THROW(PlanSweep(base, {}, 2), InputError);
  base.train.seed = 1;
  EXPECT_THROW(PlanSweep(base, {"train.seed=18446744073709551614,5"}, 3), InputError);
}

}  // namespace
}  // namespace wallfollow
