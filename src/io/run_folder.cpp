#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/policy.hpp>
#include <wallfollow/run_store.hpp>
#include <wallfollow/text.hpp>

#include "json_util.hpp"

// A run folder: the files one training run leaves behind, written together and read back.
namespace wallfollow {
namespace {

constexpr int kMaxRuns = 10000000;

std::string EpisodesCsv(const TrainResult& r) {
  std::string out =
      "episode,epsilon,return,steps,outcome,max_streak,start_x,start_y,start_yaw,world\n";
  for (const auto& e : r.episodes) {
    out += std::to_string(e.episode) + "," + FormatDouble(e.epsilon) + "," +
           FormatDouble(e.episode_return) + "," + std::to_string(e.steps) + "," +
           OutcomeName(e.outcome) + "," + std::to_string(e.max_streak) + "," +
           FormatDouble(e.start.x) + "," + FormatDouble(e.start.y) + "," +
           FormatDouble(e.start.yaw) + "," + std::to_string(e.world) + "\n";
  }
  return out;
}

void WriteRunFiles(const std::filesystem::path& out, const Config& config, const Map& map,
                   const TrainResult& result, double wall_time_s,
                   const std::vector<TaskResult>& eval, const RunSpec* spec,
                   const std::vector<WorldTally>& worlds);

}  // namespace

std::string RunFolderName(int run) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%03d", run);
  return name;
}

void WriteRunFolder(const std::string& dir, const Config& config, const Map& map,
                    const TrainResult& result, double wall_time_s,
                    const std::vector<TaskResult>& eval, const RunSpec* spec,
                    const std::vector<WorldTally>& worlds,
                    const std::function<void(const std::string&)>& extra) {
  // Everything is written into a staging folder first and moved in at the end (run.json last), so
  // a failure half way (a full disk) leaves neither partial nor mixed files in `dir`.
  const std::filesystem::path out(dir);
  CreateFolder(dir);
  const std::filesystem::path stage = out / (".staging-" + std::to_string(::getpid()));
  std::filesystem::remove_all(stage);
  CreateFolder(stage.string());
  try {
    WriteRunFiles(stage, config, map, result, wall_time_s, eval, spec, worlds);
    const std::vector<std::string> own = {"qtable.csv",   "qtable.npy",  kPolicyFileName,
                                          "episodes.csv", "config.yaml", "eval.json",
                                          "summary.json", "run.json"};
    if (extra) {
      extra(stage.string());
      // The extra files first: a reader that sees the new run.json sees its figures too.
      for (const auto& e : std::filesystem::directory_iterator(stage)) {
        const std::string name = e.path().filename().string();
        if (std::find(own.begin(), own.end(), name) == own.end()) {
          std::filesystem::rename(e.path(), out / name);
        }
      }
    }
    for (const std::string& f : own) {
      if (std::filesystem::exists(stage / f)) std::filesystem::rename(stage / f, out / f);
    }
    std::filesystem::remove_all(stage);
  } catch (const std::filesystem::filesystem_error& e) {
    std::filesystem::remove_all(stage);
    throw OutputError(dir, e.code().message());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(stage, ec);
    try {
      throw;
    } catch (const OutputError& e) {
      throw ForFinalPath(e, stage.string(), dir);
    }
  }
}

