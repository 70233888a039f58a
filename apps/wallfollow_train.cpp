// wallfollow-train: trains wall-following Q-tables, one learner or a sweep of many.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <memory>
#include <thread>
#include <wallfollow/config.hpp>
#include <wallfollow/experiment.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/parallel.hpp>
#include <wallfollow/policy.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/robot_profile.hpp>
#include <wallfollow/run_store.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/world_tally.hpp>

#include "cli.hpp"

namespace wf = wallfollow;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop.store(true); }

constexpr const char* kUsage = R"(Usage: wallfollow-train [options]
       wallfollow-train --merge --out DIR SHARD_DIR...
Trains tabular Q-learning wall followers (the report's Algorithm 1).

One learner (the default) writes to --out: qtable.csv, qtable.npy, policy.json (the table with
its settings), episodes.csv, summary.json, config.yaml, the figures (and eval.json with --eval).
A sweep (--runs N) writes run-000/, run-001/, ... and runs.csv, curve.csv and sweep.json.

Options:
  --preset NAME         the recipe to start from: default (README "Training recipes") or report
                        (the report's experiment, bit for bit) [default]; the defaults shown
                        here are those of the preset given before --help [{PRESET}]
  --robot NAME          robot profile: triton (the report's) or turtlebot3_burger (its radius,
                        LDS-01 LiDAR, speeds, bands, and generated courses scaled to it) [triton]
  --map F               map to train on (wallfollow YAML or ROS map_server YAML); repeat for
                        several, each episode draws one [the robot's: maps/largemaze.yaml]
  --config F            YAML configuration (sections train, env, world, lidar, perception, reward, actions)
  --seed N              master seed; a sweep's runs use N, N+1, ... [{SEED}]
  --max-episodes N      cap on episodes per learner [{MAX_EPISODES}]{BUDGET}
  --spawn MODE          origin | starts | random [{SPAWN}]
  --init-qtable F       start from this Q-table (policy.json, .csv or .npy) instead of zeros;
                        the settings of its policy.json must be this run's
  --out DIR             output folder [results/train]
  --set KEY=VALUE       override one configuration field (repeatable), e.g. --set train.alpha=0.3
  --runs N              a sweep of N independent learners per grid combination
  --resume DIR          continue the sweep in DIR (as --out DIR): finished runs are kept, the
                        others trained; its files end up as an uninterrupted sweep's
  --threads T           threads for a sweep's runs or a learner's batch [all cores]
  --batch-episodes K    run K episodes at a time on copies of the table, applied in order [1]
  --grid KEY=V1,V2,...  sweep a field over values (repeatable; combinations x runs)
  --shard I/N           run only the runs with index % N == I (0-based), for cluster arrays
  --merge               combine the shard folders given as arguments into --out
  --validate-on-map     add the tasks of the --map files to the validation courses (the table
                        is then chosen partly on them; by default it is only scored on them)
  --eval                evaluate each learner's greedy policy on the robot's shipped courses
  --eval-maps F,F,...   maps to evaluate on instead of the shipped courses (implies --eval)
  --eval-suite SPEC     also evaluate on a suite: gen:N[:SEED] or a folder of maps (implies --eval)
  --eval-noisy KEY=VAL  also evaluate the courses with this setting changed, e.g.
                        lidar.noise_stddev=0.02 (repeatable; implies --eval)
  --no-figures          skip the PNG figures (reward, Q-table evolution, heatmap; curve for sweeps)
  --quiet               no progress on stderr
  --progress            the progress line even when stderr is not a terminal
  --list-keys           print every configuration key with its units
  --help, --version
Exit status: 0 trained (converged or not), 2 bad input, 130 interrupted.
)";

struct Options {
  wf::ConfigSources config;
  std::vector<std::string> map_paths, grid, positional, eval_noisy;
  std::string out_dir = "results/train", init_path, eval_maps, eval_suite;
  bool quiet = false, progress = false, eval = false, merge = false, figures = true;
  bool list_keys = false, resume = false, validate_on_map = false, out_given = false;
  bool implicit_map = false;  // no --map: training on maps/largemaze.yaml
  bool trains = false;        // --preset, --robot, --spawn, --threads or --validate-on-map given
  long long runs = 0, batch = 1, shard_index = 0, shard_count = 1;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

// A progress line on a terminal, redrawn in place at most five times a second: episode k / max,
// epsilon, last and best return, what stops the run (the streak toward the convergence window,
// or, with validation, the last check and the kept table), steps/s and an estimate of the time
// left.
class Progress : public wf::TrainHooks {
 public:
  explicit Progress(const wf::TrainConfig& c) : c_(c), t0_(Clock::now()) {}
  void OnEpisode(const wf::EpisodeRecord& r, const wf::QTable&) override {
    steps_ += static_cast<std::uint64_t>(r.steps);
    best_ = std::max(best_, r.episode_return);
    streak_ = r.episode_return > c_.return_threshold ? streak_ + 1 : 0;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - t0_).count();
    const double rate = s > 0 ? static_cast<double>(steps_) / s : 0.0;
    // The run ends at max_episodes or at the step budget, whichever comes first.
    double left = (c_.max_episodes - r.episode - 1) * s / (r.episode + 1);
    if (c_.max_total_steps > 0 && rate > 0) {
      const std::uint64_t rest = c_.max_total_steps > steps_ ? c_.max_total_steps - steps_ : 0;
      left = std::min(left, static_cast<double>(rest) / rate);
    }
    std::fprintf(stderr,
                 "\repisodes %d/%d  eps %.4f  return %.0f (best %.0f)  %s  %.0f steps/s  "
                 "ETA %.0f s   ",
                 r.episode + 1, c_.max_episodes, r.epsilon, r.episode_return, best_,
                 Stopping().c_str(), rate, std::max(0.0, left));
  }
  void OnValidation(const wf::ValidationCheck& check, bool kept) override {
    last_ = {};  // show the new check at once
    ++checks_;
    check_ = check;
    if (kept) kept_ = check;
  }

 private:
  const wf::TrainConfig& c_;
  Clock::time_point t0_, last_{};
  std::uint64_t steps_ = 0;
  double best_ = -1e300;
  int streak_ = 0;
  int checks_ = 0;
  wf::ValidationCheck check_, kept_;

  // What the stopping rule looks at: the streak, or the validation checks.
  std::string Stopping() const {
    if (c_.validation.every <= 0) {
      return "streak " + std::to_string(streak_) + "/" + std::to_string(c_.convergence_window);
    }
    if (checks_ == 0)
      return "validation: first check after episode " + std::to_string(c_.validation.every - 1);
    return "check " + std::to_string(checks_) + ": " + std::to_string(check_.score.passed) + "/" +
           std::to_string(check_.score.total) + " passed, kept " +
           std::to_string(kept_.score.passed) + "/" + std::to_string(kept_.score.total) +
           " (episode " + std::to_string(kept_.episode) + ")";
  }
};

// What a sweep's runs achieved so far: with --eval, how many tables pass every task of the first
// evaluation set (the shipped courses); and how many runs met the stopping rule early (the
// convergence rule, or validation passing validate.patience checks in a row).
std::string SweepOutcome(const wf::SweepResult& r, const wf::TrainConfig& c, bool eval) {
  std::string s;
  if (eval && !r.records.empty() && !r.records.front().eval_detail.empty()) {
    const std::string& set = r.records.front().eval_detail.front().set;
    int passing = 0;
    size_t tasks = 0;
    for (const auto& rec : r.records) {
      bool all = true;
      tasks = 0;
      for (const auto& t : rec.eval_detail) {
        if (t.set != set) continue;
        ++tasks;
        all = all && t.success;
      }
      passing += all ? 1 : 0;
    }
    const std::string name = set.empty() ? "courses" : set;
    // "4 pass the 1 course" (--eval-maps with one task), not "4 pass all 1 courses".
    s = std::to_string(passing) +
        (tasks == 1 && name == "courses" ? " pass the 1 course"
                                         : " pass all " + std::to_string(tasks) + " " + name) +
        ", ";
  }
  if (c.validation.every > 0) return s + std::to_string(r.converged) + " validated early";
  return s + std::to_string(r.converged) + " converged";
}

// Renders figures; a renderer failure is a warning, never a lost training result. A figure that
// cannot be written (a full disk) is an error, exit 1, as in wallfollow-eval.
bool TryFigure(const char* what, const std::function<void()>& draw) {
  try {
    draw();
    return true;
  } catch (const wf::OutputError&) {
    throw;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wallfollow-train: warning: %s not written (%s)\n", what, e.what());
    return false;
  }
}

// curve.png for a sweep of one combination; curve-<k>.png per combination of a grid.
// Removes the learning-curve figures (curve.png, curve-K.png) in `dir` not named in `keep`: an
// earlier sweep or merge's, for combinations these records do not have.
void RemoveOtherCurveFigures(const std::string& dir, const std::vector<std::string>& keep) {
  std::error_code ec;
  std::vector<std::filesystem::path> stale;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool curve =
        name == "curve.png" || (name.rfind("curve-", 0) == 0 && name.size() > 10 &&
                                name.substr(name.size() - 4) == ".png" &&
                                name.find_first_not_of("0123456789", 6) == name.size() - 4);
    if (curve && std::find(keep.begin(), keep.end(), name) == keep.end()) stale.push_back(e.path());
  }
  for (const auto& p : stale) std::filesystem::remove(p, ec);
}

// Drawn into a staging folder and renamed into place together, as a single run's figures are: a
// figure that cannot be drawn or written never leaves an earlier sweep's figure of its name
// beside these summaries (a full disk removes the old ones and exits 1).
void WriteCurveFigures(const std::string& dir, const std::vector<wf::RunRecord>& records,
                       double threshold) {
  const auto groups = wf::GroupByCombo(records);
  const std::filesystem::path stage =
      std::filesystem::path(dir) / (".staging-curves-" + std::to_string(::getpid()));
  std::error_code ec;
  std::filesystem::remove_all(stage, ec);
  wf::CreateFolder(stage.string());
  std::vector<std::string> written, planned;
  try {
    for (size_t k = 0; k < groups.size(); ++k) {
      if (groups[k].empty()) continue;
      const std::string name =
          groups.size() == 1 ? "curve.png" : "curve-" + std::to_string(k) + ".png";
      planned.push_back(name);
      const bool drawn = TryFigure(name.c_str(), [&] {
        wf::WriteCurveFigure((stage / name).string(), wf::LearningCurve(wf::Series(groups[k])),
                             threshold);
      });
      if (drawn) written.push_back(name);
    }
    for (const std::string& name : written) {
      std::filesystem::rename(stage / name, std::filesystem::path(dir) / name);
    }
  } catch (...) {
    std::filesystem::remove_all(stage, ec);
    for (const std::string& name : planned)
      std::filesystem::remove(std::filesystem::path(dir) / name, ec);
    try {
      throw;
    } catch (const wf::OutputError& e) {
      throw wf::ForFinalPath(e, stage.string(), dir);
    }
  }
  std::filesystem::remove_all(stage, ec);
  RemoveOtherCurveFigures(dir, written);
}

void ParseShard(Options& o, const std::string& s) {
  const size_t slash = s.find('/');
  if (slash == std::string::npos) throw wf::InputError("--shard", "expected I/N, got '" + s + "'");
  o.shard_count = wf::cli::ParseInteger("--shard", s.substr(slash + 1), 1, 1000000);
  o.shard_index = wf::cli::ParseInteger("--shard", s.substr(0, slash), 0, o.shard_count - 1);
}

// The preset named on the command line ("default" if none or an unknown one: ResolveConfig
// reports that later).
std::string PresetOf(int argc, char** argv) {
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    std::string name;
    if (a == "--preset" && k + 1 < argc) name = argv[k + 1];
    if (a.rfind("--preset=", 0) == 0) name = a.substr(9);
    for (const auto& p : wf::PresetNames()) {
      if (p == name) return name;
    }
  }
  return "default";
}

