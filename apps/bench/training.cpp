// wallfollow-bench: training throughput, and (largemaze) a training run to convergence.
#include <atomic>
#include <cassert>
#include <optional>
#include <wallfollow/env.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/parallel.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/trainer.hpp>

#include "bench.hpp"

namespace wallfollow::bench {
namespace {

// Stops a training run once its episodes have used up a step budget.
class StepBudget : public TrainHooks {
 public:
  StepBudget(std::int64_t budget, std::atomic<bool>& stop) : budget_(budget), stop_(stop) {}
  void OnEpisode(const EpisodeRecord& r, const QTable&) override {
    used_ += r.steps;
    if (used_ >= budget_) stop_ = true;
  }

 private:
  std::int64_t budget_, used_ = 0;
  std::atomic<bool>& stop_;
};

// Times the validation checks of a training run. The bench's clock, not the trainer's: the
// learning path never reads one, and the checks' results pass through unchanged.
class TimedValidator : public Validator {
 public:
  explicit TimedValidator(Validator& inner) : inner_(inner) {}
  ValidationScore Check(const QTable& q, int check, int needed) override {
    const auto t0 = Clock::now();
    const ValidationScore s = inner_.Check(q, check, needed);
    seconds += Seconds(t0);
    return s;
  }
  double seconds = 0;

 private:
  Validator& inner_;
};

}  // namespace

double TrainingThroughput(const WallIndex& index, const Config& config, int threads,
                          std::int64_t steps, std::uint64_t seed_base, bool figures) {
  std::vector<std::int64_t> done(threads, 0);
  const auto t0 = Clock::now();
  OnThreads(threads, [&](int t) {
    Env env(index, config.env);
    TrainConfig c = config.train;
    const std::int64_t share = std::max<std::int64_t>(steps / threads, 1);
    for (std::uint64_t run = 0; done[t] < share; ++run) {
      c.seed =
          seed_base + run * static_cast<std::uint64_t>(threads) + static_cast<std::uint64_t>(t);
      std::atomic<bool> stop{false};
      StepBudget budget(share - done[t], stop);
      std::optional<FigureRecorder> recorder;
      HookList hooks;
      hooks.Add(&budget);
      if (figures) hooks.Add(&recorder.emplace(index.map()));
      TrainOptions options;
      options.hooks = &hooks;
      options.stop = &stop;
      done[t] += Train(env, c, options).total_steps;
    }
  });
  const double wall = Seconds(t0);
  std::int64_t total = 0;
  for (auto d : done) total += d;
  return static_cast<double>(total) / wall;
}

void BenchTraining(const WallIndex& index, const Config& config, const Options& o,
                   nlohmann::json& out) {
  // Interleaved with and without figure recording, so drift in machine speed hits both.
  std::vector<double> plain, recorded, walls;
  for (int r = 0; r < o.repeats; ++r) {
    const std::uint64_t seed = 1000 * static_cast<std::uint64_t>(r) + 1;
    plain.push_back(TrainingThroughput(index, config, 1, o.steps, seed, false));
    recorded.push_back(TrainingThroughput(index, config, 1, o.steps, seed, true));
  }
  out["env_steps_per_s_1thread_no_figures"] = Highest(plain);
  out["env_steps_per_s_1thread_figures"] = Highest(recorded);
  out["figures_overhead_pct"] = 100.0 * (1.0 - Highest(recorded) / Highest(plain));
  int episodes = 0;
  for (int r = 0; r < o.repeats; ++r) {
    Env env(index, config.env);
    TrainConfig c = config.train;
    c.seed = 1;
    const auto t0 = Clock::now();
    const TrainResult res = Train(env, c);
    walls.push_back(Seconds(t0));
    episodes = res.converged ? res.converged_episode + 1 : -1;
  }
  out["train_wall_s"] = Fastest(walls);
  out["train_episodes"] = episodes;
}

namespace {

struct RecipeRun {
  double load_s = 0, wall_s = 0, validation_s = 0, repair_s = 0;
  TrainResult result;
  std::int64_t runs = 0, recalled = 0;
};

// What wallfollow-train --seed 3 --threads T does: load the map and generate the courses, then
// time TrainOn (its environments, the episodes with the figures' recording, and the validation
// checks, on a second thread when T >= 2, and the table repair after it), here with the checks'
// and the repair's own time measured apart.
RecipeRun RunRecipe(const std::string& map_path, const Config& config, int threads) {
  RecipeRun run;
  const auto t0 = Clock::now();
  const auto worlds = PrepareTraining({map_path}, config.train, config.index);
  run.load_s = Seconds(t0);
  FigureRecorder recorder(worlds->maps.map(0));
  // The checks wallfollow-train makes: the recipe's validation noise, dropout and tie-break.
  const std::unique_ptr<SuiteValidator> validator =
      MakeSuiteValidator(*worlds, config.env, config.train);
  assert(validator != nullptr);  // the default recipe validates
  TimedValidator timed(*validator);
  TrainOptions options;
  options.hooks = &recorder;
  options.validator = &timed;
  options.overlap_validation = threads >= 2;
  const auto t1 = Clock::now();
  EnvSet envs(worlds->worlds, config.env);
  run.result = Train(envs, &worlds->worlds, config.train, options);
  const auto t2 = Clock::now();
  RepairTrained(*worlds, config.env, config.train, &run.result);
  run.repair_s = Seconds(t2);
  run.wall_s = Seconds(t1);
  run.validation_s = timed.seconds;
  run.runs = validator->runs();
  run.recalled = validator->recalled();
  return run;
}

nlohmann::json RecipeJson(const std::vector<RecipeRun>& runs, double env_steps_per_s) {
  const auto best = std::min_element(
      runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.wall_s < b.wall_s; });
  double load = best->load_s;
  for (const RecipeRun& r : runs) load = std::min(load, r.load_s);
  const double steps = static_cast<double>(best->result.total_steps);
  return {{"steps", best->result.total_steps},
          {"episodes", static_cast<int>(best->result.episodes.size())},
          {"load_s", load},
          {"train_wall_s", best->wall_s},
          {"validation_s", best->validation_s},
          {"validation_share", best->validation_s / best->wall_s},
          {"repair_s", best->repair_s},
          {"validation_checks", static_cast<int>(best->result.checks.size())},
          {"validation_runs", best->runs},
          {"validation_runs_recalled", best->recalled},
          {"steps_per_s", steps / best->wall_s},
          {"steps_per_s_with_load", steps / (best->wall_s + load)},
          {"ratio_to_env", steps / best->wall_s / env_steps_per_s}};
}

}  // namespace

