#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <wallfollow/error.hpp>
#include <wallfollow/experiment.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/run_store.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

struct LargeMaze {
  Map map = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  WallIndex index{map};
};

TEST(FolderLock, HeldOnceAtATimeAndLeavesNoFileBehind) {
  testing::TempDir dir;
  const std::filesystem::path lock_file = dir.path() / ".wallfollow.lock";
  {
    const FolderLock held(dir.path().string());
    EXPECT_TRUE(std::filesystem::exists(lock_file));
    EXPECT_NE(
        testing::ErrorOf([&] { FolderLock second(dir.path().string()); }).find("holds its lock"),
        std::string::npos);
  }
  // An empty lock file left in a results folder read as part of the results.
  EXPECT_FALSE(std::filesystem::exists(lock_file));
  // A file a killed writer left behind (flock is released with it) is taken over and removed.
  std::ofstream(lock_file.string()).put('\0');
  { const FolderLock again(dir.path().string()); }
  EXPECT_FALSE(std::filesystem::exists(lock_file));
}

TEST(RunStore, RunFolderRoundTripsItsRecord) {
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

TEST(RunStore, ShardsMergeInRunOrderAndRefuseDuplicates) {
  LargeMaze m;
  testing::TempDir a, b;
  Config config;
  config.train.max_episodes = 3;
  Env env(m.index, config.env);
  const TrainResult r = Train(env, config.train);
  for (int run : {0, 2}) {
    RunSpec spec;
    spec.run = run;
    WriteRunFolder(a / RunFolderName(run), config, m.map, r, 0.1, {}, &spec);
  }
  RunSpec one;
  one.run = 1;
  WriteRunFolder(b / RunFolderName(1), config, m.map, r, 0.1, {}, &one);
  const auto records = ReadShards({a.path().string(), b.path().string()});
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[1].run, 1);
  EXPECT_EQ(RunFolderName(7), "run-007");
  EXPECT_THROW(ReadShards({a.path().string(), a.path().string()}), InputError);
  EXPECT_THROW(ReadShards({}), InputError);
  // A shard a sweep or resume still writes (its lock held) would merge as a smaller sweep.
  {
    const FolderLock writing(b.path().string());
    try {
      ReadShards({a.path().string(), b.path().string()});
      ADD_FAILURE() << "a shard being written was merged";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("holds its lock"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(ReadShards({a.path().string(), b.path().string()}).size(), 3u);
}

}  // namespace
}  // namespace wallfollow
