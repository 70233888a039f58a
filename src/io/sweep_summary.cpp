#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/run_store.hpp>
#include <wallfollow/text.hpp>

// A sweep's summaries: runs.csv, curve.csv and sweep.json from the records of its runs.
namespace wallfollow {
namespace {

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
  WriteFileAtomic((out / "sweep.json").string(),
                  summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace wallfollow
