#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <vector>
#include <wallfollow/error.hpp>
#include <wallfollow/experiment.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/parallel.hpp>

namespace wallfollow {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

EvaluationSets EvaluationSets::Load(const std::string& courses, const std::string& suite,
                                    const std::vector<std::string>& noisy, const Config& config) {
  EvaluationSets e;
  if (!courses.empty()) e.courses = Suite::Load(courses, "--eval-maps", config.index);
  if (!suite.empty()) e.suite = Suite::Load(suite, "--eval-suite", config.index);
  // A map without tasks evaluated nothing, without a word (no eval.json at all for --eval-maps
  // of one such map), as wallfollow-eval refuses it.
  for (size_t k = 0; k < e.courses.size(); ++k) {
    if (e.courses.map(k).tasks.empty()) {
      throw InputError(
          "--eval-maps",
          e.courses.map(k).source + ": tasks: a map to evaluate on needs tasks:, it has none");
    }
  }
  size_t suite_tasks = 0;
  for (size_t k = 0; k < e.suite.size(); ++k) suite_tasks += e.suite.map(k).tasks.size();
  if (!suite.empty() && suite_tasks == 0) {
    throw InputError("--eval-suite", suite + ": a suite with at least one task, found none");
  }
  e.noisy = noisy;
  Config probe = config;
  for (const auto& s : noisy) ApplySetting(probe, s, "--eval-noisy");
  ValidateConfig(probe);
  return e;
}

std::vector<TaskResult> EvaluationSets::Evaluate(const Config& config, const QTable& q,
                                                 const std::atomic<bool>* stop) const {
  std::vector<TaskResult> out;
  const Controller greedy = GreedyController(q, config.env.actions);
  const auto more = [stop](const std::vector<TaskResult>&) {
    return stop == nullptr || !stop->load(std::memory_order_relaxed);
  };
  const auto add = [&](const Suite& set, const EnvConfig& env, const char* name) {
    if (!more(out)) return;
    for (auto& r : SuiteRunner(set, env).Run(greedy, config.train.seed, more)) {
      r.set = name;
      out.push_back(std::move(r));
    }
  };
  add(courses, config.env, "courses");
  add(suite, config.env, "suite");
  if (!noisy.empty()) {
    Config changed = config;
    for (const auto& s : noisy) ApplySetting(changed, s, "--eval-noisy");
    add(courses, changed.env, "courses_noisy");
  }
  return out;
}

namespace {

// Staging folders a killed writer left behind: with the lock held, none is in use.
void RemoveStaleStaging(const std::filesystem::path& dir) {
  std::error_code ec;
  std::vector<std::filesystem::path> stale;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".staging-", 0) == 0) stale.push_back(e.path());
    if (name.rfind("run-", 0) == 0 && e.is_directory(ec)) {
      for (const auto& f : std::filesystem::directory_iterator(e.path(), ec)) {
        if (f.path().filename().string().rfind(".staging-", 0) == 0) stale.push_back(f.path());
      }
    }
  }
  for (const auto& p : stale) std::filesystem::remove_all(p, ec);
}

}  // namespace

FolderLock::FolderLock(const std::string& dir)
    : path_((std::filesystem::path(dir) / ".wallfollow.lock").string()) {
  // The holder removes the file before it lets go, so a lock taken on a file that has since been
  // removed (or replaced) is not the folder's lock: take the new one. Bounded, as a holder may
  // come and go between our open and flock only so often.
  for (int attempt = 0; attempt < 100; ++attempt) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError(path_, std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw InputError(dir,
                       "an output folder no other program is writing, but another "
                       "wallfollow-train holds its lock (.wallfollow.lock)");
    }
    struct stat held {
    }, named{};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      pending_ = std::make_unique<PendingFile>(path_);  // a signal's _exit removes it too
      RemoveStaleStaging(dir);
      return;
    }
    ::close(fd_);
    fd_ = -1;
  }
  throw InputError(dir,
                   "an output folder no other program is writing, but its lock "
                   "(.wallfollow.lock) keeps being replaced");
}

std::string FirstRunFolder(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    std::string name = e.path().filename().string();
    if (name.rfind("run-", 0) == 0 && e.is_directory(ec)) return name;
  }
  return {};
}

FolderContents ReadFolderContents(const std::string& dir) {
  const std::filesystem::path d(dir);
  std::error_code ec;
  if (std::filesystem::exists(d / "sweep.json", ec)) return FolderContents::kSweep;
  if (!FirstRunFolder(dir).empty()) return FolderContents::kSweep;
  for (const char* f : {"summary.json", "qtable.csv", "qtable.npy"}) {
    if (std::filesystem::exists(d / f, ec)) return FolderContents::kSingleRun;
  }
  return FolderContents::kEmpty;
}

