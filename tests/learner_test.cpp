#include <gtest/gtest.h>

#include <cmath>
#include <wallfollow/learner.hpp>
#include <wallfollow/trainer.hpp>

namespace wallfollow {
namespace {

TEST(Learner, TdUpdateMatchesHandComputation) {
  QTable q;
  q.at(10, 3) = 4.0;
  q.at(20, 0) = 1.0;
  q.at(20, 7) = 6.0;
  const LearnerConfig c{0.2, 0.9};
  TdUpdate(q, c, 10, 3, 5.0, 20, false);
  // 4 + 0.2 * (5 + 0.9 * 6 - 4) = 5.28
  EXPECT_DOUBLE_EQ(q.at(10, 3), 4.0 + 0.2 * (5.0 + 0.9 * 6.0 - 4.0));
}

TEST(Learner, TerminalStepDoesNotBootstrap) {
  QTable q;
  q.at(10, 3) = 4.0;
  q.at(20, 7) = 600.0;
  TdUpdate(q, LearnerConfig{0.2, 0.9}, 10, 3, -10000.0, 20, true);
  EXPECT_DOUBLE_EQ(q.at(10, 3), 4.0 + 0.2 * (-10000.0 - 4.0));
}

TEST(Learner, GreedyBreaksTiesTowardsTheFirstAction) {
  QTable q;
  EXPECT_EQ(q.Greedy(5), 0);
  q.at(5, 4) = 1;
  q.at(5, 6) = 1;
  EXPECT_EQ(q.Greedy(5), 4);
}

TEST(Learner, EpsilonGreedyExploresAtTheRightRate) {
  QTable q;
  q.at(0, 8) = 1.0;
  Rng rng(11);
  int greedy = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) greedy += SelectAction(q, 0, 0.3, rng) == 8 ? 1 : 0;
  // P(greedy) = 0.7 + 0.3 / 9.
  EXPECT_NEAR(static_cast<double>(greedy) / n, 0.7 + 0.3 / 9, 0.005);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(SelectAction(q, 0, 0.0, rng), 8);
}

TEST(Learner, EpsilonDecaysPerEpisode) {
  const TrainConfig c;
  EXPECT_DOUBLE_EQ(EpsilonAt(c, 0), 0.9);
  EXPECT_DOUBLE_EQ(EpsilonAt(c, 1), 0.9 * 0.985);
  EXPECT_NEAR(EpsilonAt(c, 100), 0.9 * std::pow(0.985, 100), 1e-15);
}

TEST(Learner, ConvergesOnlyWhenTheLastFiveExceedTheThreshold) {
  std::vector<EpisodeRecord> e(8);
  for (auto& r : e) r.episode_return = 60000;
  e[2].episode_return = 100;  // outside the window
  EXPECT_TRUE(HasConverged(e, 5, 50000));
  e[3].episode_return = 50000;  // equal is not "exceeds"
  EXPECT_FALSE(HasConverged(e, 5, 50000));
  e[3].episode_return = 60000;
  EXPECT_TRUE(HasConverged(e, 5, 50000));
  e[4].episode_return = 100;
  EXPECT_FALSE(HasConverged(e, 5, 50000));
  e.resize(4);
  EXPECT_FALSE(HasConverged(e, 5, 50000));
}

}  // namespace
}  // namespace wallfollow