void BenchRecipe(const std::string& map_path, double env_steps_per_s, const Options& o,
                 nlohmann::json& out) {
  Config config;
  ApplyPreset(config, "default");
  config.train.seed = kRecipeSeed;
  // One thread, and (with --threads 2 or more) the checks overlapped on a second one,
  // interleaved so that drift in the machine's speed hits both.
  std::vector<RecipeRun> serial, overlapped;
  for (int r = 0; r < o.repeats; ++r) {
    serial.push_back(RunRecipe(map_path, config, 1));
    if (o.threads >= 2) overlapped.push_back(RunRecipe(map_path, config, o.threads));
  }
  nlohmann::json& j = out["default_recipe"];
  j["seed"] = kRecipeSeed;
  j["env_steps_per_s_1thread"] = env_steps_per_s;
  j["one_thread"] = RecipeJson(serial, env_steps_per_s);
  if (!overlapped.empty()) j["validation_overlapped"] = RecipeJson(overlapped, env_steps_per_s);
  for (const auto& [name, r] : j.items()) {
    if (!r.is_object()) continue;
    std::fprintf(
        stderr,
        "default recipe, seed %d, %s: %.0f steps in %.3f s = %.0f steps/s, %.0f%% of the "
        "raw env's %.0f steps/s (validation %.3f s, repair %.3f s); courses loaded in "
        "%.3f s\n",
        kRecipeSeed, name.c_str(), r["steps"].get<double>(), r["train_wall_s"].get<double>(),
        r["steps_per_s"].get<double>(), 100.0 * r["ratio_to_env"].get<double>(), env_steps_per_s,
        r["validation_s"].get<double>(), r["repair_s"].get<double>(), r["load_s"].get<double>());
  }
}

}  // namespace wallfollow::bench
