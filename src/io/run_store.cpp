#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/run_store.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {

void WriteRunFiles(const std::filesystem::path& out, const Config& config, const Map& map,
                   const TrainResult& result, double wall_time_s,
                   const std::vector<TaskResult>& eval, const RunSpec* spec);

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

struct Episodes {
  int median = -1, p90 = -1;
};

Episodes EpisodesToConverge(const std::vector<const RunRecord*>& runs) {
  std::vector<double> v;
  for (const RunRecord* r : runs) {
    if (r->converged) v.push_back(r->converged_episode + 1);
  }
  if (v.empty()) return {};
  return {static_cast<int>(std::lround(Percentile(v, 50))),
          static_cast<int>(std::lround(Percentile(v, 90)))};
}

nlohmann::json GroupSummary(const std::vector<const RunRecord*>& runs) {
  nlohmann::json j;
  int converged = 0;
  std::int64_t steps = 0;
  std::vector<std::pair<std::string, std::pair<int, int>>> passes;  // task -> (passed, total)
  for (const RunRecord* r : runs) {
    converged += r->converged ? 1 : 0;
    steps += r->total_steps;
    for (const auto& [name, ok] : r->eval) {
      const std::string& task = name;
      auto it = std::find_if(passes.begin(), passes.end(),
                             [&](const auto& p) { return p.first == task; });
      if (it == passes.end()) it = passes.insert(passes.end(), {task, {0, 0}});
      it->second.first += ok ? 1 : 0;
      it->second.second += 1;
    }
  }
  const Episodes e = EpisodesToConverge(runs);
  double run_time = 0;
  for (const RunRecord* r : runs) run_time += r->wall_time_s;
  j["mean_run_time_s"] = runs.empty() ? 0.0 : run_time / static_cast<double>(runs.size());
  std::vector<std::string> sets;
  for (const RunRecord* r : runs) {
    for (const TaskResult& t : r->eval_detail) {
      if (std::find(sets.begin(), sets.end(), t.set) == sets.end()) sets.push_back(t.set);
    }
  }
  nlohmann::json scorecards = nlohmann::json::object();
  for (const std::string& set : sets) {
    std::vector<TaskResult> pooled;
    int all_passed = 0;
    double rate_sum = 0;
    for (const RunRecord* r : runs) {
      std::vector<TaskResult> mine;
      for (const TaskResult& t : r->eval_detail) {
        if (t.set == set) mine.push_back(t);
      }
      const Scorecard s = Score(mine);
      all_passed += s.all.passed == s.all.total ? 1 : 0;
      rate_sum += s.all.rate();
      pooled.insert(pooled.end(), mine.begin(), mine.end());
    }
    const Scorecard s = Score(pooled);
    nlohmann::json families = nlohmann::json::object();
    for (const auto& [name, c] : s.families) families[name] = c.rate();
    scorecards[set.empty() ? "tasks" : set] = {
        {"runs_passing_all", all_passed},
        {"fraction_passing_all",
         static_cast<double>(all_passed) / static_cast<double>(runs.size())},
        {"mean_pass_rate", rate_sum / static_cast<double>(runs.size())},
        {"family_pass_rates", families},
        {"worst_family", s.worst_family},
        {"collisions_per_10k_steps", s.collisions_per_10k_steps()},
        {"mean_abs_distance_error_m", s.mean_abs_distance_error_m}};
  }
  if (!sets.empty()) j["scorecards"] = scorecards;
  j["runs"] = runs.size();
  j["converged_runs"] = converged;
  j["convergence_rate"] =
      runs.empty() ? 0.0 : static_cast<double>(converged) / static_cast<double>(runs.size());
  j["median_episodes_to_converge"] =
      e.median < 0 ? nlohmann::json(nullptr) : nlohmann::json(e.median);
  j["p90_episodes_to_converge"] = e.p90 < 0 ? nlohmann::json(nullptr) : nlohmann::json(e.p90);
  j["total_steps"] = steps;
  if (!passes.empty()) {
    nlohmann::json rates = nlohmann::json::object();
    for (const auto& [task, pt] : passes) rates[task] = static_cast<double>(pt.first) / pt.second;
    j["pass_rates"] = rates;
  }
  return j;
}

}  // namespace

std::vector<const ReturnSeries*> Series(const std::vector<const RunRecord*>& runs) {
  return {runs.begin(), runs.end()};
}