// kUsage with the defaults of the preset given on the command line.
std::string Usage(int argc, char** argv) {
  wf::ConfigSources sources;
  sources.preset = PresetOf(argc, argv);
  const wf::Config c = wf::ResolveConfig(sources);
  std::string budget;
  if (c.train.max_total_steps > 0) {
    budget = "; the step budget\n                        train.max_total_steps " +
             std::to_string(c.train.max_total_steps) + " usually ends a run first";
  }
  std::string u = kUsage;
  const std::pair<std::string, std::string> fields[] = {
      {"{PRESET}", sources.preset},
      {"{SEED}", std::to_string(c.train.seed)},
      {"{MAX_EPISODES}", std::to_string(c.train.max_episodes)},
      {"{BUDGET}", budget},
      {"{SPAWN}", wf::SpawnModeName(c.env.spawn)}};
  for (const auto& [key, value] : fields) u.replace(u.find(key), key.size(), value);
  return u;
}

std::optional<Options> ParseOptions(int argc, char** argv) {
  Options o;
  using V = const std::string&;
  const auto eval = [&o](std::string* field) {
    return [&o, field](V v) {
      *field = v;
      o.eval = true;
    };
  };
  // A flag only training reads (a merge refuses it).
  const auto training = [&o](std::function<void(V)> apply) {
    return [&o, apply](V v) {
      apply(v);
      o.trains = true;
    };
  };
  const std::vector<wf::cli::Flag> flags = {
      {"map", true, [&](V v) { o.map_paths.push_back(v); }, true},
      {"preset", true, [&](V v) { o.config.preset = v; }},  // a merge takes it (a wrapper's)
      {"robot", true, training([&](V v) {
         wf::FindRobot(v);
         o.config.robot = v;
       })},
      {"config", true, [&](V v) { o.config.file = v; }},
      {"seed", true, [&](V v) { o.config.seed = wf::cli::ParseSeed("--seed", v); }},
      {"max-episodes", true,
       [&](V v) {
         o.config.max_episodes =
             static_cast<int>(wf::cli::ParseInteger("--max-episodes", v, 1, 100000000));
       }},
      {"spawn", true, training([&](V v) { o.config.spawn = v; })},
      {"set", true, [&](V v) { o.config.sets.push_back(v); }, true},
      {"init-qtable", true, [&](V v) { o.init_path = v; }},
      {"out", true,
       [&](V v) {
         if (o.resume) throw wf::InputError("--out", "either --out or --resume DIR, not both");
         o.out_dir = v;
         o.out_given = true;
       }},
      {"resume", true,
       [&](V v) {
         if (o.out_given)
           throw wf::InputError("--resume", "either --out or --resume DIR, not both");
         o.out_dir = v;
         o.resume = true;
       }},
      {"runs", true, [&](V v) { o.runs = wf::cli::ParseInteger("--runs", v, 1, 1000000); }},
      {"threads", true, training([&](V v) {
         o.threads = static_cast<int>(wf::cli::ParseInteger("--threads", v, 1, 1024));
       })},
      {"batch-episodes", true,
       [&](V v) { o.batch = wf::cli::ParseInteger("--batch-episodes", v, 1, 4096); }},
      {"grid", true, [&](V v) { o.grid.push_back(v); }, true},
      {"shard", true, [&](V v) { ParseShard(o, v); }},
      {"merge", false, [&](V) { o.merge = true; }},
      {"eval", false, [&](V) { o.eval = true; }},
      {"eval-maps", true, eval(&o.eval_maps)},
      {"eval-suite", true, eval(&o.eval_suite)},
      {"eval-noisy", true,
       [&](V v) {
         o.eval_noisy.push_back(v);
         o.eval = true;
       },
       true},
      {"no-figures", false, [&](V) { o.figures = false; }},
      {"quiet", false, [&](V) { o.quiet = true; }},
      {"progress", false, [&](V) { o.progress = true; }},
      {"list-keys", false, [&](V) { o.list_keys = true; }},
      {"validate-on-map", false, training([&](V) { o.validate_on_map = true; })},
  };
  const std::string usage = Usage(argc, argv);
  const auto positional = wf::cli::ParseFlags(argc, argv, "wallfollow-train", usage.c_str(), flags);
  if (!positional) return std::nullopt;
  o.positional = *positional;
  return o;
}

