#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string_view>
#include <wallfollow/config.hpp>
#include <wallfollow/controller.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/trainer.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

std::uint64_t Fnv1a(const void* data, size_t n, std::uint64_t h = 0xcbf29ce484222325ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

std::uint64_t HashOf(const TrainResult& r) {
  std::uint64_t h = Fnv1a(r.q.values.data(), sizeof(double) * r.q.values.size());
  for (const auto& e : r.episodes) {
    h = Fnv1a(&e.episode_return, sizeof e.episode_return, h);
    h = Fnv1a(&e.steps, sizeof e.steps, h);
  }
  return h;
}

struct LargeMaze {
  Map map = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  WallIndex index{map};
};

TrainResult ShortRun(const LargeMaze& m, std::uint64_t seed, int episodes) {
  Env env(m.index, EnvConfig{});
  TrainConfig c;
  c.seed = seed;
  c.max_episodes = episodes;
  return Train(env, c);
}

TEST(Trainer, SameSeedGivesIdenticalRuns) {
  LargeMaze m;
  const TrainResult a = ShortRun(m, 3, 60);
  const TrainResult b = ShortRun(m, 3, 60);
  EXPECT_EQ(a.q.values, b.q.values);
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  EXPECT_EQ(HashOf(a), HashOf(b));
  EXPECT_NE(HashOf(a), HashOf(ShortRun(m, 4, 60)));
}

TEST(Trainer, GoldenHashOfAShortRun) {
  // Pins the whole pipeline (map, physics, LiDAR, perception, reward, RNG, learning rule). If a
  // change is meant to alter behaviour, update the constant and say so in the commit.
  LargeMaze m;
  const TrainResult r = ShortRun(m, 7, 40);
  EXPECT_EQ(r.episodes.size(), 40u);
  EXPECT_EQ(HashOf(r), 0x46662dcf50fa421aull) << std::hex << HashOf(r);
}

TEST(Trainer, ReportPresetReproducesTheGoldenHash) {
  LargeMaze m;
  Config c;
  ApplyPreset(c, "default");
  ApplyPreset(c, "report");
  c.train.seed = 7;
  c.train.max_episodes = 40;
  Env env(m.index, c.env);
  EXPECT_EQ(HashOf(Train(env, c.train)), 0x46662dcf50fa421aull);
}

TEST(Trainer, TruncationEndsEpisodesWithoutWallFollowing) {
  LargeMaze m;
  TrainConfig c;
  c.max_episodes = 30;
  c.truncate_after = 40;
  c.epsilon0 = 0.0;  // action 0 circles in open space: no wall-following reward
  Env env(m.index, EnvConfig{});
  const TrainResult r = Train(env, c);
  int truncated = 0;
  for (const auto& e : r.episodes) {
    if (e.outcome != Outcome::kTruncated) continue;
    ++truncated;
    EXPECT_GE(e.steps, 40);
  }
  EXPECT_GT(truncated, 0);
}

TEST(Trainer, StopsAtMaxEpisodesWithoutConvergence) {
  LargeMaze m;
  const TrainResult r = ShortRun(m, 1, 10);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.episodes.size(), 10u);
  std::int64_t steps = 0;
  for (const auto& e : r.episodes) steps += e.steps;
  EXPECT_EQ(steps, r.total_steps);
}

TEST(Trainer, EpisodesEndOnThresholdOrCollision) {
  LargeMaze m;
  Env env(m.index, EnvConfig{});
  TrainConfig c;
  c.return_threshold = 500;
  c.max_episodes = 50;
  const TrainResult r = Train(env, c);
  for (const auto& e : r.episodes) {
    if (e.outcome == Outcome::kThreshold) {
      EXPECT_GT(e.episode_return, 500);
    }
    if (e.outcome == Outcome::kCollision) {
      EXPECT_LT(e.episode_return, -9000);
    }
    EXPECT_NE(e.outcome, Outcome::kMaxSteps);
  }
}

TEST(Trainer, MaxStepsTruncatesAnEpisode) {
  LargeMaze m;
  Env env(m.index, EnvConfig{});
  TrainConfig c;
  c.max_steps = 3;
  c.max_episodes = 5;
  c.epsilon0 = 0;  // greedy on a zero table: action 0, a slow right turn
  const TrainResult r = Train(env, c);
  ASSERT_EQ(r.episodes.size(), 5u);
  // The slow turn neither collides nor follows a wall within three steps: the cap ends each one.
  for (const auto& e : r.episodes) {
    EXPECT_EQ(e.steps, 3);
    EXPECT_EQ(e.outcome, Outcome::kMaxSteps);
  }
}