void RefuseOtherKind(const std::string& dir, bool sweep) {
  const FolderContents c = ReadFolderContents(dir);
  if (sweep && c == FolderContents::kSingleRun) {
    throw InputError(dir,
                     "a folder for a sweep, but it holds a single run's results "
                     "(summary.json, qtable.*); choose another --out");
  }
  if (!sweep && c == FolderContents::kSweep) {
    throw InputError(dir,
                     "a folder for a single run, but it holds a sweep (run-*/, sweep.json); "
                     "choose another --out");
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  // Removed while still held, so that no empty lock file is left in a results folder; a program
  // waiting on this file sees it gone and takes a new one.
  ::unlink(path_.c_str());
  pending_.reset();
  ::close(fd_);
}

namespace {

// A finished run already in the folder, if it is the run `spec` would train.
std::optional<RunRecord> FinishedRun(const std::string& dir, const RunSpec& spec,
                                     const std::string& map_source, int batch) {
  if (!std::filesystem::exists(std::filesystem::path(dir) / "run.json")) return std::nullopt;
  RunRecord r = ReadRunRecord(dir);
  if (RunMapSource(dir) != map_source) {
    throw InputError(dir, "a finished run of this sweep to resume, but it was trained on " +
                              RunMapSource(dir) + ", not " + map_source);
  }
  if (r.batch_episodes != batch) {
    throw InputError(dir,
                     "a finished run of this sweep to resume, but it was trained with "
                     "--batch-episodes " +
                         (r.batch_episodes > 0 ? std::to_string(r.batch_episodes)
                                               : std::string("(not recorded)")) +
                         ", not " + std::to_string(batch));
  }
  Config expected_config = spec.config;
  expected_config.train.seed = 0;
  const std::string expected = ConfigToYaml(expected_config);
  const std::string found = ComparableConfig(dir, r);
  if (r.run != spec.run || r.seed != spec.config.train.seed || found != expected) {
    throw InputError(dir,
                     "a finished run of this sweep to resume, but it was trained with other "
                     "settings: " +
                         FirstDifference(found, expected));
  }
  return r;
}

void RefuseOldSweep(const std::string& out_dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(out_dir, ec)) {
    if (e.is_directory() && e.path().filename().string().rfind("run-", 0) == 0) {
      throw InputError(out_dir, "an empty or new folder for a sweep, but it holds " +
                                    e.path().filename().string() +
                                    " of an earlier one; continue it with --resume " + out_dir +
                                    " or choose another --out");
    }
  }
}

// A resumed sweep must be the same sweep: a run folder it would not plan (resumed with fewer
// --runs, or another grid) would stay behind, orphaned, beside the new summaries.
void RefuseRunsOutsideThePlan(const std::string& out_dir, const std::vector<RunSpec>& specs) {
  std::set<std::string> planned;
  for (const RunSpec& s : specs) planned.insert(RunFolderName(s.run));
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(out_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("run-", 0) == 0 && e.is_directory(ec) && planned.count(name) == 0) {
      throw InputError(out_dir, "the sweep it holds to resume, but it holds " + name +
                                    ", which this sweep does not plan (" +
                                    std::to_string(specs.size()) +
                                    " runs); resume with the same --runs, --grid and --shard");
    }
  }
}

}  // namespace

SweepResult RunSweep(const std::vector<RunSpec>& specs, const SweepSetup& setup) {
  const auto t0 = Clock::now();
  RefuseOtherKind(setup.out_dir, true);
  if (!setup.resume) RefuseOldSweep(setup.out_dir);
  if (setup.resume) RefuseRunsOutsideThePlan(setup.out_dir, specs);
  std::vector<std::optional<RunRecord>> slots(specs.size());
  SweepResult progress;
  progress.planned = specs.size();
  std::mutex mutex;
  // An error in a worker (a full disk, say) stops the others and is rethrown here.
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  const auto stopped = [&] {
    return failed.load() || (setup.stop != nullptr && setup.stop->load());
  };
  // A finished run, trained now or kept from before, enters the results (under the mutex).
  const auto finished = [&](size_t slot, const RunRecord& r) {
    slots[slot] = r;
    progress.records.push_back(r);
    progress.converged += r.converged ? 1 : 0;
    progress.total_steps += r.total_steps;
  };
  ParallelFor(
      specs.size(), setup.threads,
      [&](size_t slot) {
        if (stopped()) return;
        try {
          const RunSpec& spec = specs[slot];
          const std::string dir =
              (std::filesystem::path(setup.out_dir) / RunFolderName(spec.run)).string();
          if (setup.resume) {
            if (const auto done =
                    FinishedRun(dir, spec, setup.worlds->maps.map(0).source, setup.batch)) {
              std::lock_guard<std::mutex> lock(mutex);
              finished(slot, *done);
              return;
            }
          }
          const auto r0 = Clock::now();
          TrainOptions options;
          options.initial = setup.initial;
          options.stop = setup.stop;
          const TrainResult result =
              TrainOn(*setup.worlds, spec.config.env, spec.config.train, setup.batch, 1, options);
          if (result.interrupted) return;  // unfinished runs leave nothing behind
          const double wall = SecondsSince(r0);
          const auto eval = setup.eval != nullptr
                                ? setup.eval->Evaluate(spec.config, result.q, setup.stop)
                                : std::vector<TaskResult>{};
          if (stopped()) return;  // an evaluation cut short: the run is unfinished

          WriteRunFolder(dir, spec.config, setup.worlds->maps.map(0), result, wall, eval, &spec,
                         TallyWorlds(*setup.worlds, result.episodes));
          // Read back what was written, so a sweep and a --merge of its shards summarise
          // identical data.
          const RunRecord written = ReadRunRecord(dir);
          std::lock_guard<std::mutex> lock(mutex);
          finished(slot, written);
          progress.wall_time_s = SecondsSince(t0);
          if (setup.on_run) setup.on_run(progress);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = std::current_exception();
          failed = true;
        }
      },
      &failed);
  if (error) std::rethrow_exception(error);
  SweepResult out = progress;
  out.records.clear();
  for (auto& s : slots) {
    if (s) out.records.push_back(std::move(*s));
  }
  out.wall_time_s = SecondsSince(t0);
  if (!out.records.empty()) {
    WriteSweepSummaries(setup.out_dir, out.records, out.wall_time_s, setup.threads);
  }
  return out;
}

}  // namespace wallfollow