// A merge writes a sweep's summaries: into a single run's folder, or beside run-*/ folders of a
// sweep that is not one of the shards, it would mix two results in one folder.
void RefuseForeignRuns(const Options& o) {
  wf::RefuseOtherKind(o.out_dir, true);
  std::error_code ec;
  for (const std::string& shard : o.positional) {
    if (std::filesystem::equivalent(shard, o.out_dir, ec)) return;
  }
  if (const std::string name = wf::FirstRunFolder(o.out_dir); !name.empty()) {
    throw wf::InputError(o.out_dir,
                         "a folder for the merged summaries, but it holds run folders (" + name +
                             "/) of a sweep not merged; choose another --out");
  }
}

int Merge(const Options& o) {
  const std::vector<wf::RunRecord> records = wf::ReadShards(o.positional);
  // The threshold line of the figures comes from the runs' own configuration.
  wf::Config first;
  const auto first_dir = std::filesystem::path(o.positional.front());
  wf::CreateFolder(o.out_dir);
  const wf::FolderLock lock(o.out_dir);
  RefuseForeignRuns(o);
  wf::WriteSweepSummaries(o.out_dir, records, 0.0, 0);
  if (o.figures) {
    for (const auto& dir : o.positional) {
      const auto cfg =
          std::filesystem::path(dir) / wf::RunFolderName(records.front().run) / "config.yaml";
      if (std::filesystem::exists(cfg)) wf::LoadConfigFile(first, cfg.string());
    }
    WriteCurveFigures(o.out_dir, records, first.train.return_threshold);
  } else {
    RemoveOtherCurveFigures(o.out_dir, {});
  }
  std::printf("merged %zu runs from %zu folders; wrote %s/\n", records.size(), o.positional.size(),
              o.out_dir.c_str());
  return 0;
}