std::vector<std::vector<const RunRecord*>> GroupByCombo(const std::vector<RunRecord>& records) {
  int combos = 0;
  for (const RunRecord& r : records) combos = std::max(combos, r.combo + 1);
  std::vector<std::vector<const RunRecord*>> groups(static_cast<size_t>(combos));
  for (const RunRecord& r : records) groups[static_cast<size_t>(r.combo)].push_back(&r);
  return groups;
}

std::string RunFolderName(int run) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%03d", run);
  return name;
}

std::vector<RunRecord> ReadShards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("--merge", "at least one shard folder");
  std::vector<RunRecord> records;
  std::vector<std::string> folders;
  for (const auto& dir : dirs) {
    if (!std::filesystem::is_directory(dir)) throw InputError(dir, "a shard folder");
    std::vector<std::string> runs;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.is_directory() && e.path().filename().string().rfind("run-", 0) == 0 &&
          std::filesystem::exists(e.path() / "run.json")) {
        runs.push_back(e.path().string());
      }
    }
    std::sort(runs.begin(), runs.end());
    for (const auto& r : runs) {
      records.push_back(ReadRunRecord(r));
      folders.push_back(r);
    }
  }
  // Every run must come from the same sweep: the same configuration but for its seed and its
  // grid values.
  const std::string first = records.empty() ? "" : ComparableConfig(folders[0], records[0]);
  for (size_t k = 1; k < records.size(); ++k) {
    const std::string other = ComparableConfig(folders[k], records[0]);
    if (first != other) {
      throw InputError(folders[k],
                       "a run of the same sweep as " + folders[0] +
                           ", but its config.yaml differs: " + FirstDifference(other, first));
    }
  }
  std::sort(records.begin(), records.end(),
            [](const auto& a, const auto& b) { return a.run < b.run; });
  for (size_t k = 1; k < records.size(); ++k) {
    if (records[k].run == records[k - 1].run) {
      throw InputError("--merge", "each run once, but run " + std::to_string(records[k].run) +
                                      " is in two shard folders");
    }
  }
  if (records.empty()) throw InputError("--merge", "shard folders holding run-*/run.json");
  return records;
}

void WriteSweepSummaries(const std::string& dir, const std::vector<RunRecord>& records,
                         double wall_time_s, int threads) {
  const std::filesystem::path out(dir);
  std::vector<std::string> grid_keys, tasks;
  for (const RunRecord& r : records) {
    for (const auto& kv : r.settings) {
      if (std::find(grid_keys.begin(), grid_keys.end(), kv.first) == grid_keys.end())
        grid_keys.push_back(kv.first);
    }
    for (const auto& kv : r.eval) {
      if (std::find(tasks.begin(), tasks.end(), kv.first) == tasks.end()) tasks.push_back(kv.first);
    }
  }
  // runs.csv
  std::string csv = "run,combo,seed";
  for (const auto& k : grid_keys) csv += "," + k;
  csv += ",converged,converged_episode,episodes,total_steps,wall_time_s";
  for (const auto& t : tasks) csv += ",pass_" + t;
  csv += "\n";
  double run_time = 0;
  std::int64_t steps = 0;
  for (const RunRecord& r : records) {
    csv += std::to_string(r.run) + "," + std::to_string(r.combo) + "," + std::to_string(r.seed);
    for (const auto& k : grid_keys) {
      auto it = std::find_if(r.settings.begin(), r.settings.end(),
                             [&](const auto& kv) { return kv.first == k; });
      csv += "," + (it == r.settings.end() ? std::string() : it->second);
    }
    csv += std::string(",") + (r.converged ? "1" : "0") + "," +
           std::to_string(r.converged_episode) + "," + std::to_string(r.episodes) + "," +
           std::to_string(r.total_steps) + "," + FormatDouble(r.wall_time_s);
    for (const auto& t : tasks) {
      auto it =
          std::find_if(r.eval.begin(), r.eval.end(), [&](const auto& kv) { return kv.first == t; });
      csv += "," + (it == r.eval.end() ? std::string() : std::string(it->second ? "1" : "0"));
    }
    csv += "\n";
    run_time += r.wall_time_s;
    steps += r.total_steps;
  }
  WriteFileAtomic((out / "runs.csv").string(), csv);

  const std::vector<std::vector<const RunRecord*>> groups = GroupByCombo(records);
  const auto combos = static_cast<int>(groups.size());
  std::vector<const RunRecord*> all;
  for (const RunRecord& r : records) all.push_back(&r);
  std::string curve =
      "combo,episode,runs_active,mean,median,p2_5,p97_5,ci95_lo,ci95_hi,converged_fraction\n";
  nlohmann::json summary = GroupSummary(all);
  summary["threads"] = threads;
  summary["run_time_s"] = run_time;
  summary["wall_time_s"] = wall_time_s > 0 ? nlohmann::json(wall_time_s) : nlohmann::json(nullptr);
  summary["steps_per_s"] = wall_time_s > 0
                               ? nlohmann::json(static_cast<double>(steps) / wall_time_s)
                               : nlohmann::json(nullptr);
  summary["combos"] = nlohmann::json::array();
  for (int k = 0; k < combos; ++k) {
    if (groups[k].empty()) continue;
    for (const CurvePoint& p : LearningCurve(Series(groups[k]))) {
      curve += std::to_string(k) + "," + std::to_string(p.episode) + "," +
               std::to_string(p.runs_active) + "," + FormatDouble(p.mean) + "," +
               FormatDouble(p.median) + "," + FormatDouble(p.p2_5) + "," + FormatDouble(p.p97_5) +
               "," + FormatDouble(p.ci95_lo) + "," + FormatDouble(p.ci95_hi) + "," +
               FormatDouble(p.converged_fraction) + "\n";
    }
    nlohmann::json g = GroupSummary(groups[k]);
    g["combo"] = k;
    nlohmann::json settings = nlohmann::json::object();
    for (const auto& [key, value] : groups[k].front()->settings) settings[key] = value;
    g["settings"] = settings;
    summary["combos"].push_back(g);
  }
  WriteFileAtomic((out / "curve.csv").string(), curve);
  WriteFileAtomic((out / "sweep.json").string(), summary.dump(2) + "\n");
}

