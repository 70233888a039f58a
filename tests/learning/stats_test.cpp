#include <gtest/gtest.h>

#include <wallfollow/stats.hpp>

namespace wallfollow {
namespace {

TEST(Stats, PercentileInterpolatesLikeNumpy) {
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4}, 50), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 0), 1);
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4}, 100), 4);
  EXPECT_NEAR(Percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 90), 9.1, 1e-12);
}

TEST(Stats, CurveCarriesFinishedRunsForward) {
  ReturnSeries a, b;
  a.returns = {-10000, 60000};
  a.converged = true;
  a.converged_episode = 1;
  b.returns = {-10000, -10000, 0, 100};
  const auto curve = LearningCurve({&a, &b});
  ASSERT_EQ(curve.size(), 4u);
  EXPECT_DOUBLE_EQ(curve[0].mean, -10000);
  EXPECT_EQ(curve[0].runs_active, 2);
  EXPECT_DOUBLE_EQ(curve[0].ci95_lo, -10000);
  EXPECT_DOUBLE_EQ(curve[3].mean, (60000 + 100) / 2.0);
  EXPECT_EQ(curve[3].runs_active, 1);
  EXPECT_DOUBLE_EQ(curve[0].converged_fraction, 0.0);
  EXPECT_DOUBLE_EQ(curve[1].converged_fraction, 0.5);
  EXPECT_LT(curve[3].ci95_lo, curve[3].mean);
  EXPECT_GT(curve[3].ci95_hi, curve[3].mean);
}

}  // namespace
}  // namespace wallfollow