TEST(Trainer, StopFlagInterrupts) {
  LargeMaze m;
  Env env(m.index, EnvConfig{});
  std::atomic<bool> stop{true};
  TrainOptions options;
  options.stop = &stop;
  const TrainResult r = Train(env, TrainConfig{}, options);
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(r.episodes.empty());
}

TEST(Trainer, BatchOfOneIsExactlySerialAlgorithmOne) {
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

TEST(Trainer, BatchResultDoesNotDependOnThreads) {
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

// The options of docs/learning-study.md's third round, all on.
TrainConfig WithTracesAndExploration(std::uint64_t seed) {
  TrainConfig c;
  c.seed = seed;
  c.max_episodes = 80;
  c.truncate_after = 150;
  c.learner.lambda = 0.9;
  c.learner.alpha_start = 1.0;
  c.explore_starts = 0.5;
  c.min_tries = 2;
  c.guide = 0.5;
  c.guide_decay = 0.98;
  return c;
}

TEST(Trainer, TracesAndExplorationKeepABatchOfOneSerialAndThreadsIrrelevant) {
  LargeMaze m;
  const WorldList worlds{{&m.index}, {}};
  for (const LearningRule rule : {LearningRule::kQLearning, LearningRule::kSarsa}) {
    TrainConfig c = WithTracesAndExploration(6);
    c.learner.rule = rule;
    Env env(m.index, EnvConfig{});
    const TrainResult serial = Train(env, c);
    const TrainResult batched = TrainBatched(worlds, EnvConfig{}, c, 1, 1);
    EXPECT_EQ(serial.q.values, batched.q.values);
    EXPECT_EQ(HashOf(serial), HashOf(batched));
    const TrainResult one = TrainBatched(worlds, EnvConfig{}, c, 4, 1);
    const TrainResult two = TrainBatched(worlds, EnvConfig{}, c, 4, 2);
    EXPECT_EQ(HashOf(one), HashOf(two));
    // Each option changes what is learned.
    TrainConfig plain = c;
    plain.learner.lambda = 0;
    EXPECT_NE(HashOf(Train(env, plain)), HashOf(serial));
    plain = c;
    plain.explore_starts = 0;
    EXPECT_NE(HashOf(Train(env, plain)), HashOf(serial));
    plain = c;
    plain.guide = 0;
    EXPECT_NE(HashOf(Train(env, plain)), HashOf(serial));
    plain.guide_per = GuideUnit::kEpisode;  // a guide of 0 draws nothing, per step or episode
    plain.guide_decay = 0.5;
    TrainConfig off = c;
    off.guide = 0;
    EXPECT_EQ(HashOf(Train(env, plain)), HashOf(Train(env, off)));
  }
}

TEST(Trainer, AGuideOfOneTakesTheDemonstratorsActionAtEveryStep) {
  LargeMaze m;
  EnvConfig env_config;
  env_config.spawn = SpawnMode::kStarts;
  Env env(m.index, env_config);
  EnvSet envs(env);
  const PdConfig pd = PdConfigFor(env_config.perception, env_config.actions);
  // The PD demonstrator per step and per episode, then the rule.
  for (int k = 0; k < 3; ++k) {
    TrainConfig c;
    c.max_steps = 300;
    c.return_threshold = 1e12;
    c.min_tries = 5;  // the guide comes first, even where an action is still untried
    c.guide = 1.0;
    c.guide_per = k == 1 ? GuideUnit::kEpisode : GuideUnit::kStep;
    c.guide_by = k == 2 ? GuideBy::kRule : GuideBy::kPd;
    Learner l;
    std::vector<Transition> log;
    Rng rng(DeriveSeed(5, 0));
    const EpisodeRecord rec = RunEpisode(envs, l, c, 0, rng, nullptr, &log);
    ASSERT_GT(log.size(), 100u);
    // The same steps replayed from the start: each action is the demonstrator's.
    const Observation* o = &env.ResetTo(rec.start);
    int turns = 0;
    for (const Transition& t : log) {
      const int expected = k == 2 ? RuleAction(o->state()) : PdAction(pd, env_config.actions, *o);
      ASSERT_EQ(t.action, expected) << k;
      turns += t.action % 3 != 1 ? 1 : 0;
      o = env.Step(t.action).observation;
    }
    EXPECT_GT(turns, 0);
  }
}

TEST(Trainer, RuleActionIsTheRuleTableOfTheStudy) {
  // The actions scripts/rule_table.py writes for states 0..80.
  constexpr std::string_view kRule =
      "222222222222222222222222222222222222122552552122552552222222222455345344455375333";
  for (int s = 0; s < kNumStates; ++s) EXPECT_EQ(RuleAction(s), kRule[s] - '0') << StateName(s);
}

TEST(Trainer, NearestActionSnapsEachAxis) {
  const ActionSet a;
  EXPECT_EQ(NearestAction(a, {0.2, 0.0}), 1);
  EXPECT_EQ(NearestAction(a, {0.36, 0.5}), 5);   // 0.5 m/s, left
  EXPECT_EQ(NearestAction(a, {0.9, -0.7}), 6);   // 0.8 m/s, right
  EXPECT_EQ(NearestAction(a, {0.34, -0.3}), 1);  // 0.2 m/s, straight
}

TEST(Trainer, ExploringStartsBeginWhereTheLearnerHasBeenLeast) {
  LargeMaze m;
  EnvConfig env_config;  // random spawns at least 0.6 m from walls: never a wall close ahead
  Env env(m.index, env_config);
  EnvSet envs(env);
  TrainConfig c;
  c.max_steps = 1;
  Learner l;
  // The learner has never been where a wall is close ahead, and often everywhere else.
  for (int s = 0; s < kNumStates; ++s) l.visits[s] = s < 27 ? 0 : 1000;
  int close_ahead = 0, plain_close_ahead = 0;
  for (int k = 0; k < 40; ++k) {
    for (const double share : {0.0, 1.0}) {
      c.explore_starts = share;
      Rng rng(DeriveSeed(9, k));
      Learner copy = l;
      const Pose start = RunEpisode(envs, copy, c, k, rng, nullptr).start;
      const Observation& o = env.ResetTo(start);
      const bool close = o.front_bin == DistanceBin::kClose;
      (share > 0 ? close_ahead : plain_close_ahead) += close ? 1 : 0;
      // Never in collision: at least 0.05 m beyond the collision distance (0.3 m).
      float nearest = 1e9F;
      for (float r : env.scan()) nearest = std::min(nearest, r);
      EXPECT_GE(nearest, 0.35F);
    }
  }
  EXPECT_EQ(plain_close_ahead, 0);
  EXPECT_GE(close_ahead, 30);
}

TEST(Trainer, MinTriesTakesEveryActionOfAFrequentStateThatOften) {
  LargeMaze m;
  Env env(m.index, EnvConfig{});
  EnvSet envs(env);
  TrainConfig c;
  c.truncate_after = 150;
  c.min_tries = 3;
  Learner l;
  for (int k = 0; k < 60; ++k) {
    Rng rng(DeriveSeed(4, k));
    RunEpisode(envs, l, c, k, rng, nullptr);
  }
  int frequent = 0;
  for (int s = 0; s < kNumStates; ++s) {
    if (l.visits[s] < 3 * kNumActions) continue;
    ++frequent;
    for (int a = 0; a < kNumActions; ++a) EXPECT_GE(l.tries[s * kNumActions + a], 3) << s;
  }
  EXPECT_GT(frequent, 10);
}

TEST(Trainer, ABatchRunsAboutTheStepBudgetNotBatchTimesMaxSteps) {
  LargeMaze m;
  TrainConfig c;
  c.seed = 4;
  c.epsilon0 = 0;  // greedy on a zero table: long episodes that rarely collide
  c.max_steps = 100000;
  c.max_total_steps = 5000;
  const WorldList worlds{{&m.index}, {}};
  const TrainResult one = TrainBatched(worlds, EnvConfig{}, c, 64, 1, {});
  const TrainResult four = TrainBatched(worlds, EnvConfig{}, c, 64, 4, {});
  // The same episodes are applied whatever the threads did.
  EXPECT_EQ(one.q.values, four.q.values);
  EXPECT_EQ(one.total_steps, four.total_steps);
  EXPECT_EQ(one.stop_reason, "max_total_steps");
  // Once the first episodes reach the budget, the later ones stop: far fewer than the 64 x
  // 100,000 steps the batch could hold.
  EXPECT_LE(one.simulated_steps, one.total_steps + 1024);
  EXPECT_LT(four.simulated_steps, 16 * c.max_steps);
}

}  // namespace
}  // namespace wallfollow