// What a run is evaluated on with --eval: the shipped courses (or --eval-maps) and --eval-suite.
wf::EvaluationSets LoadEvaluation(const Options& o, const wf::Config& config) {
  if (!o.eval) return {};
  std::string courses = o.eval_maps;
  const wf::RobotProfile& robot = wf::FindRobot(o.config.robot.empty() ? "triton" : o.config.robot);
  if (courses.empty()) {
    for (const std::string& c : robot.courses) {
      courses += (courses.empty() ? "" : ",") + wf::cli::ResolveMapPath("maps/" + c + ".yaml");
    }
  }
  return wf::EvaluationSets::Load(courses, wf::ScaledSuiteSpec(o.eval_suite, robot.length_scale),
                                  o.eval_noisy, config);
}

constexpr const char* kRunFigures[] = {"reward.png", "qtable_evolution.png", "heatmap.png"};

// Draws the run's figures into `dir` (the run folder's staging folder); returns the names drawn
// (a renderer failure is a warning and leaves one out).
std::vector<std::string> WriteRunFigures(const std::string& dir, const wf::Config& config,
                                         const wf::Map& map, const wf::TrainResult& result,
                                         wf::FigureRecorder& recorder,
                                         const std::vector<wf::WorldTally>& tallies) {
  const std::filesystem::path out(dir);
  const int kept =
      result.kept_check >= 0 ? result.checks[static_cast<size_t>(result.kept_check)].episode : -1;
  recorder.Finish(result.episodes.back().episode, result.q, kept);
  std::vector<std::string> drawn;
  if (TryFigure("reward.png", [&] {
        wf::WriteRewardFigure((out / "reward.png").string(), result.episodes,
                              config.train.return_threshold, result.converged_episode, tallies,
                              kept);
      })) {
    drawn.emplace_back("reward.png");
  }
  if (TryFigure("qtable_evolution.png", [&] {
        wf::WriteQTableEvolutionFigure((out / "qtable_evolution.png").string(),
                                       recorder.snapshots(), config.env.actions);
      })) {
    drawn.emplace_back("qtable_evolution.png");
  }
  if (TryFigure("heatmap.png", [&] {
        wf::WriteHeatmapFigure((out / "heatmap.png").string(), map, recorder.grid(),
                               wf::HeatmapCaption(tallies));
      })) {
    drawn.emplace_back("heatmap.png");
  }
  return drawn;
}

