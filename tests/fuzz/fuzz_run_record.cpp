// Fuzz target: a run folder's run.json and episodes.csv (split by "---8<---"), then shard merging.
#include <cstdint>
#include <filesystem>
#include <string>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/run_store.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wallfollow;
  const auto [json, episodes] = fuzz::SplitInput(data, size);
  const auto shard = fuzz::Scratch() / "shard";
  std::filesystem::remove_all(shard);
  const auto run = shard / "run-000";
  std::filesystem::create_directories(run);
  fuzz::WriteScratch("shard/run-000/run.json", json);
  fuzz::WriteScratch("shard/run-000/episodes.csv", episodes);
  fuzz::WriteScratch("shard/run-000/config.yaml", "train: {seed: 1}\n");
  try {
    (void)ReadRunRecord(run.string());
    const auto records = ReadShards({shard.string()});
    WriteSweepSummaries((fuzz::Scratch() / "merged").string(), records, 0.0, 0);
  } catch (const InputError&) {
  } catch (const OutputError&) {
  }
  return 0;
}
