#include <algorithm>
#include <cassert>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/sweep.hpp>

namespace wallfollow {
namespace {

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

std::string EpisodesCsv(const TrainResult& r) {
  std::string out = "episode,epsilon,return,steps,outcome,max_streak,start_x,start_y,start_yaw\n";
  for (const auto& e : r.episodes) {
    out += std::to_string(e.episode) + "," + FormatDouble(e.epsilon) + "," +
           FormatDouble(e.episode_return) + "," + std::to_string(e.steps) + "," +
           OutcomeName(e.outcome) + "," + std::to_string(e.max_streak) + "," +
           FormatDouble(e.start.x) + "," + FormatDouble(e.start.y) + "," +
           FormatDouble(e.start.yaw) + "\n";
  }
  return out;
}

// Runs fn(t) for t in [0, threads), the first on the calling thread.
void OnThreads(int threads, const std::function<void(int)>& fn) {
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(fn, t);
  fn(0);
  for (auto& th : pool) th.join();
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
    for (const auto& [task, ok] : r->eval) {
      auto it = std::find_if(passes.begin(), passes.end(),
                             [&](const auto& p) { return p.first == task; });
      if (it == passes.end()) it = passes.insert(passes.end(), {task, {0, 0}});
      it->second.first += ok ? 1 : 0;
      it->second.second += 1;
    }
  }
  const Episodes e = EpisodesToConverge(runs);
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

TrainResult TrainBatched(const WallIndex& index, const EnvConfig& env_config, const TrainConfig& c,
                         int batch, int threads, const QTable& initial, TrainHooks* hooks,
                         const std::atomic<bool>* stop) {
  assert(batch >= 1 && threads >= 1);
  threads = std::min(threads, batch);
  std::vector<std::unique_ptr<Env>> envs;
  for (int t = 0; t < threads; ++t) envs.push_back(std::make_unique<Env>(index, env_config));
  std::vector<QTable> copies(batch);
  std::vector<std::vector<Transition>> logs(batch);
  std::vector<EpisodeRecord> records(batch);
  TrainResult result;
  result.q = initial;
  for (int first = 0; first < c.max_episodes && !result.converged; first += batch) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      result.interrupted = true;
      break;
    }
    const int count = std::min(batch, c.max_episodes - first);
    std::atomic<int> next{0};
    OnThreads(threads, [&](int t) {
      for (int j = next++; j < count; j = next++) {
        copies[j] = result.q;
        logs[j].clear();
        Rng rng(DeriveSeed(c.seed, static_cast<std::uint64_t>(first + j)));
        records[j] = RunEpisode(*envs[t], copies[j], c, first + j, rng, nullptr, &logs[j]);
      }
    });
    for (int j = 0; j < count; ++j) {
      for (const Transition& tr : logs[j]) {
        TdUpdate(result.q, c.learner, tr.state, tr.action, tr.reward, tr.next_state, tr.terminal);
        if (hooks != nullptr) hooks->OnStep({tr.x, tr.y, 0.0}, tr.state);
      }
      result.episodes.push_back(records[j]);
      result.total_steps += records[j].steps;
      if (hooks != nullptr) hooks->OnEpisode(records[j], result.q);
      if (HasConverged(result.episodes, c.convergence_window, c.return_threshold)) {
        result.converged = true;
        result.converged_episode = first + j;
        break;
      }
    }
  }
  return result;
}

std::vector<std::vector<std::pair<std::string, std::string>>> ExpandGrid(
    const std::vector<std::string>& grid_flags, const Config& base) {
  std::vector<std::vector<std::pair<std::string, std::string>>> combos = {{}};
  for (const std::string& flag : grid_flags) {
    const size_t eq = flag.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == flag.size()) {
      throw InputError("--grid", "expected key=v1,v2,..., got '" + flag + "'");
    }
    const std::string key = flag.substr(0, eq);
    if (key.rfind("actions.", 0) == 0) {
      throw InputError("--grid",
                       key + ": list-valued keys cannot be swept (values are comma-separated)");
    }
    const auto values = Split(flag.substr(eq + 1), ',');
    for (const auto& v : values) {
      Config probe = base;
      SetConfigValue(probe, key, v, "--grid " + key);
    }
    std::vector<std::vector<std::pair<std::string, std::string>>> next;
    for (const auto& combo : combos) {
      for (const auto& v : values) {
        auto c = combo;
        c.emplace_back(key, v);
        next.push_back(std::move(c));
      }
    }
    combos = std::move(next);
  }
  return combos;
}

