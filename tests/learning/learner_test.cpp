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

TEST(Learner, SarsaBootstrapsFromTheNextActionTaken) {
  Learner l;
  l.q.at(20, 2) = 3.0;
  l.q.at(20, 7) = 6.0;
  const LearnerConfig c{0.5, 0.9, LearningRule::kSarsa};
  Update(l, c, {.s = 10, .a = 1, .r = 1.0, .s_next = 20, .a_next = 2});
  EXPECT_DOUBLE_EQ(l.q.at(10, 1), 0.5 * (1.0 + 0.9 * 3.0));
  EXPECT_EQ(l.visits[10], 1);
}

TEST(Learner, ExpectedSarsaAveragesUnderEpsilonGreedy) {
  Learner l;
  for (int a = 0; a < kNumActions; ++a) l.q.at(20, a) = a;  // max 8, mean 4
  const LearnerConfig c{1.0, 1.0, LearningRule::kExpectedSarsa};
  Update(l, c, {.s = 10, .a = 0, .r = 0.0, .s_next = 20, .epsilon = 0.5});
  EXPECT_DOUBLE_EQ(l.q.at(10, 0), 0.5 * 8.0 + 0.5 * 4.0);
}

TEST(Learner, DoubleQUpdatesOneTableWithTheOthersValue) {
  Learner l;
  l.q.at(20, 3) = 10.0;  // table A prefers action 3 ...
  l.q2.at(20, 3) = 2.0;  // ... which table B values at 2
  l.q2.at(20, 5) = 50.0;
  const LearnerConfig c{1.0, 1.0, LearningRule::kDoubleQ};
  Update(l, c, {.s = 10, .a = 0, .r = 0.0, .s_next = 20, .flip = false});
  EXPECT_DOUBLE_EQ(l.q.at(10, 0), 2.0);
  EXPECT_DOUBLE_EQ(l.q2.at(10, 0), 0.0);
  EXPECT_EQ(GreedyAction(l, LearningRule::kDoubleQ, 20), 5);  // acts on A + B
  EXPECT_DOUBLE_EQ(l.Table(LearningRule::kDoubleQ).at(20, 5), 25.0);
}

TEST(Learner, QLambdaCarriesTheTdErrorBackAlongTheTrace) {
  Learner l;
  LearnerConfig c{0.5, 0.9};
  c.lambda = 0.8;
  // Every entry is 0, so a_next = 3 is greedy (a tie) and the trace goes on.
  Update(l, c, {.s = 1, .a = 2, .r = 0.0, .s_next = 2, .a_next = 3});
  EXPECT_DOUBLE_EQ(l.q.at(1, 2), 0.0);
  EXPECT_EQ(l.traces.count, 1);
  Update(l, c, {.s = 2, .a = 3, .r = 10.0, .s_next = 5, .terminal = true});
  EXPECT_DOUBLE_EQ(l.q.at(2, 3), 0.5 * 10.0);
  EXPECT_DOUBLE_EQ(l.q.at(1, 2), 0.5 * 10.0 * 0.9 * 0.8);  // one step back: gamma * lambda
  EXPECT_EQ(l.traces.count, 0);                            // a terminal step ends the trace
}

TEST(Learner, QLambdaCutsTheTraceAfterAnExploratoryAction) {
  Learner l;
  l.q.at(2, 0) = 1.0;  // the greedy action of state 2 is 0 ...
  LearnerConfig c{0.5, 0.9};
  c.lambda = 0.8;
  Update(l, c, {.s = 1, .a = 2, .r = 0.0, .s_next = 2, .a_next = 3});  // ... but 3 is taken
  EXPECT_DOUBLE_EQ(l.q.at(1, 2), 0.5 * 0.9 * 1.0);
  EXPECT_EQ(l.traces.count, 0);
  Update(l, c, {.s = 2, .a = 3, .r = 10.0, .s_next = 5, .terminal = true});
  EXPECT_DOUBLE_EQ(l.q.at(1, 2), 0.5 * 0.9 * 1.0);  // not reached by the later error
}

TEST(Learner, SarsaLambdaFollowsTheActionsTaken) {
  Learner l;
  l.q.at(2, 0) = 1.0;
  LearnerConfig c{0.5, 0.9, LearningRule::kSarsa};
  c.lambda = 0.8;
  Update(l, c, {.s = 1, .a = 2, .r = 0.0, .s_next = 2, .a_next = 3});
  EXPECT_DOUBLE_EQ(l.q.at(1, 2), 0.0);  // bootstraps from Q(2, 3) = 0, and keeps the trace
  Update(l, c, {.s = 2, .a = 3, .r = 10.0, .s_next = 5, .terminal = true});
  EXPECT_DOUBLE_EQ(l.q.at(1, 2), 0.5 * 10.0 * 0.9 * 0.8);
}