// How the run ended, in words: converged, validated, or stopped by a budget.
std::string Ending(const wf::TrainResult& r) {
  const std::string n = std::to_string(r.episodes.size()) + " episodes";
  std::string s = r.stop_reason == "converged"         ? "converged after " + n
                  : r.stop_reason == "validated"       ? "validated after " + n
                  : r.stop_reason == "max_total_steps" ? "stopped at the step budget after " + n
                  : r.stop_reason == "interrupted"     ? "interrupted after " + n
                                                       : "not converged after " + n;
  if (r.kept_check >= 0) {
    const auto& k = r.checks[static_cast<size_t>(r.kept_check)];
    s += "; kept the table of episode " + std::to_string(k.episode) + " (" +
         std::to_string(k.score.passed) + "/" + std::to_string(k.score.total) +
         " validation courses)";
  }
  if (r.repair.ran) {
    const size_t n = r.repair.changes.size();
    s += ", repaired in " + std::to_string(n) + (n == 1 ? " state" : " states") + " (" +
         std::to_string(r.repair.passed_before) + " -> " + std::to_string(r.repair.passed_after) +
         "/" + std::to_string(r.repair.cases) + " training courses)";
  }
  return s;
}

// Said once the inputs are known to be good, just before training starts: a map whose random
// spawns crowd into a tiny region, and the course world trained on when no --map is given.
void WarnBeforeTraining(const Options& o, const wf::Config& config,
                        const wf::TrainingWorlds& worlds) {
  for (const std::string& line : wf::WarnTinySpawnRegions(worlds.maps, config.env)) {
    std::fprintf(stderr, "wallfollow-train: warning: %s\n", line.c_str());
  }
  if (!o.implicit_map || o.quiet) return;
  std::fprintf(stderr,
               "wallfollow-train: no --map given: training on %s, the robot's course world\n",
               o.map_paths.front().c_str());
}

// The end line's lines per world, the hint for a map whose tasks the kept table fails (`hint`:
// not for an interrupted run) and the warnings for a map it learned little on.
void PrintWorlds(const Options& o, const std::vector<wf::WorldTally>& tallies,
                 const std::filesystem::path& out, bool hint) {
  for (const std::string& line : wf::DescribeWorlds(tallies)) std::printf("  %s\n", line.c_str());
  if (hint) {
    for (const std::string& line :
         wf::HintFailedTasks(tallies, o.map_paths, (out / "qtable.npy").string(),
                             (out / "eval").string(), o.validate_on_map)) {
      std::printf("  %s\n", line.c_str());
    }
  }
  for (const std::string& line : wf::WarnCollidingWorlds(tallies)) {
    std::fprintf(stderr, "wallfollow-train: warning: %s\n", line.c_str());
  }
}

