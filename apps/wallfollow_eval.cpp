// wallfollow-eval: runs a Q-table's greedy policy on a map's tasks and reports success.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <wallfollow/config.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/wall_index.hpp>

#include "cli.hpp"

namespace wf = wallfollow;

namespace {

constexpr const char* kUsage = R"(Usage: wallfollow-eval --qtable F --map F [options]
       wallfollow-eval --qtable F --suite SPEC [options]
Runs the greedy policy (epsilon = 0) of a Q-table on each task of a map, or on a whole suite of
courses (a scorecard per course family), prints a table and optionally writes JSON.

Options:
  --qtable F         Q-table (.csv or .npy), required unless --controller pd
  --controller pd    evaluate the classical PD wall follower instead of a Q-table
  --map F            map with tasks (wallfollow YAML or ROS map_server YAML)
  --suite SPEC       gen:N[:SEED] (N generated courses, seeds SEED.. [900000]), a folder of maps,
                     or F,F,...: pass rates per course and per family
  --task NAME        evaluate only this task of the map
  --start X,Y,YAW    a task of your own (meters, radians) ...
  --goal X,Y,R       ... its goal circle (meters) ...
  --time-limit S     ... and its time limit (simulated seconds) [60]
  --config F         configuration; default: config.yaml beside the Q-table, if present
  --set KEY=VALUE    override one configuration field (repeatable)
  --seed N           seeds the range noise, if enabled [0]
  --json F           write the results as JSON to F
  --out DIR          write eval_<task>.png (walls, start, goal, trajectory) into DIR
  --help, --version
Exit status: 0 when it ran (whatever the outcome), 2 bad input.
)";

// A whole suite: one line per family and the overall pass rate.
int RunSuite(const std::string& spec, const wf::Config& config, const wf::Controller& controller,
             long long seed, const std::string& json_path) {
  const wf::Suite suite = wf::Suite::Load(spec, "--suite", config.index);
  const auto results =
      wf::EvaluateSuite(suite, config.env, controller, static_cast<std::uint64_t>(seed));
  const wf::Scorecard s = wf::Score(results);
  std::printf("%-16s %7s %7s\n", "family", "passed", "rate");
  for (const auto& [name, c] : s.families) {
    std::printf("%-16s %3d/%-3d %7.2f\n", name.c_str(), c.passed, c.total, c.rate());
  }
  std::printf(
      "passed %d/%d (%.1f %%), worst family %s, %d collisions (%.2f per 10k steps), "
      "mean |distance error| %.3f m\n",
      s.all.passed, s.all.total, 100.0 * s.all.rate(), s.worst_family.c_str(), s.collisions,
      s.collisions_per_10k_steps(), s.mean_abs_distance_error_m);
  if (!json_path.empty()) wf::WriteFileAtomic(json_path, wf::EvalJson(results, true));
  return 0;
}

