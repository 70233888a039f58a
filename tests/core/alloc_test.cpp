// Proves the step loop allocates nothing: malloc and friends are interposed (glibc supports
// replacing them) and counted while episodes run. This catches Box2D's b2Alloc too.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <wallfollow/lidar.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/scenes.hpp>
#include <wallfollow/trainer.hpp>

#include "test_util.hpp"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" void* malloc(size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

namespace wallfollow {
namespace {

TEST(Alloc, CounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(1000);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 1);
}

// Every learning rule in turn; traces (q and sarsa), exploring starts, count-based and guided
// exploration in every fourth episode.
void SetOptions(TrainConfig& c, int k) {
  c.learner.rule = static_cast<LearningRule>(k % 4);
  const bool options = k % 8 < 2;
  c.learner.lambda = options ? 0.9 : 0.0;
  c.learner.alpha_start = options ? 1.0 : 0.0;
  c.explore_starts = options ? 0.5 : 0.0;
  c.min_tries = options ? 2 : 0;
  c.guide = options ? 0.5 : 0.0;
}

TEST(Alloc, StepLoopDoesNotAllocate) {
  // Cast whole, by the tree, as one list and through visible sets (a SLAM-like building).
  for (const char* name :
       {"maps/largemaze.yaml", "maps/u_turn.yaml", "slam", "slam-tree", "slam-list"}) {
    const std::string what = name;
    const Map map = what.rfind("slam", 0) == 0
                        ? ParseRosMap("image: b.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n",
                                      "b.yaml", 300, 300, GenerateSlamImage(300, 300, 0.05, 2))
                        : LoadMap(testing::SourcePath(name));
    WallIndexConfig index_config;
    if (what == "slam-tree" || what == "slam-list") index_config.visible_sets_from = 0;
    if (what == "slam-tree") index_config.list_cast_up_to = 0;
    if (what == "slam-list") index_config.list_cast_up_to = 1 << 20;
    const WallIndex index(map, index_config);
    if (what == "slam") {
      EXPECT_TRUE(index.has_visible_sets());
    }
    EnvConfig env_config;
    // The noise, dropout, actuation noise and jitter paths too, with every learning rule.
    env_config.lidar.noise_stddev = 0.01;
    env_config.lidar.dropout = 0.02;
    env_config.v_noise = 0.05;
    env_config.w_noise = 0.05;
    env_config.start_jitter = 0.1;
    env_config.spawn = SpawnMode::kRandom;
    Env env(index, env_config);
    EnvSet envs(env);
    Learner q;
    TrainConfig c;
    c.truncate_after = 150;
    c.epsilon_min = 0.05;
    // Warm up: Box2D's block allocator grows to its working size in the first episodes.
    for (int k = 0; k < 20; ++k) {
      Rng rng(DeriveSeed(1, k));
      SetOptions(c, k);
      RunEpisode(envs, q, c, k, rng, nullptr);
    }
    g_allocations = 0;
    g_counting = true;
    std::int64_t steps = 0;
    for (int k = 20; k < 220; ++k) {
      Rng rng(DeriveSeed(1, k));
      SetOptions(c, k);
      steps += RunEpisode(envs, q, c, k, rng, nullptr).steps;
    }
    g_counting = false;
    EXPECT_GT(steps, 5000) << name;
    EXPECT_EQ(g_allocations.load(), 0) << name << ": allocations in " << steps << " steps";
  }
}

TEST(Alloc, ScanOfGivenSurfacesDoesNotAllocate) {
  const Map map = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  const WallIndex index(map);
  Lidar lidar(index, LidarConfig{});
  const std::vector<std::int32_t> all = index.AllItems();
  std::vector<float> scan(360);
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 100; ++k) lidar.ScanOnly({1.0 + 0.01 * k, 1.0, 0.1 * k}, all, scan);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace wallfollow
