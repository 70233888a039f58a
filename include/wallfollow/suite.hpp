#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <wallfollow/env_set.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/map.hpp>
#include <wallfollow/trainer.hpp>
#include <wallfollow/wall_index.hpp>

namespace wallfollow {

// A generated suite "gen:N[:SEED[:SCALE]]": N courses with seeds SEED, SEED+1, ..., families in
// turn, every length multiplied by SCALE (for a robot smaller than the report's; see ScaledMap).
// "bld:N[:SEED[:SCALE]]" is the same with N courses of the building family (course_gen.hpp).
struct GenSpec {
  int family = -1;  // -1: the twelve families in turn; kBuildingFamilyIndex for bld:
  int count = 0;
  std::uint64_t first_seed = 900000;  // the default is the test suite's range
  double scale = 1.0;                 // factor on every length of the courses
};
// The generated-suite forms every message that asks for one names.
inline constexpr char kGeneratedSuiteForms[] =
    "generated courses gen:N[:SEED[:SCALE]] or bld:N[:SEED[:SCALE]], several joined by '+'";

// Parses "gen:N[:SEED[:SCALE]]" or "bld:N[:SEED[:SCALE]]"; std::nullopt if `spec` starts with
// neither. Throws InputError naming `where` for a malformed one.
std::optional<GenSpec> ParseGenSpec(const std::string& spec, const std::string& where);
// Whether every '+' part of `spec` is generated (gen: or bld:). Throws like ParseGenSpec.
bool IsGeneratedSuite(const std::string& spec, const std::string& where);

// A set of maps loaded once and shared read-only (maps with their wall indices).
class Suite {
 public:
  Suite() = default;
  // Loads `spec`: several specs joined by '+', one after the other, or one of them:
  // "gen:N[:SEED[:SCALE]]", "bld:N[:SEED[:SCALE]]", a folder of map YAML files (in name order) or a
  // comma-separated list of map files. Throws InputError naming `where`. Once `*stop` is true it
  // returns after the current map, with the maps loaded so far (Ctrl-C during a long suite).
  static Suite Load(const std::string& spec, const std::string& where,
                    const WallIndexConfig& index = {}, const std::atomic<bool>* stop = nullptr);

  void Add(Map map, const WallIndexConfig& index = {});
  size_t size() const { return maps_.size(); }
  const Map& map(size_t k) const { return *maps_[k]; }
  const WallIndex& index(size_t k) const { return *indices_[k]; }

 private:
  std::vector<std::unique_ptr<Map>> maps_;
  std::vector<std::unique_ptr<WallIndex>> indices_;
};

// One environment per map of a suite, made once, for evaluating many tables on it.
class SuiteRunner {
 public:
  // `suite` must outlive the runner.
  SuiteRunner(const Suite& suite, const EnvConfig& config);
  // Runs `controller` on every task of every map, in order; task k (counted over the whole
  // suite) uses DeriveSeed(seed, k) for its noise. Trajectories are not kept.
  std::vector<TaskResult> Run(const Controller& controller, std::uint64_t seed = 0);
  // The same, stopping early once `more(results so far)` is false.
  std::vector<TaskResult> Run(const Controller& controller, std::uint64_t seed,
                              const std::function<bool(const std::vector<TaskResult>&)>& more);
  size_t tasks() const;  // tasks in the suite
  // The environment of map `m`, made on first use.
  Env& env(size_t m);

