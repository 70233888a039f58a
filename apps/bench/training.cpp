// wallfollow-bench: training throughput, and (largemaze) a training run to convergence.
#include <atomic>
#include <optional>
#include <wallfollow/env.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/parallel.hpp>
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

}  // namespace wallfollow::bench