TEST(Learner, TracesAreReplacedAndClearTheStatesOtherActions) {
  Learner l;
  LearnerConfig c{0.5, 0.9, LearningRule::kSarsa};
  c.lambda = 0.8;
  Update(l, c, {.s = 1, .a = 4, .r = 0.0, .s_next = 1, .a_next = 0});
  Update(l, c, {.s = 1, .a = 0, .r = 0.0, .s_next = 1, .a_next = 0});
  Update(l, c, {.s = 1, .a = 0, .r = 10.0, .s_next = 5, .terminal = true});
  // (1, 0) has weight 1, not 1 + 0.72; (1, 4) was cleared when (1, 0) was taken.
  EXPECT_DOUBLE_EQ(l.q.at(1, 0), 0.5 * 10.0);
  EXPECT_DOUBLE_EQ(l.q.at(1, 4), 0.0);
}

TEST(Learner, TracesDropEntriesBelowTheCutoff) {
  Learner l;
  LearnerConfig c{0.5, 0.9};
  c.lambda = 0.9;
  // After k more steps an entry weighs 0.81^k: 0.81^43 = 1.2e-4 is kept, 0.81^44 = 9.4e-5 is not.
  for (int k = 0; k < 80; ++k) {
    Update(l, c, {.s = k % 80, .a = 1, .r = 0.0, .s_next = (k + 1) % 80, .a_next = 0});
  }
  EXPECT_EQ(l.traces.count, 43);
  l.traces.Clear();
  EXPECT_EQ(l.traces.count, 0);
  for (double w : l.traces.weight) EXPECT_EQ(w, 0.0);
}

TEST(Learner, AlphaStartAveragesAnEntrysFirstTargets) {
  Learner l;
  LearnerConfig c{0.2, 0.9};
  c.alpha_start = 1.0;
  Update(l, c, {.s = 3, .a = 1, .r = 100.0, .s_next = 4, .terminal = true});
  EXPECT_DOUBLE_EQ(l.q.at(3, 1), 100.0);  // the first update takes its target whole
  Update(l, c, {.s = 3, .a = 1, .r = 50.0, .s_next = 4, .terminal = true});
  EXPECT_DOUBLE_EQ(l.q.at(3, 1), 75.0);  // the mean of two
  for (int k = 0; k < 10; ++k) Update(l, c, {.s = 3, .a = 1, .r = 0.0, .terminal = true});
  EXPECT_EQ(l.tries[3 * kNumActions + 1], 12);
  // From the fifth update on the step size is alpha: 1 / n would be below 0.2.
  const double before = l.q.at(3, 1);
  Update(l, c, {.s = 3, .a = 1, .r = 0.0, .terminal = true});
  EXPECT_DOUBLE_EQ(l.q.at(3, 1), before * 0.8);
}

TEST(Learner, UntriedActionIsTheLeastTriedUntilEachHasMinTries) {
  Learner l;
  EXPECT_EQ(UntriedAction(l, 7, 2), 0);
  for (int a = 0; a < kNumActions; ++a) l.tries[7 * kNumActions + a] = 2;
  EXPECT_EQ(UntriedAction(l, 7, 2), -1);
  l.tries[7 * kNumActions + 5] = 1;
  l.tries[7 * kNumActions + 6] = 0;
  EXPECT_EQ(UntriedAction(l, 7, 2), 6);
  EXPECT_EQ(UntriedAction(l, 7, 0), -1);
}

TEST(Learner, EpsilonHasAFloor) {
  TrainConfig c;
  c.epsilon_min = 0.05;
  EXPECT_DOUBLE_EQ(EpsilonAt(c, 0), 0.9);
  EXPECT_DOUBLE_EQ(EpsilonAt(c, 5000), 0.05);
}

TEST(Learner, NearestFallbackCopiesTheClosestVisitedRow) {
  QTable q;
  std::array<std::int64_t, kNumStates> visits{};
  const int good =
      StateIndex(DistanceBin::kFar, DistanceBin::kFar, DistanceBin::kGood, Orientation::kAligned);
  const int far =
      StateIndex(DistanceBin::kFar, DistanceBin::kFar, DistanceBin::kFar, Orientation::kAligned);
  const int close = StateIndex(DistanceBin::kClose, DistanceBin::kClose, DistanceBin::kClose,
                               Orientation::kLeftBiased);
  visits[good] = 1;
  visits[close] = 1;
  q.at(good, 4) = 7.0;
  q.at(close, 2) = 9.0;
  QTable none = q;
  EXPECT_EQ(ApplyFallback(none, visits, UnvisitedFallback::kNone).size(), 79u);
  EXPECT_EQ(none.values, q.values);
  const auto filled = ApplyFallback(q, visits, UnvisitedFallback::kNearest);
  EXPECT_EQ(filled.size(), 79u);
  EXPECT_EQ(q.Greedy(far), 4);  // one bin step from `good`, six from `close`
  EXPECT_EQ(q.Greedy(StateIndex(DistanceBin::kClose, DistanceBin::kClose, DistanceBin::kGood,
                                Orientation::kLeftBiased)),
            2);
}

}  // namespace
}  // namespace wallfollow