 private:
  const Suite& suite_;
  EnvConfig config_;
  std::vector<std::unique_ptr<Env>> envs_;  // one per map, made on first use
};

// SuiteRunner(suite, config).Run(controller, seed).
std::vector<TaskResult> EvaluateSuite(const Suite& suite, const EnvConfig& config,
                                      const Controller& controller, std::uint64_t seed = 0);

// Judges tables by greedy runs on a validation suite (train.validation.suite), with the training
// run's environment settings (noise included). Never given evaluation courses.
//
// Without noise (range noise, dropout, actuation noise all 0) a greedy run is a function of the
// actions the table picks in the states it visits. So each task's last run is kept with those
// (state, action) pairs, and a later table that picks the same action in every one of them gets
// that result again without simulating it: the same score bit for bit, at a fraction of the cost
// late in training, when a check's table differs from the last one in a few states.
//
// A check runs the courses that failed most recently first (then in suite order), so that a
// table that cannot reach the best check stops sooner; a complete check's score is the same in
// any order (its quality is summed in suite order).
class SuiteValidator : public Validator {
 public:
  // `suite` must outlive the validator.
  SuiteValidator(const Suite& suite, const EnvConfig& config, std::uint64_t seed,
                 ValidationQuality quality = ValidationQuality::kGood);
  ValidationScore Check(const QTable& q, int check, int needed) override;

  // Greedy runs simulated and results given again from an earlier run, over all checks so far.
  std::int64_t runs() const { return runs_; }
  std::int64_t recalled() const { return recalled_; }

 private:
  // A task's last simulated run: the action its table picked in each state it visited (-1: not
  // visited) and its result.
  struct LastRun {
    bool valid = false;
    std::array<std::int16_t, kNumStates> action{};
    TaskResult result;
  };
  // Task `k` (counted over the suite) under `q`: recalled or run.
  const TaskResult& RunOrRecall(const QTable& q, size_t k, std::uint64_t seed);

  struct Course {
    size_t map;
    const Task* task;
  };
  const Suite& suite_;
  SuiteRunner runner_;
  ActionSet actions_;
  std::uint64_t seed_;
  ValidationQuality quality_;
  bool deterministic_ = false;    // no noise: a run depends only on the table's greedy actions
  std::vector<Course> courses_;   // every task of the suite, in order
  std::vector<LastRun> last_;     // one per task
  std::vector<int> last_failed_;  // per task: the last check it failed in, -1: none
  std::vector<size_t> order_;     // the order of the next check's runs
  std::vector<double> value_;     // per task: its quality term in the current check
  std::int64_t runs_ = 0, recalled_ = 0;
};

// Everything one training configuration needs besides its seed: the given maps, the generated
// training courses and the validation suite, loaded once and shared read-only by every run.
struct TrainingWorlds {
  Suite maps;        // the --map files
  Suite generated;   // train.suite
  Suite validation;  // validate.suite (loaded only when validation is on)
  WorldList worlds;  // maps then generated courses, weighted by train.map_weight
};
// Once `*stop` is true it returns early, incomplete: the caller must not train on it then.
std::unique_ptr<TrainingWorlds> PrepareTraining(const std::vector<std::string>& map_paths,
                                                const TrainConfig& train,
                                                const WallIndexConfig& index = {},
                                                const std::atomic<bool>* stop = nullptr);

// The validator that `TrainOn` checks `train`'s tables with: greedy runs on `worlds.validation`
// under `env` with validate.noise_stddev and validate.dropout in place of the LiDAR's own, ranked
// by validate.quality. Null when validation is off (validate.every 0). The validator refers to
// `worlds`, which must outlive it.
std::unique_ptr<SuiteValidator> MakeSuiteValidator(const TrainingWorlds& worlds,
                                                   const EnvConfig& env, const TrainConfig& train);

// The table repair that `TrainOn` runs after training (train.repair > 0 and `result` not
// interrupted): repairs `result->q` in place on the repair's courses of `worlds` and records what
// it changed in `result->repair`. Otherwise leaves `result` as it is.
void RepairTrained(const TrainingWorlds& worlds, const EnvConfig& env, const TrainConfig& train,
                   TrainResult* result);

// Trains one learner of `config` on `worlds` (serially, or batched over threads when batch > 1),
// with validation when configured. `options.validator` is filled in here; with threads >= 2 a
// serial run's checks run on a second thread, overlapped with training (the same result).
TrainResult TrainOn(const TrainingWorlds& worlds, const EnvConfig& env, const TrainConfig& train,
                    int batch, int threads, TrainOptions options);

}  // namespace wallfollow
