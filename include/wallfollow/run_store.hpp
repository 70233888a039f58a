#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>
#include <wallfollow/config.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/map.hpp>
#include <wallfollow/stats.hpp>
#include <wallfollow/sweep.hpp>
#include <wallfollow/trainer.hpp>
#include <wallfollow/world_tally.hpp>

namespace wallfollow {

// The run store: the files a training run leaves behind, how they are named, read back and
// merged. A sweep writes one run folder per run ("run-007/") and summaries beside them.

// What a finished run contributes to a sweep's summaries (also read back from run folders).
struct RunRecord : ReturnSeries {
  int run = 0;
  int combo = 0;
  std::vector<std::pair<std::string, std::string>> settings;
  std::uint64_t seed = 0;
  int batch_episodes = 0;  // --batch-episodes it was trained with (0: not recorded)
  int episodes = 0;
  std::int64_t total_steps = 0;
  double wall_time_s = 0;
  std::vector<std::pair<std::string, bool>> eval;  // task name -> success
  std::vector<TaskResult> eval_detail;             // the same tasks (no trajectories)
};

// The return series of `runs`, for LearningCurve.
std::vector<const ReturnSeries*> Series(const std::vector<const RunRecord*>& runs);

// The records of each grid combination, in combination order (empty where no run finished).
std::vector<std::vector<const RunRecord*>> GroupByCombo(const std::vector<RunRecord>& records);

// The folder name of run `run` of a sweep: "run-007".
std::string RunFolderName(int run);

// Writes runs.csv, curve.csv and sweep.json for `records` (sorted by run) into `dir`.
// `wall_time_s` is the sweep's wall time (0 when merged); `threads` is informational.
void WriteSweepSummaries(const std::string& dir, const std::vector<RunRecord>& records,
                         double wall_time_s, int threads);

// Writes a run's folder: qtable.csv, qtable.npy, episodes.csv, config.yaml, summary.json (with
// `worlds`, how training went per world, when given) and, if there are evaluation results,
// eval.json; plus run.json (the RunRecord) when `spec` is given. `extra`, when given, writes more
// files (the figures) into the staging folder it is passed: they are moved in with the others, so
// a failure (a full disk) leaves the folder as it was, never half new.
void WriteRunFolder(const std::string& dir, const Config& config, const Map& map,
                    const TrainResult& result, double wall_time_s,
                    const std::vector<TaskResult>& eval, const RunSpec* spec,
                    const std::vector<WorldTally>& worlds = {},
                    const std::function<void(const std::string&)>& extra = nullptr);

// Whether `dir` holds the files of a single run that was not interrupted (its summary.json says
// so): a result an interrupted run must not replace. False for anything unreadable.
bool HoldsCompleteRun(const std::string& dir);

// The map a run folder was trained on (summary.json's "map", the path as given). Throws
// InputError.
std::string RunMapSource(const std::string& dir);

// Reads the run.json and episodes.csv of a run folder. Throws InputError.
RunRecord ReadRunRecord(const std::string& dir);

// The configuration of a run folder as text comparable across the runs of one sweep: its seed set
// to 0 and the grid values of `as` applied. Throws InputError.
std::string ComparableConfig(const std::string& run_dir, const RunRecord& as);
// "'a' against 'b'": the first line in which two texts differ ("" if none).
std::string FirstDifference(const std::string& a, const std::string& b);

// Reads every finished run (a run-*/ folder with run.json) of the shard folders `dirs`, sorted by
// run index. Throws InputError for a folder that is not a shard, a malformed record, a run found
// twice, runs of different sweeps (naming the first differing setting) or no run.
std::vector<RunRecord> ReadShards(const std::vector<std::string>& dirs);

}  // namespace wallfollow
