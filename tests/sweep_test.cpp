#include <gtest/gtest.h>

#include <wallfollow/error.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/sweep.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

struct LargeMaze {
  Map map = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  WallIndex index{map};
};

TEST(Sweep, BatchOfOneIsExactlySerialAlgorithmOne) {
  LargeMaze m;
  TrainConfig c;
  c.seed = 5;
  c.max_episodes = 120;
  Env env(m.index, EnvConfig{});
  const TrainResult serial = Train(env, c);
  const TrainResult batched = TrainBatched(WorldList{{&m.index}, {}}, EnvConfig{}, c, 1, 1);
  EXPECT_EQ(serial.q.values, batched.q.values);
  ASSERT_EQ(serial.episodes.size(), batched.episodes.size());
  for (size_t k = 0; k < serial.episodes.size(); ++k) {
    EXPECT_EQ(serial.episodes[k].episode_return, batched.episodes[k].episode_return);
  }
  EXPECT_EQ(serial.converged_episode, batched.converged_episode);
}

TEST(Sweep, BatchResultDoesNotDependOnThreads) {
  LargeMaze m;
  TrainConfig c;
  c.seed = 2;
  const TrainResult one = TrainBatched(WorldList{{&m.index}, {}}, EnvConfig{}, c, 4, 1);
  const TrainResult two = TrainBatched(WorldList{{&m.index}, {}}, EnvConfig{}, c, 4, 2);
  const TrainResult four = TrainBatched(WorldList{{&m.index}, {}}, EnvConfig{}, c, 4, 4);
  EXPECT_EQ(one.q.values, two.q.values);
  EXPECT_EQ(one.q.values, four.q.values);
  EXPECT_EQ(one.episodes.size(), two.episodes.size());
  EXPECT_EQ(one.converged_episode, four.converged_episode);
  // A larger batch is a different (stale-table) algorithm: it learns, but not identically.
  const TrainResult serial = TrainBatched(WorldList{{&m.index}, {}}, EnvConfig{}, c, 1, 1);
  EXPECT_NE(one.q.values, serial.q.values);
}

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

TEST(Sweep, PercentileInterpolatesLikeNumpy) {
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4}, 50), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 0), 1);
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4}, 100), 4);
  EXPECT_NEAR(Percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 90), 9.1, 1e-12);
}

TEST(Sweep, CurveCarriesFinishedRunsForward) {
  RunRecord a, b;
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

TEST(Sweep, RunFolderRoundTripsItsRecord) {
  LargeMaze m;
  testing::TempDir dir;
  Config config;
  config.train.max_episodes = 15;
  Env env(m.index, config.env);
  const TrainResult r = Train(env, config.train);
  RunSpec spec;
  spec.run = 7;
  spec.combo = 1;
  spec.settings = {{"train.alpha", "0.2"}};
  TaskResult t;
  t.name = "straight";
  t.success = true;
  WriteRunFolder(dir / "run-007", config, m.map, r, 0.5, {t}, &spec);
  const RunRecord back = ReadRunRecord(dir / "run-007");
  EXPECT_EQ(back.run, 7);
  EXPECT_EQ(back.combo, 1);
  EXPECT_EQ(back.settings, spec.settings);
  EXPECT_EQ(back.episodes, 15);
  ASSERT_EQ(back.returns.size(), 15u);
  EXPECT_EQ(back.returns[3], r.episodes[3].episode_return);
  ASSERT_EQ(back.eval.size(), 1u);
  EXPECT_TRUE(back.eval[0].second);
  EXPECT_THROW(ReadRunRecord(dir / "nothing"), InputError);
}

}  // namespace
}  // namespace wallfollow
