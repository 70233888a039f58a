#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <wallfollow/config.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/run_store.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/sweep.hpp>
#include <wallfollow/trainer.hpp>

namespace wallfollow {

// What the training program runs, as a library: the evaluation sets a learner is scored on and
// whole sweeps that write the run store.

// The sets every learner of a run is evaluated on after training, loaded once and shared
// read-only: the shipped courses (set "courses"), an optional suite ("suite") and, with noisy
// settings, the courses again under them ("courses_noisy").
struct EvaluationSets {
  Suite courses;
  Suite suite;
  std::vector<std::string> noisy;  // KEY=VALUE settings applied on top of the run's config

  // Loads the sets; `courses` and `suite` are suite specs ("" for none). Checks the noisy
  // settings against `config`. Throws InputError.
  static EvaluationSets Load(const std::string& courses, const std::string& suite,
                             const std::vector<std::string>& noisy, const Config& config);
  // Every task of every set, greedy policy of `q`, noise seeded by config.train.seed. Once *stop
  // is set (stop may be nullptr) no further task starts: the results are then incomplete.
  std::vector<TaskResult> Evaluate(const Config& config, const QTable& q,
                                   const std::atomic<bool>* stop = nullptr) const;
};

// A sweep as it stands: the runs finished so far.
struct SweepResult {
  std::vector<RunRecord> records;  // finished runs, in run order once the sweep returns
  size_t planned = 0;
  int converged = 0;
  std::int64_t total_steps = 0;
  double wall_time_s = 0;
};

// Everything a sweep is run with. Pointers are not owned and may be null where optional.
struct SweepSetup {
  const TrainingWorlds* worlds = nullptr;   // required
  const EvaluationSets* eval = nullptr;     // evaluate each learner if given
  const QTable* initial = nullptr;          // start table of every learner
  int batch = 1;                            // episodes per batch of each learner
  int threads = 1;                          // runs in parallel
  std::string out_dir;                      // run folders and summaries go here
  bool resume = false;                      // keep the finished runs already in out_dir
  const std::atomic<bool>* stop = nullptr;  // abandon unfinished runs once set
  // Called (under a lock) after each finished run with the result so far.
  std::function<void(const SweepResult&)> on_run;
};

// Trains every spec (on setup.threads threads, each run depending only on its spec), writes each
// run's folder as it finishes and, if any run finished, runs.csv, curve.csv and sweep.json.
// Interrupted runs leave nothing behind. The files do not depend on the thread count. With
// `resume`, a run whose folder is finished (run.json) is read back instead of trained, after
// checking that it was trained with the same configuration; without it, a folder that already
// holds runs is refused. Throws InputError for either problem.
// Holds an exclusive lock on a folder's ".wallfollow.lock" for the life of the object, so that two
// programs never write one output folder at once, and removes the ".staging-*" folders a killed
// writer left in it (and in its run-*/ folders). Throws InputError if another holds it. The
// file is removed when the lock is let go: only a killed program leaves it (empty and harmless).
// The name of one run-*/ folder of a sweep in `dir`, or "" if it holds none.
std::string FirstRunFolder(const std::string& dir);

// What an output folder already holds: nothing of ours, one run's files, or a sweep.
enum class FolderContents { kEmpty, kSingleRun, kSweep };
FolderContents ReadFolderContents(const std::string& dir);

// A folder holds one kind of result: throws InputError if `dir` holds a single run and a sweep is
// to be written (`sweep`), or the reverse.
void RefuseOtherKind(const std::string& dir, bool sweep);

class FolderLock {
 public:
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::string path_;                      // DIR/.wallfollow.lock
  std::unique_ptr<PendingFile> pending_;  // path_ while held
  int fd_ = -1;
};

SweepResult RunSweep(const std::vector<RunSpec>& specs, const SweepSetup& setup);

}  // namespace wallfollow