int Run(int argc, char** argv) {
  std::string qtable_path, map_path, task_name, config_path, json_path, out_dir;
  std::string start_text, goal_text, suite_spec, controller_name;
  double time_limit = 60.0;
  bool time_limit_given = false;
  long long seed = 0;
  std::vector<std::string> sets;
  const option options[] = {{"qtable", required_argument, nullptr, 'q'},
                            {"map", required_argument, nullptr, 'm'},
                            {"task", required_argument, nullptr, 't'},
                            {"start", required_argument, nullptr, 'a'},
                            {"goal", required_argument, nullptr, 'g'},
                            {"time-limit", required_argument, nullptr, 'l'},
                            {"config", required_argument, nullptr, 'c'},
                            {"set", required_argument, nullptr, 'S'},
                            {"seed", required_argument, nullptr, 's'},
                            {"json", required_argument, nullptr, 'j'},
                            {"out", required_argument, nullptr, 'o'},
                            {"help", no_argument, nullptr, 'h'},
                            {"version", no_argument, nullptr, 'V'},
                            {"suite", required_argument, nullptr, 'u'},
                            {"controller", required_argument, nullptr, 'C'},
                            {nullptr, 0, nullptr, 0}};
  opterr = 0;
  int opt;
  while ((opt = getopt_long(argc, argv, "", options, nullptr)) != -1) {
    switch (opt) {
      case 'q':
        qtable_path = optarg;
        break;
      case 'm':
        map_path = optarg;
        break;
      case 'u':
        suite_spec = optarg;
        break;
      case 'C':
        controller_name = optarg;
        if (controller_name != "pd") throw wf::InputError("--controller", "pd");
        break;
      case 't':
        task_name = optarg;
        break;
      case 'a':
        start_text = optarg;
        break;
      case 'g':
        goal_text = optarg;
        break;
      case 'l': {
        time_limit = wf::cli::ParseNumbers("--time-limit", optarg, 1, "a number of seconds")[0];
        if (!(time_limit > 0) || time_limit > 1e6) {
          throw wf::InputError("--time-limit", "expected seconds in (0, 1e6]");
        }
        time_limit_given = true;
        break;
      }
      case 'c':
        config_path = optarg;
        break;
      case 'S':
        sets.emplace_back(optarg);
        break;
      case 's':
        seed = wf::cli::ParseInteger("--seed", optarg, 0, INT64_MAX);
        break;
      case 'j':
        json_path = optarg;
        break;
      case 'o':
        out_dir = optarg;
        break;
      default:
        wf::cli::CommonOption(opt, "wallfollow-eval", kUsage, argv);
        return 0;
    }
  }
  if (optind < argc) throw wf::InputError(argv[optind], "unexpected argument (see --help)");
  if (qtable_path.empty() == controller_name.empty()) {
    throw wf::InputError("--qtable", "a Q-table file, or --controller pd (one of them)");
  }
  if (map_path.empty() == suite_spec.empty()) {
    throw wf::InputError("--map", "a map file, or --suite SPEC (one of them)");
  }
  if (!suite_spec.empty()) {
    if (!start_text.empty() || !task_name.empty() || !out_dir.empty()) {
      throw wf::InputError("--suite", "no --task, --start, --goal or --out with a suite");
    }
  }
  if (start_text.empty() != goal_text.empty()) {
    throw wf::InputError(start_text.empty() ? "--start" : "--goal", "--start and --goal together");
  }
  if (!start_text.empty() && !task_name.empty()) {
    throw wf::InputError("--task", "either --task or --start/--goal, not both");
  }
  if (time_limit_given && start_text.empty()) {
    throw wf::InputError("--time-limit", "goes with --start/--goal");
  }

  wf::Config config;
  if (config_path.empty() && !qtable_path.empty()) {
    const auto beside = std::filesystem::path(qtable_path).parent_path() / "config.yaml";
    if (std::filesystem::exists(beside)) {
      config_path = beside.string();
      std::printf("config: %s\n", config_path.c_str());
    }
  }
  if (!config_path.empty()) wf::LoadConfigFile(config, config_path);
  for (const auto& s : sets) wf::ApplySetting(config, s);
  wf::ValidateConfig(config);

  const wf::QTable q = qtable_path.empty() ? wf::QTable{} : wf::LoadQTable(qtable_path);
  const wf::PdConfig pd;
  const wf::Controller controller =
      qtable_path.empty()
          ? wf::Controller([&pd](const wf::Observation& o) { return wf::PdWallFollower(pd, o); })
          : wf::GreedyController(q, config.env.actions);
  if (!suite_spec.empty()) return RunSuite(suite_spec, config, controller, seed, json_path);
  const wf::Map map = wf::LoadMap(wf::cli::ResolveMapPath(map_path));
  std::vector<wf::Task> tasks;
  if (!start_text.empty()) {
    const auto s = wf::cli::ParseNumbers("--start", start_text, 3, "X,Y,YAW");
    const auto g = wf::cli::ParseNumbers("--goal", goal_text, 3, "X,Y,R");
    if (!(g[2] > 0)) throw wf::InputError("--goal", "a positive radius");
    wf::Task t;
    t.name = "custom";
    t.start = {s[0], s[1], s[2]};
    t.goal = {{g[0], g[1]}, g[2]};
    t.time_limit = time_limit;
    if (wf::ClearanceBruteForce(map, {t.start.x, t.start.y}) <= 0.0) {
      throw wf::InputError("--start",
                           "a pose in free space, but it is inside a wall of " + map.source);
    }
    tasks.push_back(t);
  } else {
    for (const auto& t : map.tasks) {
      if (task_name.empty() || t.name == task_name) tasks.push_back(t);
    }
    if (tasks.empty()) {
      std::string names;
      for (const auto& t : map.tasks) names += (names.empty() ? "" : ", ") + t.name;
      throw wf::InputError(task_name.empty() ? map.source : "--task",
                           task_name.empty() ? "tasks: at least one task (or use --start/--goal)"
                                             : "one of the map's tasks: " + names);
    }
  }

  const wf::WallIndex index(map);
  wf::Env env(index, config.env);
  std::vector<wf::TaskResult> results;
  for (size_t k = 0; k < tasks.size(); ++k) {
    results.push_back(wf::EvaluateTask(env, controller, tasks[k],
                                       wf::DeriveSeed(static_cast<std::uint64_t>(seed), k)));
  }

  std::printf("%-16s %-8s %6s %9s %10s %9s %6s\n", "task", "result", "steps", "sim_s", "dist_m",
              "err_m", "good");
  int passed = 0;
  for (const auto& r : results) {
    passed += r.success ? 1 : 0;
    const char* verdict = r.success ? "PASS" : (r.collided ? "COLLIDE" : "TIMEOUT");
    std::printf("%-16s %-8s %6d %9.1f %10.2f %9.3f %6.2f\n", r.name.c_str(), verdict, r.steps,
                r.sim_time_s, r.distance_m, r.mean_abs_distance_error_m, r.good_fraction);
  }
  std::printf("passed %d/%zu\n", passed, results.size());
  if (!json_path.empty()) wf::WriteFileAtomic(json_path, wf::EvalJson(results));
  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw wf::InputError(out_dir, "a folder that can be created (" + ec.message() + ")");
    for (size_t k = 0; k < results.size(); ++k) {
      const std::string path =
          (std::filesystem::path(out_dir) / ("eval_" + tasks[k].name + ".png")).string();
      try {
        wf::WriteTrajectoryFigure(path, map, tasks[k], results[k]);
      } catch (const wf::InputError&) {
        throw;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "wallfollow-eval: warning: %s not written (%s)\n", path.c_str(),
                     e.what());
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-eval", Run, argc, argv); }
