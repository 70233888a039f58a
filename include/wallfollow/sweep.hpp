#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>
#include <wallfollow/config.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/trainer.hpp>
#include <wallfollow/wall_index.hpp>

namespace wallfollow {

// ---- Sweeps of many independent learners ----------------------------------------------------

// One learner of a sweep.
struct RunSpec {
  int run = 0;                                                // global index in the sweep
  int combo = 0;                                              // index of its grid combination
  std::vector<std::pair<std::string, std::string>> settings;  // its grid values, key -> text
  Config config;                                              // resolved, seed included
};

// What a finished run contributes to a sweep's summaries (also read back from run folders).
struct RunRecord {
  int run = 0;
  int combo = 0;
  std::vector<std::pair<std::string, std::string>> settings;
  std::uint64_t seed = 0;
  bool converged = false;
  int converged_episode = -1;
  int episodes = 0;
  std::int64_t total_steps = 0;
  double wall_time_s = 0;
  std::vector<double> returns;                     // per episode, reward units
  std::vector<std::pair<std::string, bool>> eval;  // task name -> success
  std::vector<TaskResult> eval_detail;             // the same tasks (no trajectories)
};

// Expands repeated "key=v1,v2,..." grid flags into combinations (first flag slowest). Each
// combination applies its values to `base` with SetConfigValue; throws InputError.
std::vector<std::vector<std::pair<std::string, std::string>>> ExpandGrid(
    const std::vector<std::string>& grid_flags, const Config& base);

// The runs of a sweep: for each combination, `runs` learners with seeds seed, seed + 1, ...
// (the same seeds for every combination). Run index = combo * runs + r.
std::vector<RunSpec> PlanSweep(const Config& base, const std::vector<std::string>& grid_flags,
                               int runs);

// Runs `fn(k, specs[k])` for every spec over `threads` threads (dynamic scheduling). `fn` must
// depend only on its spec; it may store results in slot k. Stops handing out specs once *stop is
// set.
void ParallelFor(const std::vector<RunSpec>& specs, int threads,
                 const std::function<void(size_t, const RunSpec&)>& fn,
                 const std::atomic<bool>* stop);

// The per-episode learning curve across runs of one combination. A run that has stopped
// (converged) contributes its last return to later episodes.
struct CurvePoint {
  int episode = 0;
  int runs_active = 0;              // runs still training at this episode
  double mean = 0, median = 0;      // reward units
  double p2_5 = 0, p97_5 = 0;       // percentiles (linear interpolation)
  double ci95_lo = 0, ci95_hi = 0;  // mean +- 1.96 standard errors
  double converged_fraction = 0;    // runs converged at or before this episode
};
std::vector<CurvePoint> LearningCurve(const std::vector<const RunRecord*>& runs);

// Percentile q in [0, 100] of `v` with linear interpolation (numpy's default).
double Percentile(std::vector<double> v, double q);

// Writes runs.csv, curve.csv and sweep.json for `records` (sorted by run) into `dir`.
// `wall_time_s` is the sweep's wall time (0 when merged); `threads` is informational.
void WriteSweepSummaries(const std::string& dir, const std::vector<RunRecord>& records,
                         double wall_time_s, int threads);

// ---- Run folders ----------------------------------------------------------------------------

// Writes a run's folder: qtable.csv, qtable.npy, episodes.csv, config.yaml, summary.json and, if
// there are evaluation results, eval.json; plus run.json (the RunRecord) when `spec` is given.
void WriteRunFolder(const std::string& dir, const Config& config, const Map& map,
                    const TrainResult& result, double wall_time_s,
                    const std::vector<TaskResult>& eval, const RunSpec* spec);

// Reads the run.json and episodes.csv of a run folder. Throws InputError.
RunRecord ReadRunRecord(const std::string& dir);

}  // namespace wallfollow