namespace {

// summary.json's "worlds": episodes, collisions and returns per --map and for the generated
// courses, and how the kept table does on each map's tasks.
nlohmann::json WorldsJson(const std::vector<WorldTally>& worlds) {
  nlohmann::json out = nlohmann::json::array();
  for (const WorldTally& t : worlds) {
    nlohmann::json w = {{"name", t.name},
                        {"kind", t.generated ? "generated" : "map"},
                        {"episodes", t.episodes},
                        {"collisions", t.collisions},
                        {"second_half_episodes", t.late_episodes},
                        {"second_half_collisions", t.late_collisions},
                        {"mean_return", t.mean_return}};
    if (t.generated) w["courses"] = t.end_world - t.first_world;
    if (t.tasks_total > 0) w["tasks"] = {{"passed", t.tasks_passed}, {"total", t.tasks_total}};
    out.push_back(w);
  }
  return out;
}

// summary.json's "repair": what the table repair after training changed (train.repair).
nlohmann::json RepairJson(const RepairResult& r, const ActionSet& actions) {
  nlohmann::json changes = nlohmann::json::array();
  for (const RepairChange& c : r.changes) {
    changes.push_back({{"state", StateName(c.state)},
                       {"from", ActionName(actions, c.from)},
                       {"to", ActionName(actions, c.to)},
                       {"case", c.fixed},
                       {"gained", c.gained}});
  }
  return {{"cases", r.cases},
          {"passed_before", r.passed_before},
          {"passed_after", r.passed_after},
          {"trials", r.trials},
          {"steps", r.steps},
          {"budget_spent", r.budget_spent},
          {"changes", changes}};
}

// summary.json's "validation" (every check) and "kept_table" (which table was kept, and why).
void AddValidation(nlohmann::json& summary, const TrainResult& result, ValidationQuality quality) {
  const bool speed = quality == ValidationQuality::kSpeed;
  if (!result.checks.empty()) {
    nlohmann::json checks = nlohmann::json::array();
    for (const auto& c : result.checks) {
      checks.push_back({{"episode", c.episode},
                        {"passed", c.score.passed},
                        {"total", c.score.total},
                        {"complete", c.score.complete},
                        {speed ? "mean_speed_mps" : "good_fraction", c.score.quality}});
    }
    const auto& kept = result.checks[static_cast<size_t>(result.kept_check)];
    summary["validation"] = checks;
    summary["kept_table"] = {
        {"check", result.kept_check},
        {"episode", kept.episode},
        {"passed", kept.score.passed},
        {"total", kept.score.total},
        {"why", speed ? "the validation check with the most courses passed (ties: higher mean "
                        "forward speed, a failed course 0, then the later check)"
                      : "the validation check with the most courses passed (ties: higher mean "
                        "Good fraction, then the later check)"}};
  } else {
    summary["kept_table"] = {{"why", "the table at the end of training (no validation)"}};
  }
}

void WriteRunFiles(const std::filesystem::path& out, const Config& config, const Map& map,
                   const TrainResult& result, double wall_time_s,
                   const std::vector<TaskResult>& eval, const RunSpec* spec,
                   const std::vector<WorldTally>& worlds) {
  SaveQTable(result.q, config.env.actions, (out / "qtable.csv").string());
  SaveQTable(result.q, config.env.actions, (out / "qtable.npy").string());
  WriteFileAtomic((out / kPolicyFileName).string(), PolicyToJson(MakePolicy(result.q, config)));
  WriteFileAtomic((out / "episodes.csv").string(), EpisodesCsv(result));
  WriteFileAtomic((out / "config.yaml").string(), ConfigToYaml(config));
  if (!eval.empty()) WriteFileAtomic((out / "eval.json").string(), EvalJson(eval));
  const double steps_per_s =
      wall_time_s > 0 ? static_cast<double>(result.total_steps) / wall_time_s : 0.0;
  nlohmann::json summary = {
      {"converged", result.converged},
      {"converged_episode", result.converged_episode},
      {"episodes", result.episodes.size()},
      {"total_steps", result.total_steps},
      {"wall_time_s", wall_time_s},
      {"steps_per_s", steps_per_s},
      {"seed", config.train.seed},
      {"map", map.source},
      {"spawn", SpawnModeName(config.env.spawn)},
      {"interrupted", result.interrupted},
      {"stop_reason", result.stop_reason},
      {"batch_episodes", result.batch_episodes},
      {"version", WALLFOLLOW_VERSION},
  };
  int truncated = 0;
  for (const auto& e : result.episodes) truncated += e.outcome == Outcome::kTruncated ? 1 : 0;
  summary["truncated_episodes"] = truncated;
  nlohmann::json unvisited = nlohmann::json::array();
  for (int st : result.unvisited) unvisited.push_back(StateName(st));
  summary["unvisited_states"] = unvisited;
  summary["fallback"] = FallbackName(config.train.fallback);
  AddValidation(summary, result, config.train.validation.quality);
  if (result.repair.ran) summary["repair"] = RepairJson(result.repair, config.env.actions);
  if (!worlds.empty()) summary["worlds"] = WorldsJson(worlds);
  WriteFileAtomic((out / "summary.json").string(),
                  summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  if (spec != nullptr) {
    nlohmann::json settings = nlohmann::json::array();
    for (const auto& [k, v] : spec->settings) settings.push_back({k, v});
    nlohmann::json passes = nlohmann::json::array();
    nlohmann::json detail = nlohmann::json::array();
    for (size_t k = 0; k < eval.size(); ++k) {
      const TaskResult& t = eval[k];
      passes.push_back({EvalKey(eval, k), t.success});
      detail.push_back(
          {t.name, t.family, t.success, t.collided, t.steps, t.mean_abs_distance_error_m, t.set});
    }
    const nlohmann::json run = {{"run", spec->run},
                                {"combo", spec->combo},
                                {"settings", settings},
                                {"seed", config.train.seed},
                                {"batch_episodes", result.batch_episodes},
                                {"converged", result.converged},
                                {"converged_episode", result.converged_episode},
                                {"episodes", result.episodes.size()},
                                {"total_steps", result.total_steps},
                                {"wall_time_s", wall_time_s},
                                {"eval", passes},
                                {"eval_detail", detail}};
    // Moved in last: a folder with run.json is a finished run.
    WriteFileAtomic((out / "run.json").string(),
                    run.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  }
}

}  // namespace

bool HoldsCompleteRun(const std::string& dir) {
  const std::filesystem::path path = std::filesystem::path(dir) / "summary.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadFile(path.string()));
    const auto it = j.find("interrupted");
    return it != j.end() && it->is_boolean() && !it->get<bool>();
  } catch (const std::exception&) {
    return false;
  }
}

std::string RunMapSource(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / "summary.json").string();
  try {
    return ParseJsonUniqueKeys<nlohmann::json>(ReadFile(path), path,
                                               "a JSON file written by wallfollow-train")
        .at("map")
        .get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path,
                     std::string("a run summary written by wallfollow-train (") + e.what() + ")");
  }
}