int TrainSingle(const Options& o, const wf::Config& config, const wf::TrainingWorlds& worlds,
                const wf::EvaluationSets& eval, const wf::QTable* initial, bool show) {
  WarnBeforeTraining(o, config, worlds);
  const wf::Map& map = worlds.maps.map(0);
  Progress progress(config.train);
  wf::FigureRecorder recorder(map);
  wf::HookList hooks;
  if (show) hooks.Add(&progress);
  if (o.figures) hooks.Add(&recorder);
  wf::TrainOptions options;
  options.initial = initial;
  options.hooks = hooks.empty() ? nullptr : &hooks;
  options.stop = &g_stop;
  const auto t0 = Clock::now();
  const wf::TrainResult result =
      wf::TrainOn(worlds, config.env, config.train, static_cast<int>(o.batch), o.threads, options);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  if (show) std::fputc('\n', stderr);
  if (result.interrupted && result.episodes.empty()) {
    // Nothing learned: an earlier run's files in the folder stay as they were.
    std::fprintf(stderr,
                 "wallfollow-train: interrupted before the first episode; nothing written\n");
    return 130;
  }
  // An interrupted run never replaces a complete one: its files go beside it, in interrupted/.
  const std::filesystem::path out = result.interrupted && wf::HoldsCompleteRun(o.out_dir)
                                        ? std::filesystem::path(o.out_dir) / "interrupted"
                                        : std::filesystem::path(o.out_dir);
  // Ctrl-C skips the evaluation of a cut-short table and ends one in progress after its task;
  // an incomplete evaluation is not written.
  std::vector<wf::TaskResult> results;
  if (o.eval && !result.interrupted) results = eval.Evaluate(config, result.q, &g_stop);
  const bool eval_cut = o.eval && !result.interrupted && g_stop.load();
  if (eval_cut) results.clear();
  std::vector<wf::WorldTally> tallies = wf::TallyWorlds(worlds, result.episodes);
  wf::ScoreMapTasks(tallies, worlds, config.env, result.q);
  // The figures are drawn into the run's staging folder and moved in with its other files: a
  // figure that cannot be written (a full disk) leaves the folder as it was.
  std::vector<std::string> drawn;
  wf::WriteRunFolder(out.string(), config, map, result, wall, results, nullptr, tallies,
                     [&](const std::string& stage) {
                       if (o.figures && !result.episodes.empty()) {
                         drawn = WriteRunFigures(stage, config, map, result, recorder, tallies);
                       }
                     });
  // Files of an earlier run that this one did not write again would mix two runs: removed once
  // the new ones are in place, never before.
  std::vector<std::string> stale;
  if (results.empty()) stale.emplace_back("eval.json");
  for (const char* f : kRunFigures) {
    if (std::find(drawn.begin(), drawn.end(), f) == drawn.end()) stale.emplace_back(f);
  }
  for (const std::string& f : stale) std::filesystem::remove(out / f);
  if (!result.interrupted) std::filesystem::remove_all(out / "interrupted");
  int passed = 0;
  for (const auto& t : results) passed += t.success ? 1 : 0;
  std::printf("%s (%lld steps, %.3f s, %.0f steps/s)", Ending(result).c_str(),
              static_cast<long long>(result.total_steps), wall,
              wall > 0 ? static_cast<double>(result.total_steps) / wall : 0.0);
  if (!results.empty()) std::printf("; eval passed %d/%zu", passed, results.size());
  std::printf("; wrote %s/\n", out.string().c_str());
  PrintWorlds(o, tallies, out, !result.interrupted);
  if (eval_cut) {
    std::fprintf(stderr,
                 "wallfollow-train: interrupted during the evaluation; the trained "
                 "table is written, eval.json is not\n");
  } else if (out != std::filesystem::path(o.out_dir)) {
    std::fprintf(stderr,
                 "wallfollow-train: interrupted; %s holds a complete earlier run, kept; "
                 "this run's files are in %s/\n",
                 o.out_dir.c_str(), out.string().c_str());
  }
  return result.interrupted || g_stop.load() ? 130 : 0;
}

// The runs of this shard of the sweep, planned (and so the --grid checked) before any output.
std::vector<wf::RunSpec> PlanShard(const Options& o, const wf::Config& config) {
  std::vector<wf::RunSpec> specs;
  for (auto& s : wf::PlanSweep(config, o.grid, static_cast<int>(o.runs))) {
    if (s.run % o.shard_count == o.shard_index) specs.push_back(std::move(s));
  }
  return specs;
}

int Sweep(const Options& o, const wf::Config& config, const wf::TrainingWorlds& worlds,
          const wf::EvaluationSets& eval, const wf::QTable* initial,
          const std::vector<wf::RunSpec>& specs, bool show) {
  WarnBeforeTraining(o, config, worlds);
  wf::SweepSetup setup;
  setup.worlds = &worlds;
  setup.eval = o.eval ? &eval : nullptr;
  setup.initial = initial;
  setup.batch = static_cast<int>(o.batch);
  setup.threads = o.threads;
  setup.out_dir = o.out_dir;
  setup.resume = o.resume;
  setup.stop = &g_stop;
  if (show) {
    setup.on_run = [&](const wf::SweepResult& p) {
      const double rate =
          p.wall_time_s > 0 ? static_cast<double>(p.total_steps) / p.wall_time_s : 0;
      const double eta = p.wall_time_s / static_cast<double>(p.records.size()) *
                         static_cast<double>(p.planned - p.records.size());
      std::fprintf(stderr, "\rruns %zu/%zu  %s  %.0f steps/s  ETA %.0f s   ", p.records.size(),
                   p.planned, SweepOutcome(p, config.train, o.eval).c_str(), rate, eta);
    };
  }
  const wf::SweepResult r = wf::RunSweep(specs, setup);
  if (show) std::fputc('\n', stderr);
  if (!r.records.empty() && o.figures) {
    WriteCurveFigures(o.out_dir, r.records, config.train.return_threshold);
  }
  std::printf(
      "%zu/%zu runs finished, %s (%lld steps, %.3f s, %.0f steps/s, %d threads); wrote "
      "%s/\n",
      r.records.size(), specs.size(), SweepOutcome(r, config.train, o.eval).c_str(),
      static_cast<long long>(r.total_steps), r.wall_time_s,
      r.wall_time_s > 0 ? static_cast<double>(r.total_steps) / r.wall_time_s : 0.0, o.threads,
      o.out_dir.c_str());
  return g_stop.load() ? 130 : 0;
}

