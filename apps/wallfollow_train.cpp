// wallfollow-train: trains wall-following Q-tables, one learner or a sweep of many.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <wallfollow/config.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/sweep.hpp>
#include <wallfollow/trainer.hpp>
#include <wallfollow/wall_index.hpp>

#include "cli.hpp"

namespace wf = wallfollow;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop.store(true); }

constexpr const char* kUsage = R"(Usage: wallfollow-train [options]
       wallfollow-train --merge --out DIR SHARD_DIR...
Trains tabular Q-learning wall followers (the report's Algorithm 1).

One learner (the default) writes to --out: qtable.csv, qtable.npy, episodes.csv, summary.json,
config.yaml (and eval.json with --eval). A sweep (--runs N) writes run-000/, run-001/, ... and
runs.csv, curve.csv and sweep.json.

Options:
  --preset NAME         the recipe to start from: default (README "Training recipes") or report
                        (the report's experiment, bit for bit) [default]
  --map F               map to train on (wallfollow YAML or ROS map_server YAML); repeat for
                        several, each episode draws one [maps/largemaze.yaml]
  --config F            YAML configuration (sections train, env, world, lidar, perception, reward, actions)
  --seed N              master seed; a sweep's runs use N, N+1, ... [1]
  --max-episodes N      cap on episodes per learner [3000]
  --spawn MODE          origin | starts | random [random]
  --init-qtable F       start from this Q-table (.csv or .npy) instead of zeros
  --out DIR             output folder [results/train]
  --set KEY=VALUE       override one configuration field (repeatable), e.g. --set train.alpha=0.3
  --runs N              a sweep of N independent learners per grid combination
  --threads T           threads for a sweep's runs or a learner's batch [all cores]
  --batch-episodes K    run K episodes at a time on copies of the table, applied in order [1]
  --grid KEY=V1,V2,...  sweep a field over values (repeatable; combinations x runs)
  --shard I/N           run only the runs with index % N == I (0-based), for cluster arrays
  --merge               combine the shard folders given as arguments into --out
  --eval                evaluate each learner's greedy policy on the shipped courses
  --eval-maps F,F,...   maps to evaluate on instead of the shipped courses (implies --eval)
  --eval-suite SPEC     also evaluate on a suite: gen:N[:SEED] or a folder of maps (implies --eval)
  --no-figures          skip the PNG figures (reward, Q-table evolution, heatmap; curve for sweeps)
  --quiet               no progress on stderr
  --list-keys           print every configuration key with its units
  --help, --version
Exit status: 0 trained (converged or not), 2 bad input, 130 interrupted.
)";

constexpr const char* kCourses[] = {"straight", "inside_corner", "outside_corner",
                                    "i_turn",   "u_turn",        "largemaze"};

// Prints a one-line progress report at most a few times a second.
class Progress : public wf::TrainHooks {
 public:
  void OnEpisode(const wf::EpisodeRecord& r, const wf::QTable&) override {
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    std::fprintf(stderr, "\repisode %5d  epsilon %.3f  return %10.0f  steps %6d  %-9s", r.episode,
                 r.epsilon, r.episode_return, r.steps, wf::OutcomeName(r.outcome));
  }

 private:
  Clock::time_point last_{};
};

// Renders figures; a renderer failure is a warning, never a lost training result.
void TryFigure(const char* what, const std::function<void()>& draw) {
  try {
    draw();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wallfollow-train: warning: %s not written (%s)\n", what, e.what());
  }
}

// The evaluation sets, loaded once and shared read-only by every run: the shipped courses (or
// --eval-maps) and an optional suite.
struct EvalSet {
  wf::Suite courses, suite;

  std::vector<wf::TaskResult> Evaluate(const wf::Config& config, const wf::QTable& q) const {
    std::vector<wf::TaskResult> out;
    const wf::Controller greedy = wf::GreedyController(q, config.env.actions);
    for (const auto* set : {&courses, &suite}) {
      for (auto& r : wf::EvaluateSuite(*set, config.env, greedy, config.train.seed)) {
        r.set = set == &courses ? "courses" : "suite";
        out.push_back(std::move(r));
      }
    }
    return out;
  }
};

struct Options {
  std::vector<std::string> map_paths;
  std::string config_path, out_dir = "results/train", init_path, preset = "default";
  std::vector<std::string> sets, grid, positional;
  std::string spawn, eval_maps, eval_suite;
  bool quiet = false, eval = false, merge = false, figures = true;
  long long seed = -1, max_episodes = -1, runs = 0, batch = 1, shard_index = 0, shard_count = 1;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

wf::TrainResult TrainOne(const wf::TrainingWorlds& worlds, const wf::Config& config,
                         long long batch, int threads, const wf::QTable* initial,
                         wf::TrainHooks* hooks) {
  wf::TrainOptions options;
  options.initial = initial;
  options.hooks = hooks;
  options.stop = &g_stop;
  return wf::TrainOn(worlds, config.env, config.train, static_cast<int>(batch), threads, options);
}

// curve.png for a sweep of one combination; curve-<k>.png per combination of a grid.
void WriteCurveFigures(const std::string& dir, const std::vector<wf::RunRecord>& records,
                       double threshold) {
  int combos = 0;
  for (const auto& r : records) combos = std::max(combos, r.combo + 1);
  for (int k = 0; k < combos; ++k) {
    std::vector<const wf::RunRecord*> group;
    for (const auto& r : records) {
      if (r.combo == k) group.push_back(&r);
    }
    if (group.empty()) continue;
    const std::string name = combos == 1 ? "curve.png" : "curve-" + std::to_string(k) + ".png";
    TryFigure(name.c_str(), [&] {
      wf::WriteCurveFigure((std::filesystem::path(dir) / name).string(), wf::LearningCurve(group),
                           threshold);
    });
  }
}

int Merge(const Options& o) {
  if (o.positional.empty()) throw wf::InputError("--merge", "at least one shard folder");
  std::vector<wf::RunRecord> records;
  std::string first_run;
  for (const auto& dir : o.positional) {
    if (!std::filesystem::is_directory(dir)) throw wf::InputError(dir, "a shard folder");
    std::vector<std::string> runs;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.is_directory() && e.path().filename().string().rfind("run-", 0) == 0 &&
          std::filesystem::exists(e.path() / "run.json")) {
        runs.push_back(e.path().string());
      }
    }
    for (const auto& r : runs) {
      records.push_back(wf::ReadRunRecord(r));
      if (first_run.empty()) first_run = r;
    }
  }
  std::sort(records.begin(), records.end(),
            [](const auto& a, const auto& b) { return a.run < b.run; });
  for (size_t k = 1; k < records.size(); ++k) {
    if (records[k].run == records[k - 1].run) {
      throw wf::InputError("--merge", "each run once, but run " + std::to_string(records[k].run) +
                                          " is in two shard folders");
    }
  }
  if (records.empty()) throw wf::InputError("--merge", "shard folders holding run-*/run.json");
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw wf::InputError(o.out_dir, "a folder that can be created (" + ec.message() + ")");
  wf::WriteSweepSummaries(o.out_dir, records, 0.0, 0);
  if (o.figures) {
    // The threshold line comes from the runs' own configuration.
    wf::Config first;
    wf::LoadConfigFile(first, (std::filesystem::path(first_run) / "config.yaml").string());
    WriteCurveFigures(o.out_dir, records, first.train.return_threshold);
  }
  std::printf("merged %zu runs from %zu folders; wrote %s/\n", records.size(), o.positional.size(),
              o.out_dir.c_str());
  return 0;
}