namespace {

// Integers are read as integers in range, never converted from a float (1e300 read as an int was
// -2147483648) or wrapped (a negative seed).
const nlohmann::json& Integer(const nlohmann::json& j, const char* key, double lo, double hi,
                              const std::string& path) {
  const nlohmann::json& v = j.at(key);
  const bool ok = (v.is_number_integer() || v.is_number_unsigned()) && v.get<double>() >= lo &&
                  v.get<double>() <= hi;
  if (!ok) {
    throw InputError(path, std::string(key) + ": an integer from " + FormatDouble(lo) + " to " +
                               FormatDouble(hi) + ", found " + v.dump());
  }
  return v;
}

// The counts and times of run.json, checked for what a real run can have.
void ReadRunCounts(const nlohmann::json& j, const std::string& path, RunRecord& r) {
  r.run = Integer(j, "run", 0, kMaxRuns - 1, path).get<int>();
  r.combo = Integer(j, "combo", 0, kMaxRuns - 1, path).get<int>();
  const nlohmann::json& seed = j.at("seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<std::int64_t>() >= 0)) {
    throw InputError(path, "seed: a non-negative integer, found " + seed.dump());
  }
  r.seed = seed.get<std::uint64_t>();
  // Records written before the batch size was recorded say nothing: 0.
  if (j.contains("batch_episodes")) {
    r.batch_episodes = Integer(j, "batch_episodes", 1, 4096, path).get<int>();
  }
  r.converged = j.at("converged").get<bool>();
  r.episodes = Integer(j, "episodes", 0, 1e9, path).get<int>();
  r.converged_episode = Integer(j, "converged_episode", -1, r.episodes - 1.0, path).get<int>();
  if (r.converged != (r.converged_episode >= 0)) {
    throw InputError(path, "converged_episode: -1 exactly when converged is false");
  }
  r.total_steps = Integer(j, "total_steps", 0, 9e15, path).get<std::int64_t>();
  r.wall_time_s = j.at("wall_time_s").get<double>();
  if (!std::isfinite(r.wall_time_s) || r.wall_time_s < 0) {
    throw InputError(path, "wall_time_s: a non-negative number of seconds");
  }
}

void ReadRunJson(const std::string& path, RunRecord& r) {
  try {
    const nlohmann::json j = ParseJsonUniqueKeys<nlohmann::json>(
        ReadFile(path), path, "a JSON file written by wallfollow-train");
    ReadRunCounts(j, path, r);
    for (const auto& kv : j.at("settings"))
      r.settings.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
    for (const auto& kv : j.at("eval"))
      r.eval.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<bool>());
    if (j.contains("eval_detail")) {
      for (const auto& d : j.at("eval_detail")) {
        TaskResult t;
        t.name = d.at(0).get<std::string>();
        t.family = d.at(1).get<std::string>();
        t.success = d.at(2).get<bool>();
        t.collided = d.at(3).get<bool>();
        t.steps = d.at(4).get<int>();
        t.mean_abs_distance_error_m = d.at(5).get<double>();
        t.set = d.at(6).get<std::string>();
        r.eval_detail.push_back(std::move(t));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path,
                     std::string("a run record written by wallfollow-train (") + e.what() + ")");
  }
}

}  // namespace

RunRecord ReadRunRecord(const std::string& dir) {
  const std::filesystem::path in(dir);
  const std::string path = (in / "run.json").string();
  RunRecord r;
  ReadRunJson(path, r);
  const std::string episodes = (in / "episodes.csv").string();
  std::istringstream lines(ReadFile(episodes, kMaxBinaryFileBytes));
  std::string line;
  int line_no = 0;
  while (std::getline(lines, line)) {
    if (++line_no == 1 || line.empty()) continue;
    const auto cells = Split(line, ',');
    const std::optional<double> v = cells.size() > 2 ? ParseDecimal(cells[2]) : std::nullopt;
    if (!v) throw InputError(episodes, line_no, "a numeric return in column 3");
    r.returns.push_back(*v);
  }
  if (static_cast<int>(r.returns.size()) != r.episodes) {
    throw InputError(episodes,
                     "as many episodes as run.json says (" + std::to_string(r.episodes) + ")");
  }
  // The folder its run index names.
  if (in.filename() != RunFolderName(r.run)) {
    throw InputError(path, "the record of " + in.filename().string() + ", but it says run " +
                               std::to_string(r.run));
  }
  return r;
}

}  // namespace wallfollow
