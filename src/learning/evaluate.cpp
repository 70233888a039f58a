#include <cassert>
#include <cmath>
#include <nlohmann/json.hpp>
#include <wallfollow/evaluate.hpp>

namespace wallfollow {

Controller GreedyController(const QTable& q, const ActionSet& actions) {
  return [&q, actions](const Observation& o) {
    const int a = q.Greedy(o.state());
    return Command{actions.v(a), actions.w(a)};
  };
}

Controller PdController(const PdConfig& config) {
  return [config](const Observation& o) { return PdWallFollower(config, o); };
}

std::string FamilyOf(const std::string& task_name) {
  return task_name.substr(0, task_name.find('-'));
}

TaskResult EvaluateTask(Env& env, const Controller& controller, const Task& task,
                        std::uint64_t seed, bool keep_trajectory, const StepObserver& observer) {
  TaskResult r;
  r.name = task.name;
  r.family = FamilyOf(task.name);
  const Observation* obs = &env.ResetTo(task.start, seed);
  if (observer) observer(env, Command{}, nullptr);
  Pose pose = env.pose();
  if (keep_trajectory) r.trajectory.push_back(pose);
  const double dt = env.config().world.control_period;
  const int max_steps = static_cast<int>(std::ceil(task.time_limit / dt - 1e-9));
  const double target = TargetWallDistance(env.config().perception);
  double error_sum = 0;
  int error_count = 0, good = 0;
  const auto in_goal = [&](const Pose& p) {
    return std::hypot(p.x - task.goal.center.x, p.y - task.goal.center.y) <= task.goal.radius;
  };
  while (r.steps < max_steps) {
    const Command cmd = controller(*obs);
    const StepResult s = env.StepCommand(cmd.v, cmd.w);
    if (observer) observer(env, cmd, &s);
    obs = s.observation;
    ++r.steps;
    const Pose next = env.pose();
    r.distance_m += std::hypot(next.x - pose.x, next.y - pose.y);
    pose = next;
    if (keep_trajectory) r.trajectory.push_back(pose);
    if (std::isfinite(obs->right)) {
      error_sum += std::abs(obs->right - target);
      ++error_count;
    }
    if (obs->right_bin == DistanceBin::kGood) ++good;
    if (s.collided) {
      r.collided = true;
      break;
    }
    if (in_goal(pose)) {
      r.reached_goal = true;
      break;
    }
  }
  r.success = r.reached_goal && !r.collided;
  r.sim_time_s = r.steps * dt;
  r.mean_abs_distance_error_m = error_count > 0 ? error_sum / error_count : 0.0;
  r.good_fraction = r.steps > 0 ? static_cast<double>(good) / r.steps : 0.0;
  return r;
}

TaskResult EvaluateTask(Env& env, const QTable& q, const Task& task, std::uint64_t seed) {
  return EvaluateTask(env, GreedyController(q, env.config().actions), task, seed);
}

std::vector<TaskResult> EvaluateAll(Env& env, const QTable& q, const std::vector<Task>& tasks,
                                    std::uint64_t seed) {
  std::vector<TaskResult> out;
  for (size_t k = 0; k < tasks.size(); ++k) {
    out.push_back(EvaluateTask(env, q, tasks[k], DeriveSeed(seed, k)));
  }
  return out;
}

Scorecard Score(const std::vector<TaskResult>& results) {
  Scorecard s;
  double error = 0;
  for (const TaskResult& r : results) {
    PassCount& f = s.families[r.family];
    f.passed += r.success ? 1 : 0;
    ++f.total;
    s.all.passed += r.success ? 1 : 0;
    ++s.all.total;
    s.collisions += r.collided ? 1 : 0;
    s.steps += r.steps;
    error += r.mean_abs_distance_error_m;
  }
  s.mean_abs_distance_error_m = results.empty() ? 0.0 : error / static_cast<double>(results.size());
  double worst = 2.0;
  for (const auto& [name, count] : s.families) {
    if (count.rate() < worst) {
      worst = count.rate();
      s.worst_family = name;
    }
  }
  return s;
}

SpeedComparison CompareSpeed(const std::vector<TaskResult>& policy,
                             const std::vector<TaskResult>& reference) {
  assert(policy.size() == reference.size());
  SpeedComparison c;
  for (size_t k = 0; k < policy.size(); ++k) {
    if (!policy[k].success || !reference[k].success) continue;
    ++c.both_passed;
    c.speed_sum += policy[k].mean_speed_mps();
    c.reference_sum += reference[k].mean_speed_mps();
    c.time_sum += policy[k].sim_time_s;
    c.reference_time_sum += reference[k].sim_time_s;
  }
  return c;
}

namespace {

nlohmann::json TimeToGoal(const TaskResult& r) {
  return r.success ? nlohmann::json(r.time_to_goal_s()) : nlohmann::json(nullptr);
}

}  // namespace

std::string EvalKey(const std::vector<TaskResult>& results, size_t k) {
  for (size_t j = 0; j < k; ++j) {
    if (results[j].name == results[k].name) return results[k].set + "/" + results[k].name;
  }
  return results[k].name;
}

std::string EvalJson(const std::vector<TaskResult>& results, bool families,
                     const std::vector<TaskResult>* reference) {
  assert(reference == nullptr || reference->size() == results.size());
  nlohmann::json tasks = nlohmann::json::array();
  int passed = 0;
  for (size_t k = 0; k < results.size(); ++k) {
    const TaskResult& r = results[k];
    passed += r.success ? 1 : 0;
    nlohmann::json t = {{"name", r.name},
                        {"success", r.success},
                        {"collided", r.collided},
                        {"reached_goal", r.reached_goal},
                        {"steps", r.steps},
                        {"sim_time_s", r.sim_time_s},
                        {"distance_m", r.distance_m},
                        {"mean_abs_distance_error_m", r.mean_abs_distance_error_m},
                        {"good_fraction", r.good_fraction},
                        {"mean_speed_mps", r.mean_speed_mps()},
                        {"time_to_goal_s", TimeToGoal(r)}};
    if (families) t["family"] = r.family;
    if (!r.set.empty()) t["set"] = r.set;
    if (reference != nullptr) {
      const TaskResult& p = (*reference)[k];
      t["pd"] = {{"success", p.success},
                 {"collided", p.collided},
                 {"mean_speed_mps", p.mean_speed_mps()},
                 {"time_to_goal_s", TimeToGoal(p)}};
    }
    tasks.push_back(t);
  }
  nlohmann::json j = {{"tasks", tasks}, {"passed", passed}, {"total", results.size()}};
  if (reference != nullptr) {
    const SpeedComparison c = CompareSpeed(results, *reference);
    int pd_passed = 0, passed_where_pd = 0;
    for (size_t k = 0; k < results.size(); ++k) {
      pd_passed += (*reference)[k].success ? 1 : 0;
      passed_where_pd += (*reference)[k].success && results[k].success ? 1 : 0;
    }
    j["pd"] = {{"passed", pd_passed},
               {"passed_where_pd_passes", passed_where_pd},
               {"both_passed", c.both_passed},
               {"speed_sum_mps", c.speed_sum},
               {"pd_speed_sum_mps", c.reference_sum},
               {"speed_ratio", c.ratio()},
               {"time_to_goal_sum_s", c.time_sum},
               {"pd_time_to_goal_sum_s", c.reference_time_sum}};
  }
  if (families) {
    const Scorecard s = Score(results);
    nlohmann::json f = nlohmann::json::object();
    for (const auto& [name, c] : s.families) {
      f[name] = {{"passed", c.passed}, {"total", c.total}, {"pass_rate", c.rate()}};
    }
    j["pass_rate"] = s.all.rate();
    j["families"] = f;
    j["worst_family"] = s.worst_family;
    j["collisions"] = s.collisions;
    j["collisions_per_10k_steps"] = s.collisions_per_10k_steps();
    j["mean_abs_distance_error_m"] = s.mean_abs_distance_error_m;
  }
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace wallfollow