std::vector<RunSpec> PlanSweep(const Config& base, const std::vector<std::string>& grid_flags,
                               int runs) {
  std::vector<RunSpec> specs;
  const auto combos = ExpandGrid(grid_flags, base);
  for (size_t k = 0; k < combos.size(); ++k) {
    for (int r = 0; r < runs; ++r) {
      RunSpec s;
      s.run = static_cast<int>(k) * runs + r;
      s.combo = static_cast<int>(k);
      s.settings = combos[k];
      s.config = base;
      for (const auto& [key, value] : combos[k]) SetConfigValue(s.config, key, value, "--grid");
      s.config.train.seed = base.train.seed + static_cast<std::uint64_t>(r);
      ValidateConfig(s.config);
      specs.push_back(std::move(s));
    }
  }
  return specs;
}

void ParallelFor(const std::vector<RunSpec>& specs, int threads,
                 const std::function<void(size_t, const RunSpec&)>& fn,
                 const std::atomic<bool>* stop) {
  std::atomic<size_t> next{0};
  OnThreads(std::max(1, std::min<int>(threads, static_cast<int>(specs.size()))), [&](int) {
    for (size_t k = next++; k < specs.size(); k = next++) {
      if (stop != nullptr && stop->load()) return;
      fn(k, specs[k]);
    }
  });
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double h = static_cast<double>(v.size() - 1) * q / 100.0;
  const auto lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::vector<CurvePoint> LearningCurve(const std::vector<const RunRecord*>& runs) {
  size_t longest = 0;
  for (const RunRecord* r : runs) longest = std::max(longest, r->returns.size());
  std::vector<CurvePoint> curve;
  std::vector<double> v;
  for (size_t e = 0; e < longest; ++e) {
    CurvePoint p;
    p.episode = static_cast<int>(e);
    v.clear();
    int converged = 0;
    for (const RunRecord* r : runs) {
      if (r->returns.empty()) continue;
      v.push_back(r->returns[std::min(e, r->returns.size() - 1)]);
      p.runs_active += e < r->returns.size() ? 1 : 0;
      converged += r->converged && r->converged_episode <= static_cast<int>(e) ? 1 : 0;
    }
    const double n = static_cast<double>(v.size());
    double sum = 0, sq = 0;
    for (double x : v) sum += x;
    p.mean = sum / n;
    for (double x : v) sq += (x - p.mean) * (x - p.mean);
    const double se = v.size() > 1 ? std::sqrt(sq / (n - 1)) / std::sqrt(n) : 0.0;
    p.median = Percentile(v, 50);
    p.p2_5 = Percentile(v, 2.5);
    p.p97_5 = Percentile(v, 97.5);
    p.ci95_lo = p.mean - 1.96 * se;
    p.ci95_hi = p.mean + 1.96 * se;
    p.converged_fraction = converged / n;
    curve.push_back(p);
  }
  return curve;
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

  // Group by combination.
  int combos = 0;
  for (const RunRecord& r : records) combos = std::max(combos, r.combo + 1);
  std::vector<std::vector<const RunRecord*>> groups(combos);
  std::vector<const RunRecord*> all;
  for (const RunRecord& r : records) {
    groups[r.combo].push_back(&r);
    all.push_back(&r);
  }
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
    for (const CurvePoint& p : LearningCurve(groups[k])) {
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

std::string EvalJson(const std::vector<TaskResult>& results) {
  nlohmann::json tasks = nlohmann::json::array();
  int passed = 0;
  for (const auto& r : results) {
    passed += r.success ? 1 : 0;
    tasks.push_back({{"name", r.name},
                     {"success", r.success},
                     {"collided", r.collided},
                     {"reached_goal", r.reached_goal},
                     {"steps", r.steps},
                     {"sim_time_s", r.sim_time_s},
                     {"distance_m", r.distance_m},
                     {"mean_abs_distance_error_m", r.mean_abs_distance_error_m},
                     {"good_fraction", r.good_fraction}});
  }
  return nlohmann::json{{"tasks", tasks}, {"passed", passed}, {"total", results.size()}}.dump(2) +
         "\n";
}

void WriteRunFolder(const std::string& dir, const Config& config, const Map& map,
                    const TrainResult& result, double wall_time_s,
                    const std::vector<TaskResult>& eval, const RunSpec* spec) {
  const std::filesystem::path out(dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(dir, "a folder that can be created (" + ec.message() + ")");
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
  };
  WriteFileAtomic((out / "summary.json").string(), summary.dump(2) + "\n");
  if (spec != nullptr) {
    nlohmann::json settings = nlohmann::json::array();
    for (const auto& [k, v] : spec->settings) settings.push_back({k, v});
    nlohmann::json passes = nlohmann::json::array();
    for (const auto& t : eval) passes.push_back({t.name, t.success});
    const nlohmann::json run = {{"run", spec->run},
                                {"combo", spec->combo},
                                {"settings", settings},
                                {"seed", config.train.seed},
                                {"converged", result.converged},
                                {"converged_episode", result.converged_episode},
                                {"episodes", result.episodes.size()},
                                {"total_steps", result.total_steps},
                                {"wall_time_s", wall_time_s},
                                {"eval", passes}};
    // Written last: a folder with run.json is a finished run.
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
  return r;
}

}  // namespace wallfollow