void ListKeys() {
  for (const auto& f : wf::ConfigFields()) {
    std::printf("%-28s %-22s %s\n", f.key.c_str(), f.default_value.c_str(), f.units.c_str());
  }
}

// Yaws beyond +-2 pi in a map's starts and tasks were probably typed in degrees.
void WarnDegrees(const wf::Map& map) {
  for (size_t k = 0; k < map.starts.size(); ++k) {
    wf::cli::WarnDegrees("wallfollow-train", map.source + ": starts[" + std::to_string(k) + "]",
                         map.starts[k].yaw);
  }
  for (const wf::Task& t : map.tasks) {
    wf::cli::WarnDegrees("wallfollow-train", map.source + ": task " + t.name, t.start.yaw);
  }
}

// --validate-on-map: the tasks of every --map join the validation courses.
void ValidateOnMaps(wf::TrainingWorlds& worlds, const wf::Config& config) {
  if (config.train.validation.every <= 0) {
    throw wf::InputError("--validate-on-map",
                         "validation on (validate.every > 0, as in the default preset)");
  }
  bool any = false;
  for (size_t k = 0; k < worlds.maps.size(); ++k) {
    if (worlds.maps.map(k).tasks.empty()) continue;
    worlds.validation.Add(worlds.maps.map(k), config.index);
    any = true;
  }
  if (!any) throw wf::InputError("--validate-on-map", "a --map with tasks:");
}

// A map that the run's own files would replace (--map DIR/summary.json --out DIR destroyed the
// map). Its --config (config.yaml, rewritten as the resolved configuration) and --init-qtable (a
// table trained further in its own folder) may be there.
void RefuseMapsAmongOutputs(const Options& o) {
  std::vector<std::pair<std::string, std::string>> outputs;
  for (const char* f :
       {"qtable.csv", "qtable.npy", "policy.json", "episodes.csv", "summary.json", "config.yaml",
        "eval.json", "run.json", "reward.png", "qtable_evolution.png", "heatmap.png", "runs.csv",
        "curve.csv", "sweep.json", "curve.png"}) {
    outputs.emplace_back("--out", (std::filesystem::path(o.out_dir) / f).string());
  }
  std::vector<std::string> paths = o.map_paths;
  for (const std::string& p : wf::Split(o.eval_maps, ',')) paths.push_back(wf::Trim(p));
  const std::vector<std::string> maps = wf::cli::MapFiles(paths);  // with their images
  for (const auto& [flag, out] : outputs) {
    for (const std::string& m : maps) {
      if (!m.empty() && wf::cli::SameFile(out, m)) {
        throw wf::InputError(
            "--map", m + ": a map or map image outside the files the run writes into " + o.out_dir +
                         " (it would be overwritten)");
      }
    }
  }
}

// The table --init-qtable starts from: policy.json, or a table with the policy.json beside it,
// whose settings must be this run's (a TurtleBot3 table's rows mean other distances); a bare
// table is taken as it is.
wf::QTable InitialTable(const std::string& path, const wf::Config& config) {
  const bool json = path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
  const std::string policy_path = json ? path : wf::PolicyBeside(path);
  if (policy_path.empty()) return wf::LoadQTable(path, config.env.actions);
  const wf::Policy policy = wf::LoadPolicy(policy_path);
  wf::CheckPolicyMatches(policy, config, "this run trains with");
  return json ? policy.q : wf::LoadQTable(path, config.env.actions);
}

