// wallfollow-eval: runs a Q-table's greedy policy (or the PD reference) on a map's tasks or a
// suite.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <new>
#include <utility>
#include <wallfollow/config.hpp>
#include <wallfollow/controller.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/figures.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/policy.hpp>
#include <wallfollow/robot_profile.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/task_check.hpp>
#include <wallfollow/text.hpp>
#include <wallfollow/wall_index.hpp>

#include "cli.hpp"

namespace wf = wallfollow;

namespace {

constexpr const char* kUsage = R"(Usage: wallfollow-eval --qtable F --map F [options]
       wallfollow-eval --qtable F --suite SPEC [options]
Runs the greedy policy (epsilon = 0) of a Q-table on each task of a map, or on a whole suite of
courses (a scorecard per course family), prints a table and optionally writes JSON.

Options:
  --qtable F         policy.json (a table with the settings it was trained with), or a table
                     (.csv or .npy) whose settings come from policy.json beside it, else
                     config.yaml beside it, else the report preset (with a warning); required
                     unless --controller pd
  --controller pd    evaluate the classical PD wall follower instead of a Q-table
  --map F            map with tasks (wallfollow YAML or ROS map_server YAML)
  --suite SPEC       gen:N[:SEED[:SCALE]] (N generated courses, seeds SEED.. [900000], scaled for
                     the robot), a folder of maps, or F,F,...: pass rates per course and family
  --task NAME        evaluate only this task of the map
  --start X,Y,YAW    a task of your own (meters, radians) ...
  --goal X,Y,R       ... its goal circle (meters) ...
  --time-limit S     ... and its time limit (simulated seconds) [60]
  --robot NAME       robot profile: triton (the report's) or turtlebot3_burger [triton]
  --config F         configuration; default: config.yaml beside the Q-table, if present
  --set KEY=VALUE    override one configuration field (repeatable)
  --seed N           seeds the range noise, if enabled [0]
  --json F           write the results as JSON to F (with a Q-table, each task also holds the
                     PD controller's outcome, mean speed and time to goal on it)
  --out DIR          write eval_<task>.png (walls, start, goal, trajectory) into DIR
  --log F            write every step as CSV to F: task, step, time, pose, sector minima, the
                     fitted wall angle, state, the command of the step that led there (the one
                     chosen in a row's state is on the next row; 0 on step 0), its reward and
                     the ranges of every beam (the reference vectors of the Python encoder)
  --animate          with --out, also eval_<task>.gif: the run animated, with the robot, its
                     LiDAR beams, its state and its command (every second step, at most
                     1,000 frames)
  --help, --version
Settings of the table's policy that --robot, --config or --set contradict are refused.
Exit status: 0 when it ran (whatever the outcome), 2 bad input.
)";

struct Options {
  std::string qtable_path, map_path, task_name, config_path, json_path, out_dir;
  std::string start_text, goal_text, suite_spec, controller_name, log_path, robot;
  double time_limit = 60.0;  // seconds, for --start/--goal
  bool time_limit_given = false, animate = false;
  std::uint64_t seed = 0;
  std::vector<std::string> sets;
};

std::optional<Options> ParseOptions(int argc, char** argv) {
  Options o;
  using V = const std::string&;
  const std::vector<wf::cli::Flag> flags = {
      {"qtable", true, [&](V v) { o.qtable_path = v; }},
      {"controller", true,
       [&](V v) {
         if (v != "pd")
           throw wf::InputError(
               "--controller",
               "expected pd (the PD wall follower; a table goes with --qtable), got '" + v + "'");
         o.controller_name = v;
       }},
      {"map", true, [&](V v) { o.map_path = v; }},
      {"suite", true, [&](V v) { o.suite_spec = v; }},
      {"task", true, [&](V v) { o.task_name = v; }},
      // Parsed at once: an empty value would otherwise read as "not given".
      {"start", true,
       [&](V v) {
         wf::cli::ParseNumbers("--start", v, 3, "X,Y,YAW");
         o.start_text = v;
       }},
      {"goal", true,
       [&](V v) {
         wf::cli::ParseNumbers("--goal", v, 3, "X,Y,R");
         o.goal_text = v;
       }},
      {"time-limit", true,
       [&](V v) {
         o.time_limit = wf::cli::ParseNumbers("--time-limit", v, 1, "a number of seconds")[0];
         if (!(o.time_limit > 0) || o.time_limit > 1e6) {
           throw wf::InputError("--time-limit", "expected seconds in (0, 1e6]");
         }
         o.time_limit_given = true;
       }},
      {"config", true, [&](V v) { o.config_path = v; }},
      {"robot", true,
       [&](V v) {
         wf::FindRobot(v);
         o.robot = v;
       }},
      {"set", true, [&](V v) { o.sets.push_back(v); }, true},
      {"seed", true, [&](V v) { o.seed = wf::cli::ParseSeed("--seed", v); }},
      {"json", true, [&](V v) { o.json_path = v; }},
      {"out", true, [&](V v) { o.out_dir = v; }},
      {"animate", false, [&](V) { o.animate = true; }},
      {"log", true, [&](V v) { o.log_path = v; }},
  };
  const auto positional = wf::cli::ParseFlags(argc, argv, "wallfollow-eval", kUsage, flags);
  if (!positional) return std::nullopt;
  if (!positional->empty()) {
    throw wf::InputError(positional->front(), "unexpected argument (see --help)");
  }
  return o;
}

// The files the evaluation reads: the table, the configuration, the maps with their images (and
// those of a suite folder or list), and the settings beside the table. No output may be one
// (--json onto one of them destroyed it).
std::vector<std::string> Inputs(const Options& o) {
  std::vector<std::string> inputs = {o.qtable_path, o.config_path};
  std::vector<std::string> maps = {o.map_path};
  if (!o.suite_spec.empty() && o.suite_spec.rfind("gen:", 0) != 0 &&
      o.suite_spec.rfind("bld:", 0) != 0) {
    std::error_code ec;
    if (std::filesystem::is_directory(o.suite_spec, ec)) {
      // Every file of the folder is an input; only its YAML files are read for their images (a
      // folder of large PGMs is not read twice).
      for (const auto& e : std::filesystem::directory_iterator(o.suite_spec, ec)) {
        const std::string ext = e.path().extension().string();
        (ext == ".yaml" || ext == ".yml" ? maps : inputs).push_back(e.path().string());
      }
    } else {
      for (const std::string& p : wf::Split(o.suite_spec, ',')) maps.push_back(wf::Trim(p));
    }
  }
  for (std::string& f : wf::cli::MapFiles(maps)) inputs.push_back(std::move(f));
  if (!o.qtable_path.empty()) {
    const auto dir = std::filesystem::path(o.qtable_path).parent_path();
    inputs.push_back((dir / "config.yaml").string());
    inputs.push_back((dir / wf::kPolicyFileName).string());
  }
  return inputs;
}

void CheckOptions(const Options& o) {
  if (o.qtable_path.empty() == o.controller_name.empty()) {
    throw wf::InputError("--qtable", "a Q-table file, or --controller pd (one of them)");
  }
  if (o.map_path.empty() == o.suite_spec.empty()) {
    throw wf::InputError("--map", "a map file, or --suite SPEC (one of them)");
  }
  // A suite's runs are not logged: --log with --suite wrote nothing, exit 0.
  if (!o.suite_spec.empty() && (!o.start_text.empty() || !o.task_name.empty() ||
                                !o.out_dir.empty() || !o.log_path.empty())) {
    throw wf::InputError("--suite", "no --task, --start, --goal, --out or --log with a suite");
  }
  if (o.start_text.empty() != o.goal_text.empty()) {
    throw wf::InputError(o.start_text.empty() ? "--start" : "--goal",
                         o.start_text.empty() ? "missing: --start goes with --goal X,Y,R"
                                              : "missing: --goal goes with --start X,Y,YAW");
  }
  if (!o.start_text.empty() && !o.task_name.empty()) {
    throw wf::InputError("--task", "either --task or --start/--goal, not both");
  }
  if (o.animate && o.out_dir.empty()) throw wf::InputError("--animate", "goes with --out DIR");
  if (o.time_limit_given && o.start_text.empty()) {
    throw wf::InputError("--time-limit", "goes with --start/--goal");
  }
  wf::cli::RefuseOverwritingInputs({{"--json", o.json_path}, {"--log", o.log_path}}, Inputs(o));
  // --out is the folder of the figures: a --json or --log of its path failed after every task,
  // the folder made in the file's place (exit 1).
  const std::pair<const char*, std::string> files[] = {{"--json", o.json_path},
                                                       {"--log", o.log_path}};
  for (const auto& [flag, path] : files) {
    if (!path.empty() && !o.out_dir.empty() && wf::cli::SameFile(path, o.out_dir)) {
      throw wf::InputError(flag, std::string("a file other than the --out folder ") + o.out_dir);
    }
  }
}

// A figure of --out onto an input or another output (eval_<task>.png onto the map's own image of
// that name replaced it), known once the tasks are: before the folder is made or any task runs.
void RefuseFiguresOntoFiles(const Options& o, const std::vector<wf::Task>& tasks) {
  if (o.out_dir.empty()) return;
  std::vector<std::string> files = Inputs(o);
  files.push_back(o.json_path);
  files.push_back(o.log_path);
  for (const wf::Task& t : tasks) {
    for (const char* ext : {".png", ".gif"}) {
      if (std::string(ext) == ".gif" && !o.animate) continue;
      const std::string figure =
          (std::filesystem::path(o.out_dir) / ("eval_" + t.name + ext)).string();
      for (const std::string& f : files) {
        if (!f.empty() && wf::cli::SameFile(figure, f)) {
          throw wf::InputError("--out", "a folder whose figure " + figure + " is not the file " +
                                            f + " (it would be overwritten)");
        }
      }
    }
  }
}

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// Applies the policy's settings to `config`; `sources` without the config.yaml found beside the
// table are the user's own, which may not contradict them.
void ApplyPolicyOf(const wf::Policy& policy, const wf::ConfigSources& sources,
                   const std::string& config_path, wf::Config& config) {
  wf::ConfigSources explicit_only = sources;
  explicit_only.file = config_path;
  wf::Config user = wf::ResolveConfig(explicit_only);
  wf::ApplyPolicy(policy, user, wf::GivenConfigKeys(explicit_only));
  wf::ApplyPolicy(policy, config, {});
}

// The configuration: --robot, --config (else config.yaml beside the table) and --set over the
// report preset; then the settings of the table's policy (policy.json given, or beside the
// table). What was found beside the table is said on the first line, unless --config is given.
// Fills `q` with the table.
wf::Config LoadConfig(const Options& o, wf::QTable& q) {
  wf::ConfigSources sources;
  sources.preset = "report";
  sources.robot = o.robot;
  sources.file = o.config_path;
  if (sources.file.empty() && !o.qtable_path.empty()) {
    const auto beside = std::filesystem::path(o.qtable_path).parent_path() / "config.yaml";
    if (std::filesystem::exists(beside)) sources.file = beside.string();
  }
  sources.sets = o.sets;
  wf::Config config = wf::ResolveConfig(sources);
  std::string note =
      o.config_path.empty() && !sources.file.empty() ? "config: " + sources.file : "";
  const bool json = EndsWith(o.qtable_path, ".json");
  const std::string policy_path =
      json || o.qtable_path.empty() ? o.qtable_path : wf::PolicyBeside(o.qtable_path);
  if (!policy_path.empty()) {
    const wf::Policy policy = wf::LoadPolicy(policy_path);
    ApplyPolicyOf(policy, sources, o.config_path, config);
    // A CSV header must name the actions the policy drives with.
    q = json ? policy.q : wf::LoadQTable(o.qtable_path, config.env.actions);
    if (!json) {
      note += (note.empty() ? "" : ", ") + std::string("policy: ") + policy_path + " (robot " +
              policy.robot + ")";
    }
  } else if (!o.qtable_path.empty()) {
    q = wf::LoadQTable(o.qtable_path, config.env.actions);
    if (sources.file.empty()) {
      std::fprintf(stderr,
                   "wallfollow-eval: warning: %s carries no settings (no %s or config.yaml beside "
                   "it): assuming the report preset with robot %s; give --robot or --config if it "
                   "was trained otherwise\n",
                   o.qtable_path.c_str(), wf::kPolicyFileName,
                   o.robot.empty() ? "triton" : o.robot.c_str());
    }
  }
  // Scripts that give --config read the table from the first line.
  if (!note.empty() && o.config_path.empty()) std::printf("%s\n", note.c_str());
  return config;
}

// A start nearer a wall than the collision distance would collide at the first step.
void CheckClearance(const std::string& where, const std::string& what, double clearance,
                    const wf::Config& config) {
  if (clearance < config.env.collision_distance) {
    // A course built for a smaller robot: say which profile fits it.
    std::string hint;
    for (const auto& p : wf::RobotProfiles()) {
      wf::Config smaller;
      wf::ApplyRobot(smaller, p.name);
      if (hint.empty() && clearance >= smaller.env.collision_distance) {
        hint = " (a course for a smaller robot? --robot " + p.name + " collides at " +
               wf::FormatDouble(smaller.env.collision_distance) + " m)";
      }
    }
    throw wf::InputError(where, what + " at least " +
                                    wf::FormatRounded(config.env.collision_distance) +
                                    " m (env.collision_distance) from every wall, but it is " +
                                    wf::FormatRounded(clearance) + " m from one" + hint);
  }
}

// The task given by --start/--goal, checked against the map.
wf::Task CustomTask(const Options& o, const wf::Map& map, const wf::Config& config) {
  const auto s = wf::cli::ParseNumbers("--start", o.start_text, 3, "X,Y,YAW");
  const auto g = wf::cli::ParseNumbers("--goal", o.goal_text, 3, "X,Y,R");
  if (!(g[2] > 0)) throw wf::InputError("--goal", "a positive radius");
  wf::Task t;
  t.name = "custom";
  t.start = {s[0], s[1], s[2]};
  t.goal = {{g[0], g[1]}, g[2]};
  t.time_limit = o.time_limit;
  // Finite and representable, inside the map, in free space, a goal not containing the start:
  // the check every task passes (the map loader's too).
  wf::CheckTask(map, t, "--start/--goal");
  wf::cli::WarnDegrees("wallfollow-eval", "--start", t.start.yaw);
  CheckClearance("--start", "a pose", wf::ClearanceBruteForce(map, {t.start.x, t.start.y}), config);
  return t;
}

std::vector<wf::Task> SelectTasks(const Options& o, const wf::Map& map, const wf::Config& config) {
  if (!o.start_text.empty()) return {CustomTask(o, map, config)};
  if (map.tasks.empty()) {
    throw wf::InputError(o.task_name.empty() ? map.source : "--task",
                         "tasks: the map has none; give a task with --start X,Y,YAW --goal X,Y,R");
  }
  std::vector<wf::Task> tasks;
  std::string names;
  for (const auto& t : map.tasks) {
    if (o.task_name.empty() || t.name == o.task_name) tasks.push_back(t);
    names += (names.empty() ? "" : ", ") + t.name;
  }
  if (tasks.empty()) {
    throw wf::InputError("--task",
                         "one of the map's tasks (" + names + "), got '" + o.task_name + "'");
  }
  for (const auto& t : tasks) {
    CheckClearance(map.source, "task " + t.name + ": a start",
                   wf::ClearanceBruteForce(map, {t.start.x, t.start.y}), config);
    wf::cli::WarnDegrees("wallfollow-eval", map.source + ": task " + t.name, t.start.yaw);
  }
  return tasks;
}

// Every step of the evaluated runs as CSV. A row holds the observation after the step and the
// command that led to it (the reset's row has step 0 and no command).
struct StepLog {
  explicit StepLog(int beams) {
    text = "task,step,time_s,x,y,yaw,front,front_right,right,phi,fit_points,state,v,w,reward";
    for (int i = 0; i < beams; ++i) text += ",r" + std::to_string(i);
    text += "\n";
  }
  void Add(const wf::Env& env, const wf::Command& c, const wf::StepResult* step) {
    const wf::Observation& o = env.observation();
    const wf::Pose p = env.pose();
    const auto num = [](double v) { return wf::FormatDouble(v); };
    text += task + "," + std::to_string(env.steps()) + "," +
            num(env.steps() * env.config().world.control_period) + "," + num(p.x) + "," + num(p.y) +
            "," + num(p.yaw) + "," + num(o.front) + "," + num(o.front_right) + "," + num(o.right) +
            "," + num(o.phi) + "," + std::to_string(o.fit_points) + "," +
            std::to_string(o.state()) + "," + num(c.v) + "," + num(c.w) + "," +
            num(step != nullptr ? step->reward : 0.0);
    for (float r : env.scan()) text += "," + num(r);
    text += "\n";
  }
  std::string task, text;
};

const char* Verdict(const wf::TaskResult& r) {
  return r.success ? "PASS" : (r.collided ? "COLLIDE" : "TIMEOUT");
}

// The time to the goal as text, "-" when it was not reached.
std::string GoalTime(const wf::TaskResult& r) {
  if (!r.success) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", r.time_to_goal_s());
  return text;
}

// The speed line of a Q-table's results against the PD controller's on the same tasks.
void PrintSpeed(const std::vector<wf::TaskResult>& results, const std::vector<wf::TaskResult>& pd) {
  const wf::SpeedComparison c = wf::CompareSpeed(results, pd);
  int pd_passed = 0, also = 0;
  for (size_t k = 0; k < results.size(); ++k) {
    pd_passed += pd[k].success ? 1 : 0;
    also += pd[k].success && results[k].success ? 1 : 0;
  }
  if (c.both_passed == 0) {
    // Nothing to compare: no "mean speed 0.000 against PD's 0.000".
    std::printf("PD controller passed %d/%zu; the table passed %d of those: no speed comparison\n",
                pd_passed, results.size(), also);
    return;
  }
  std::printf(
      "PD controller passed %d/%zu; the table passed %d of those; on the %d both pass: mean speed "
      "%.3f m/s against PD's %.3f (ratio %.2f), total time to goal %.1f s against %.1f s\n",
      pd_passed, results.size(), also, c.both_passed,
      c.both_passed > 0 ? c.speed_sum / c.both_passed : 0.0,
      c.both_passed > 0 ? c.reference_sum / c.both_passed : 0.0, c.ratio(), c.time_sum,
      c.reference_time_sum);
}

// One line per task; with `pd` (the PD controller on the same tasks) its outcome beside.
void PrintResults(const std::vector<wf::TaskResult>& results,
                  const std::vector<wf::TaskResult>* pd) {
  std::printf("%-16s %-8s %6s %9s %10s %9s %6s %7s %7s", "task", "result", "steps", "sim_s",
              "dist_m", "err_m", "good", "speed", "goal_s");
  std::printf(pd != nullptr ? " %-8s %7s %7s\n" : "\n", "pd", "pd_spd", "pd_goal");
  int passed = 0;
  for (size_t k = 0; k < results.size(); ++k) {
    const wf::TaskResult& r = results[k];
    passed += r.success ? 1 : 0;
    std::printf("%-16s %-8s %6d %9.1f %10.2f %9.3f %6.2f %7.3f %7s", r.name.c_str(), Verdict(r),
                r.steps, r.sim_time_s, r.distance_m, r.mean_abs_distance_error_m, r.good_fraction,
                r.mean_speed_mps(), GoalTime(r).c_str());
    if (pd != nullptr) {
      const wf::TaskResult& p = (*pd)[k];
      std::printf(" %-8s %7.3f %7s", Verdict(p), p.mean_speed_mps(), GoalTime(p).c_str());
    }
    std::printf("\n");
  }
  std::printf("passed %d/%zu\n", passed, results.size());
  if (pd != nullptr && results.size() > 1) PrintSpeed(results, *pd);
}

// Draws a figure; a renderer that cannot run is a warning (and false), an output that cannot be
// written an error.
bool TryFigure(const std::string& path, const std::function<void()>& draw) {
  try {
    draw();
    return true;
  } catch (const wf::OutputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wallfollow-eval: warning: %s not written (%s)\n", path.c_str(), e.what());
  }
  return false;
}

// Draws each task's trajectory into `dir`; returns the names of the files drawn.
std::vector<std::string> DrawTrajectories(const std::string& dir, const wf::Map& map,
                                          const std::vector<wf::Task>& tasks,
                                          const std::vector<wf::TaskResult>& results) {
  wf::CreateFolder(dir);
  std::vector<std::string> drawn;
  for (size_t k = 0; k < results.size(); ++k) {
    const std::string name = "eval_" + tasks[k].name + ".png";
    const std::string path = (std::filesystem::path(dir) / name).string();
    if (TryFigure(path, [&] { wf::WriteTrajectoryFigure(path, map, tasks[k], results[k]); })) {
      drawn.push_back(name);
    }
  }
  return drawn;
}

// A whole suite: one line per family and the overall pass rate.
// The PD reference scaled for the robot of the settings (the report's robot: the report's PD),
// with the robot's bands, not those a table was trained with.
wf::PdConfig PdFor(const wf::Config& config) {
  return wf::PdConfigFor(wf::ProfileBands(config), config.env.actions);
}

int RunSuite(const std::string& given, const wf::Config& config, const wf::Controller& controller,
             bool compare, std::uint64_t seed, const std::string& json_path) {
  // Generated courses are scaled for the robot the settings describe.
  const std::string robot = wf::MatchingRobot(config);
  const std::string spec =
      robot == "custom" ? given : wf::ScaledSuiteSpec(given, wf::FindRobot(robot).length_scale);
  if (spec != given) std::printf("suite: %s (scaled for %s)\n", spec.c_str(), robot.c_str());
  const wf::Suite suite = wf::Suite::Load(spec, "--suite", config.index);
  wf::SuiteRunner runner(suite, config.env);
  const auto results = runner.Run(controller, seed);
  // "passed 0/0" would read as success.
  if (results.empty()) throw wf::InputError(spec, "a suite with at least one task, found none");
  std::vector<wf::TaskResult> pd;
  if (compare) pd = runner.Run(wf::PdController(PdFor(config)), seed);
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
  if (compare) PrintSpeed(results, pd);
  if (!json_path.empty()) {
    wf::WriteFileAtomic(json_path, wf::EvalJson(results, true, compare ? &pd : nullptr));
  }
  return 0;
}

int Run(int argc, char** argv) {
  const std::optional<Options> parsed = ParseOptions(argc, argv);
  if (!parsed) return 0;
  const Options& o = *parsed;
  CheckOptions(o);
  wf::QTable q;
  const wf::Config config = LoadConfig(o, q);
  const wf::Controller controller = o.qtable_path.empty()
                                        ? wf::PdController(PdFor(config))
                                        : wf::GreedyController(q, config.env.actions);
  // A Q-table is compared with the PD controller on the same tasks.
  const bool compare = !o.qtable_path.empty();
  if (!o.suite_spec.empty()) {
    return RunSuite(o.suite_spec, config, controller, compare, o.seed, o.json_path);
  }
  const wf::Map map = wf::LoadMap(wf::cli::ResolveMapPath(o.map_path));
  const std::vector<wf::Task> tasks = SelectTasks(o, map, config);
  RefuseFiguresOntoFiles(o, tasks);
  if (!wf::ImportLine(map).empty()) std::fprintf(stderr, "%s\n", wf::ImportLine(map).c_str());
  // The output folder once the inputs are read (a bad table or task left it behind, empty) and
  // before any task runs: a run that cannot draw must not leave its --json behind.
  if (!o.out_dir.empty()) wf::CreateFolder(o.out_dir);
  const wf::WallIndex index(map, config.index);
  wf::Env env(index, config.env);
  std::vector<wf::TaskResult> results;
  // Each run's frames are budgeted up front, from the longest it can run.
  std::vector<wf::AnimationRecorder> animations;
  for (const wf::Task& t : tasks) {
    animations.emplace_back(
        static_cast<std::int64_t>(std::ceil(t.time_limit / config.env.world.control_period)));
  }
  StepLog log(config.env.lidar.num_beams);
  for (size_t k = 0; k < tasks.size(); ++k) {
    log.task = tasks[k].name;
    const wf::StepObserver observer = [&](const wf::Env& e, const wf::Command& c,
                                          const wf::StepResult* s) {
      if (o.animate) animations[k](e, c, s);
      if (!o.log_path.empty()) log.Add(e, c, s);
    };
    results.push_back(
        wf::EvaluateTask(env, controller, tasks[k], wf::DeriveSeed(o.seed, k), true, observer));
  }
  if (!o.log_path.empty()) wf::WriteFileAtomic(o.log_path, log.text);
  std::vector<wf::TaskResult> pd;
  for (size_t k = 0; compare && k < tasks.size(); ++k) {
    pd.push_back(wf::EvaluateTask(env, wf::PdController(PdFor(config)), tasks[k],
                                  wf::DeriveSeed(o.seed, k)));
  }
  PrintResults(results, compare ? &pd : nullptr);
  if (!o.json_path.empty()) {
    wf::WriteFileAtomic(o.json_path, wf::EvalJson(results, false, compare ? &pd : nullptr));
  }
  if (o.out_dir.empty()) return 0;
  std::vector<std::string> drawn = DrawTrajectories(o.out_dir, map, tasks, results);
  for (size_t k = 0; o.animate && k < tasks.size(); ++k) {
    const std::string name = "eval_" + tasks[k].name + ".gif";
    const std::string path = (std::filesystem::path(o.out_dir) / name).string();
    if (TryFigure(path, [&] {
          wf::WriteEvalAnimation(path, map, tasks[k], results[k], animations[k].frames(),
                                 animations[k].every_steps() * config.env.world.control_period);
        })) {
      drawn.push_back(name);
    }
  }
  // Where the figures went, as wallfollow-train and wallfollow-map say.
  if (!drawn.empty()) {
    std::string dir = o.out_dir, names;
    while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
    for (const std::string& n : drawn) names += (names.empty() ? "" : ", ") + n;
    std::printf("wrote %s/: %s\n", dir.c_str(), names.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-eval", Run, argc, argv); }
