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

}  // namespace
}  // namespace wallfollow