// The --map worlds and train.suite's courses, with the maps' warnings and import lines.
std::unique_ptr<wf::TrainingWorlds> LoadWorlds(Options& o, const wf::Config& config) {
  if (o.map_paths.empty()) {
    o.map_paths.push_back(
        "maps/" + wf::FindRobot(o.config.robot.empty() ? "triton" : o.config.robot).map + ".yaml");
  }
  for (auto& p : o.map_paths) p = wf::cli::ResolveMapPath(p);
  RefuseMapsAmongOutputs(o);
  std::unique_ptr<wf::TrainingWorlds> worlds;
  try {
    worlds = wf::PrepareTraining(o.map_paths, config.train, config.index);
  } catch (const wf::InputError& e) {
    // train.suite (a folder or a list of maps) is read only now: a bad one is named by its line
    // of the --config file that gave it.
    if (e.where() != "train.suite") throw;
    throw wf::NamedByConfigFile(o.config, e);
  }
  for (size_t k = 0; k < worlds->maps.size(); ++k) WarnDegrees(worlds->maps.map(k));
  if (o.validate_on_map) ValidateOnMaps(*worlds, config);
  for (size_t k = 0; k < worlds->maps.size() && !o.quiet; ++k) {
    const std::string line = wf::ImportLine(worlds->maps.map(k));
    if (!line.empty()) std::fprintf(stderr, "%s\n", line.c_str());
  }
  return worlds;
}

int Run(int argc, char** argv) {
  const std::optional<Options> parsed = ParseOptions(argc, argv);
  if (!parsed) return 0;
  Options o = *parsed;
  if (o.list_keys) return ListKeys(), 0;
  if (o.merge) {
    // Merging trains nothing: a training flag would be ignored, so it is refused.
    if (o.runs > 0 || !o.grid.empty() || !o.map_paths.empty() || !o.config.sets.empty() ||
        o.config.seed || o.config.max_episodes || !o.config.file.empty() || o.eval || o.resume ||
        o.shard_count > 1 || !o.init_path.empty() || o.batch > 1 || o.trains) {
      throw wf::InputError("--merge",
                           "only --out, --no-figures and the shard folders (training "
                           "flags such as --runs, --grid, --set, --eval are the "
                           "shards' own)");
    }
    return Merge(o);
  }
  // Which one did the user mean? --progress drew the line that --quiet asked to leave out.
  if (o.quiet && o.progress) throw wf::InputError("--progress", "either --quiet or --progress");
  if (!o.positional.empty()) {
    throw wf::InputError(o.positional[0], "unexpected argument (see --help)");
  }
  // More threads than can run sooner are not started (wf::UsableThreads): said once, and the
  // number used is the one recorded.
  if (const int usable = wf::UsableThreads(o.threads); usable < o.threads) {
    if (!o.quiet) {
      std::fprintf(stderr,
                   "wallfollow-train: --threads %d: using %d (twice this machine's hardware "
                   "threads, at least 4)\n",
                   o.threads, usable);
    }
    o.threads = usable;
  }
  if (o.runs == 0 && (!o.grid.empty() || o.shard_count > 1 || o.resume)) {
    throw wf::InputError(o.resume         ? "--resume"
                         : o.grid.empty() ? "--shard"
                                          : "--grid",
                         "goes with --runs N");
  }
  // A typo would otherwise start a fresh sweep in a new folder without a word.
  if (std::error_code ec; o.resume && !std::filesystem::is_directory(o.out_dir, ec)) {
    throw wf::InputError("--resume", "the folder of a sweep to continue, but " + o.out_dir +
                                         (std::filesystem::exists(o.out_dir, ec)
                                              ? " is not a folder"
                                              : " does not exist (to start a sweep there, give "
                                                "--out " +
                                                    o.out_dir + ")"));
  }
  const wf::Config config = wf::ResolveConfig(o.config);
  // A bad --grid is refused before any work and before the output folder exists (it was left
  // behind, empty).
  const std::vector<wf::RunSpec> specs =
      o.runs > 0 ? PlanShard(o, config) : std::vector<wf::RunSpec>{};
  const bool implicit_map = o.map_paths.empty();
  const auto worlds = LoadWorlds(o, config);
  const wf::QTable table = o.init_path.empty() ? wf::QTable{} : InitialTable(o.init_path, config);
  const wf::EvaluationSets eval = LoadEvaluation(o, config);
  // Fail on a map that cannot spawn before any output exists.
  for (size_t k = 0; k < worlds->maps.size(); ++k) {
    wf::Env probe(worlds->maps.index(k), config.env);
    wf::Rng rng(0);
    probe.Reset(rng);
  }
  wf::CreateFolder(o.out_dir);
  const wf::FolderLock lock(o.out_dir);
  if (o.runs == 0) wf::RefuseOtherKind(o.out_dir, false);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGHUP, OnSignal);
  const bool show = !o.quiet && (o.progress || isatty(STDERR_FILENO));
  o.implicit_map = implicit_map;
  const wf::QTable* initial = o.init_path.empty() ? nullptr : &table;
  return o.runs > 0 ? Sweep(o, config, *worlds, eval, initial, specs, show)
                    : TrainSingle(o, config, *worlds, eval, initial, show);
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-train", Run, argc, argv); }