void WriteRunFolder(const std::string& dir, const Config& config, const Map& map,
                    const TrainResult& result, double wall_time_s,
                    const std::vector<TaskResult>& eval, const RunSpec* spec) {
  // Everything is written into a staging folder first and moved in at the end (run.json last), so
  // a failure half way (a full disk) leaves neither partial nor mixed files in `dir`.
  const std::filesystem::path out(dir);
  CreateFolder(dir);
  const std::filesystem::path stage = out / (".staging-" + std::to_string(::getpid()));
  std::filesystem::remove_all(stage);
  CreateFolder(stage.string());
  try {
    WriteRunFiles(stage, config, map, result, wall_time_s, eval, spec);
    for (const char* f : {"qtable.csv", "qtable.npy", "episodes.csv", "config.yaml", "eval.json",
                          "summary.json", "run.json"}) {
      if (std::filesystem::exists(stage / f)) std::filesystem::rename(stage / f, out / f);
    }
    std::filesystem::remove_all(stage);
  } catch (const std::filesystem::filesystem_error& e) {
    std::filesystem::remove_all(stage);
    throw OutputError(dir, e.code().message());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(stage, ec);
    throw;
  }
}

void WriteRunFiles(const std::filesystem::path& out, const Config& config, const Map& map,
                   const TrainResult& result, double wall_time_s,
                   const std::vector<TaskResult>& eval, const RunSpec* spec) {
  SaveQTable(result.q, config.env.actions, (out / "qtable.csv").string());
  SaveQTable(result.q, config.env.actions, (out / "qtable.npy").string());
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
      {"version", WALLFOLLOW_VERSION},
  };
  int truncated = 0;
  for (const auto& e : result.episodes) truncated += e.outcome == Outcome::kTruncated ? 1 : 0;
  summary["truncated_episodes"] = truncated;
  nlohmann::json unvisited = nlohmann::json::array();
  for (int st : result.unvisited) unvisited.push_back(StateName(st));
  summary["unvisited_states"] = unvisited;
  summary["fallback"] = FallbackName(config.train.fallback);
  if (!result.checks.empty()) {
    nlohmann::json checks = nlohmann::json::array();
    for (const auto& c : result.checks) {
      checks.push_back({{"episode", c.episode},
                        {"passed", c.score.passed},
                        {"total", c.score.total},
                        {"good_fraction", c.score.quality}});
    }
    const auto& kept = result.checks[static_cast<size_t>(result.kept_check)];
    summary["validation"] = checks;
    summary["kept_table"] = {
        {"check", result.kept_check},
        {"episode", kept.episode},
        {"passed", kept.score.passed},
        {"total", kept.score.total},
        {"why",
         "the validation check with the most courses passed (ties: higher mean Good "
         "fraction, then the later check)"}};
  } else {
    summary["kept_table"] = {{"why", "the table at the end of training (no validation)"}};
  }
  WriteFileAtomic((out / "summary.json").string(), summary.dump(2) + "\n");
  if (spec != nullptr) {
    nlohmann::json settings = nlohmann::json::array();
    for (const auto& [k, v] : spec->settings) settings.push_back({k, v});
    nlohmann::json passes = nlohmann::json::array();
    nlohmann::json detail = nlohmann::json::array();
    for (const auto& t : eval) {
      passes.push_back({t.name, t.success});
      detail.push_back(
          {t.name, t.family, t.success, t.collided, t.steps, t.mean_abs_distance_error_m, t.set});
    }
    const nlohmann::json run = {{"run", spec->run},
                                {"combo", spec->combo},
                                {"settings", settings},
                                {"seed", config.train.seed},
                                {"converged", result.converged},
                                {"converged_episode", result.converged_episode},
                                {"episodes", result.episodes.size()},
                                {"total_steps", result.total_steps},
                                {"wall_time_s", wall_time_s},
                                {"eval", passes},
                                {"eval_detail", detail}};
    // Moved in last: a folder with run.json is a finished run.
    WriteFileAtomic((out / "run.json").string(), run.dump(2) + "\n");
  }
}