int Run(int argc, char** argv) {
  Options o;
  const option options[] = {{"map", required_argument, nullptr, 'm'},
                            {"preset", required_argument, nullptr, 'P'},
                            {"eval-suite", required_argument, nullptr, 'U'},
                            {"config", required_argument, nullptr, 'c'},
                            {"seed", required_argument, nullptr, 's'},
                            {"max-episodes", required_argument, nullptr, 'e'},
                            {"spawn", required_argument, nullptr, 'p'},
                            {"init-qtable", required_argument, nullptr, 'i'},
                            {"out", required_argument, nullptr, 'o'},
                            {"set", required_argument, nullptr, 'S'},
                            {"runs", required_argument, nullptr, 'r'},
                            {"threads", required_argument, nullptr, 't'},
                            {"batch-episodes", required_argument, nullptr, 'b'},
                            {"grid", required_argument, nullptr, 'g'},
                            {"shard", required_argument, nullptr, 'x'},
                            {"merge", no_argument, nullptr, 'M'},
                            {"eval", no_argument, nullptr, 'E'},
                            {"eval-maps", required_argument, nullptr, 'L'},
                            {"quiet", no_argument, nullptr, 'q'},
                            {"no-figures", no_argument, nullptr, 'F'},
                            {"list-keys", no_argument, nullptr, 'k'},
                            {"help", no_argument, nullptr, 'h'},
                            {"version", no_argument, nullptr, 'V'},
                            {nullptr, 0, nullptr, 0}};
  opterr = 0;
  int opt;
  while ((opt = getopt_long(argc, argv, "", options, nullptr)) != -1) {
    switch (opt) {
      case 'm':
        o.map_paths.emplace_back(optarg);
        break;
      case 'P':
        o.preset = optarg;
        break;
      case 'U':
        o.eval_suite = optarg;
        o.eval = true;
        break;
      case 'c':
        o.config_path = optarg;
        break;
      case 's':
        o.seed = wf::cli::ParseInteger("--seed", optarg, 0, INT64_MAX / 2);
        break;
      case 'e':
        o.max_episodes = wf::cli::ParseInteger("--max-episodes", optarg, 1, 100000000);
        break;
      case 'p':
        o.spawn = optarg;
        break;
      case 'i':
        o.init_path = optarg;
        break;
      case 'o':
        o.out_dir = optarg;
        break;
      case 'S':
        o.sets.emplace_back(optarg);
        break;
      case 'r':
        o.runs = wf::cli::ParseInteger("--runs", optarg, 1, 1000000);
        break;
      case 't':
        o.threads = static_cast<int>(wf::cli::ParseInteger("--threads", optarg, 1, 1024));
        break;
      case 'b':
        o.batch = wf::cli::ParseInteger("--batch-episodes", optarg, 1, 4096);
        break;
      case 'g':
        o.grid.emplace_back(optarg);
        break;
      case 'x': {
        const std::string s = optarg;
        const size_t slash = s.find('/');
        if (slash == std::string::npos)
          throw wf::InputError("--shard", "expected I/N, got '" + s + "'");
        o.shard_count = wf::cli::ParseInteger("--shard", s.substr(slash + 1), 1, 1000000);
        o.shard_index = wf::cli::ParseInteger("--shard", s.substr(0, slash), 0, o.shard_count - 1);
        break;
      }
      case 'M':
        o.merge = true;
        break;
      case 'E':
        o.eval = true;
        break;
      case 'L':
        o.eval_maps = optarg;
        o.eval = true;
        break;
      case 'F':
        o.figures = false;
        break;
      case 'q':
        o.quiet = true;
        break;
      case 'k':
        for (const auto& f : wf::ConfigFields())
          std::printf("%-28s %-22s %s\n", f.key.c_str(), f.default_value.c_str(), f.units.c_str());
        return 0;
      default:
        wf::cli::CommonOption(opt, "wallfollow-train", kUsage, argv);
        return 0;
    }
  }
  for (int k = optind; k < argc; ++k) o.positional.emplace_back(argv[k]);
  if (o.merge) return Merge(o);
  if (!o.positional.empty())
    throw wf::InputError(o.positional[0], "unexpected argument (see --help)");
  const bool sweep = o.runs > 0;
  if (!sweep && (!o.grid.empty() || o.shard_count > 1)) {
    throw wf::InputError(o.grid.empty() ? "--shard" : "--grid", "goes with --runs N");
  }

  // Precedence: preset < --config < --seed/--max-episodes/--spawn < --set.
  wf::Config config;
  wf::ApplyPreset(config, o.preset);
  if (!o.config_path.empty()) wf::LoadConfigFile(config, o.config_path);
  if (o.seed >= 0) config.train.seed = static_cast<std::uint64_t>(o.seed);
  if (o.max_episodes > 0) config.train.max_episodes = static_cast<int>(o.max_episodes);
  if (!o.spawn.empty()) wf::SetConfigValue(config, "env.spawn", o.spawn, "--spawn");
  for (const auto& s : o.sets) wf::ApplySetting(config, s);
  wf::ValidateConfig(config);
  std::vector<wf::RunSpec> specs;
  if (sweep) {
    for (auto& s : wf::PlanSweep(config, o.grid, static_cast<int>(o.runs))) {
      if (s.run % o.shard_count == o.shard_index) specs.push_back(std::move(s));
    }
  }

  if (o.map_paths.empty()) o.map_paths.emplace_back("maps/largemaze.yaml");
  for (auto& p : o.map_paths) p = wf::cli::ResolveMapPath(p);
  const auto worlds = wf::PrepareTraining(o.map_paths, config.train, config.index);
  const wf::Map& map = worlds->maps.map(0);
  const wf::QTable initial_table = o.init_path.empty() ? wf::QTable{} : wf::LoadQTable(o.init_path);
  const wf::QTable* initial = o.init_path.empty() ? nullptr : &initial_table;
  EvalSet eval_set;
  if (o.eval) {
    std::string courses = o.eval_maps;
    if (courses.empty()) {
      for (const char* c : kCourses) {
        courses += (courses.empty() ? "" : ",") +
                   wf::cli::ResolveMapPath(std::string("maps/") + c + ".yaml");
      }
    }
    eval_set.courses = wf::Suite::Load(courses, "--eval-maps", config.index);
    if (!o.eval_suite.empty())
      eval_set.suite = wf::Suite::Load(o.eval_suite, "--eval-suite", config.index);
  }
  // Fail on a map that cannot spawn before any output exists.
  for (size_t k = 0; k < worlds->maps.size(); ++k) {
    wf::Env probe(worlds->maps.index(k), config.env);
    wf::Rng rng(0);
    probe.Reset(rng);
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw wf::InputError(o.out_dir, "a folder that can be created (" + ec.message() + ")");

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const bool show = !o.quiet && isatty(STDERR_FILENO);
  const auto t0 = Clock::now();

  if (!sweep) {
    Progress progress;
    wf::FigureRecorder recorder(map);
    wf::HookList hooks;
    if (show) hooks.Add(&progress);
    if (o.figures) hooks.Add(&recorder);
    const wf::TrainResult result =
        TrainOne(*worlds, config, o.batch, o.threads, initial, hooks.empty() ? nullptr : &hooks);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (show) std::fputc('\n', stderr);
    const auto eval = o.eval ? eval_set.Evaluate(config, result.q) : std::vector<wf::TaskResult>{};
    wf::WriteRunFolder(o.out_dir, config, map, result, wall, eval, nullptr);
    if (o.figures && !result.episodes.empty()) {
      const std::filesystem::path out(o.out_dir);
      recorder.Finish(result.episodes.back().episode, result.q);
      TryFigure("reward.png", [&] {
        wf::WriteRewardFigure((out / "reward.png").string(), result.episodes,
                              config.train.return_threshold, result.converged_episode);
      });
      TryFigure("qtable_evolution.png", [&] {
        wf::WriteQTableEvolutionFigure((out / "qtable_evolution.png").string(),
                                       recorder.snapshots(), config.env.actions);
      });
      TryFigure("heatmap.png", [&] {
        wf::WriteHeatmapFigure((out / "heatmap.png").string(), map, recorder.grid());
      });
    }
    int passed = 0;
    for (const auto& t : eval) passed += t.success ? 1 : 0;
    std::printf("%s after %zu episodes (%lld steps, %.3f s, %.0f steps/s)",
                result.converged ? "converged" : "not converged", result.episodes.size(),
                static_cast<long long>(result.total_steps), wall,
                wall > 0 ? static_cast<double>(result.total_steps) / wall : 0.0);
    if (o.eval) std::printf("; eval passed %d/%zu", passed, eval.size());
    std::printf("; wrote %s/\n", o.out_dir.c_str());
    return result.interrupted ? 130 : 0;
  }

  // A sweep: every run depends only on its spec, so any thread count gives the same files.
  std::vector<std::optional<wf::RunRecord>> slots(specs.size());
  std::mutex progress_mutex;
  size_t done = 0;
  wf::ParallelFor(
      specs, o.threads,
      [&](size_t slot, const wf::RunSpec& spec) {
        const auto r0 = Clock::now();
        const wf::TrainResult result = TrainOne(*worlds, spec.config, o.batch, 1, initial, nullptr);
        if (result.interrupted) return;  // unfinished runs leave nothing behind
        const double wall = std::chrono::duration<double>(Clock::now() - r0).count();
        const auto eval =
            o.eval ? eval_set.Evaluate(spec.config, result.q) : std::vector<wf::TaskResult>{};
        char name[32];
        std::snprintf(name, sizeof name, "run-%03d", spec.run);
        const std::string dir = (std::filesystem::path(o.out_dir) / name).string();
        wf::WriteRunFolder(dir, spec.config, map, result, wall, eval, &spec);
        // Read back what was written, so a sweep and a --merge of its shards summarise identical
        // data.
        slots[slot] = wf::ReadRunRecord(dir);
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++done;
        if (show) std::fprintf(stderr, "\rruns done %zu/%zu", done, specs.size());
      },
      &g_stop);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  if (show) std::fputc('\n', stderr);
  std::vector<wf::RunRecord> records;
  for (auto& s : slots) {
    if (s) records.push_back(std::move(*s));
  }
  if (!records.empty()) {
    wf::WriteSweepSummaries(o.out_dir, records, wall, o.threads);
    if (o.figures) WriteCurveFigures(o.out_dir, records, config.train.return_threshold);
  }
  int converged = 0;
  std::int64_t steps = 0;
  for (const auto& r : records) {
    converged += r.converged ? 1 : 0;
    steps += r.total_steps;
  }
  std::printf(
      "%zu/%zu runs finished, %d converged (%lld steps, %.3f s, %.0f steps/s, %d threads); wrote "
      "%s/\n",
      records.size(), specs.size(), converged, static_cast<long long>(steps), wall,
      wall > 0 ? static_cast<double>(steps) / wall : 0.0, o.threads, o.out_dir.c_str());
  return g_stop.load() ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-train", Run, argc, argv); }