RunRecord ReadRunRecord(const std::string& dir) {
  const std::filesystem::path in(dir);
  const std::string path = (in / "run.json").string();
  RunRecord r;
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadFile(path));
    r.run = j.at("run").get<int>();
    r.combo = j.at("combo").get<int>();
    for (const auto& kv : j.at("settings"))
      r.settings.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
    r.seed = j.at("seed").get<std::uint64_t>();
    r.converged = j.at("converged").get<bool>();
    r.converged_episode = j.at("converged_episode").get<int>();
    r.episodes = j.at("episodes").get<int>();
    r.total_steps = j.at("total_steps").get<std::int64_t>();
    r.wall_time_s = j.at("wall_time_s").get<double>();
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
  const std::string episodes = (in / "episodes.csv").string();
  std::istringstream lines(ReadFile(episodes));
  std::string line;
  int line_no = 0;
  while (std::getline(lines, line)) {
    if (++line_no == 1 || line.empty()) continue;
    const auto cells = Split(line, ',');
    char* end = nullptr;
    const double v = cells.size() > 2 ? std::strtod(cells[2].c_str(), &end) : NAN;
    if (cells.size() < 3 || *end != '\0' || !std::isfinite(v)) {
      throw InputError(episodes, line_no, "a numeric return in column 3");
    }
    r.returns.push_back(v);
  }
  if (static_cast<int>(r.returns.size()) != r.episodes) {
    throw InputError(episodes,
                     "as many episodes as run.json says (" + std::to_string(r.episodes) + ")");
  }
  // Indices a sweep can have, and the folder its run index names.
  if (r.run < 0 || r.run >= kMaxRuns || r.combo < 0 || r.combo >= kMaxRuns || r.episodes < 0 ||
      r.total_steps < 0) {
    throw InputError(path, "run and combo in [0, " + std::to_string(kMaxRuns) +
                               ") and non-negative counts, found run " + std::to_string(r.run) +
                               ", combo " + std::to_string(r.combo));
  }
  if (in.filename() != RunFolderName(r.run)) {
    throw InputError(path, "the record of " + in.filename().string() + ", but it says run " +
                               std::to_string(r.run));
  }
  return r;
}

std::string ComparableConfig(const std::string& run_dir, const RunRecord& as) {
  Config c;
  LoadConfigFile(c, (std::filesystem::path(run_dir) / "config.yaml").string());
  c.train.seed = 0;
  for (const auto& [key, value] : as.settings) SetConfigValue(c, key, value, "settings");
  return ConfigToYaml(c);
}

std::string FirstDifference(const std::string& a, const std::string& b) {
  const auto x = Split(a, '\n'), y = Split(b, '\n');
  std::string section;
  // Lines of a resolved config.yaml: "section:" and "  key: value  # units".
  const auto value = [](const std::string& line) {
    const size_t colon = line.find(':'), hash = line.find("  #");
    return Trim(
        line.substr(colon + 1, hash == std::string::npos ? std::string::npos : hash - colon - 1));
  };
  for (size_t k = 0; k < std::max(x.size(), y.size()); ++k) {
    const std::string u = k < x.size() ? x[k] : "", v = k < y.size() ? y[k] : "";
    if (!u.empty() && u[0] != ' ' && u[0] != '#') section = Trim(u.substr(0, u.find(':')));
    if (u == v) continue;
    const std::string key = Trim(u.substr(0, u.find(':')));
    return section + "." + key + " is " + value(u) + " against " + value(v);
  }
  return "";
}

}  // namespace wallfollow
