// action-search: whether any sequence of the nine actions, or any one table over the 81 states,
// can pass the given courses on the deterministic simulator (docs/learning-study.md, "Is the 1.5x
// speed set feasible"). A study tool, not part of the step loop: it is built beside the programs
// and not installed.
//
// Two searches, both on the clean simulator (no range noise, no dropout, no actuation noise):
// - a beam search over action sequences at the control period, per task: every survivor of a
//   step is expanded by all nine actions, collisions pruned, duplicates (same 1 cm cell and 2
//   degree heading bucket) merged and --beam poses kept: half spread over 10 cm cells and 30
//   degree buckets, the rest the nearest the goal by geodesic distance (a Dijkstra over 5 cm
//   cells at least env.collision_distance from every wall);
// - a depth-first search over tables: the courses are run one after the other with one partial
//   table, and the first time a state is met every action is tried in it (the --order table's
//   ranking first), backtracking on a collision or a timeout. A table it finds is replayed from
//   the task starts by the evaluator (EvaluateTask), which is what a pass means.
// A node of either search restarts the simulator at its pose (Env::ResetTo): with no contact
// before a collision the body's motion is kinematic, so this equals continuing the run up to the
// float rounding of the pose; the found sequences and tables are replayed exactly to check.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <queue>
#include <string>
#include <unordered_set>
#include <vector>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/suite.hpp>

namespace wf = wallfollow;

namespace {

constexpr char kUsage[] =
    R"(Usage: action-search --maps F,F,... [--set KEY=VALUE]... [--beam N] [--table]
                     [--order F] [--budget STEPS] [--write F] [--tasks NAME,...]
Searches action sequences (and with --table one table over all the courses) for the tasks of the
given maps on the clean simulator of the default recipe with the --set changes.
  --beam N       poses kept per step of the sequence search [500]
  --table        also search one table passing every task, depth first
  --order F      a Q-table CSV (report action names) whose ranking of actions is tried first
  --budget N     simulated steps the table search may spend [20000000]
  --write F      write the table found to F (CSV, the configuration's action names)
  --tasks N,...  only these tasks (names, e.g. dead_end-900015 of a generated suite)
)";

constexpr double kCell = 0.05;       // meters, grid of the geodesic distance
constexpr double kPad = 2.0;         // meters, the grid beyond the map's bounds (open maps)
constexpr double kMergeCell = 0.01;  // meters, position quantum of the merge key
constexpr int kYawBuckets = 180;     // heading buckets of the merge key (2 degrees)
constexpr double kInf = std::numeric_limits<double>::infinity();

// Geodesic distance to a task's goal over the cells a robot centre can occupy.
class Geodesic {
 public:
  Geodesic(const wf::Map& map, const wf::WallIndex& index, const wf::Task& task, double clear)
      : lower_{map.lower.x - kPad, map.lower.y - kPad} {
    nx_ = static_cast<int>(std::ceil((map.upper.x - map.lower.x + 2 * kPad) / kCell)) + 1;
    ny_ = static_cast<int>(std::ceil((map.upper.y - map.lower.y + 2 * kPad) / kCell)) + 1;
    dist_.assign(static_cast<size_t>(nx_) * ny_, kInf);
    std::vector<char> free(dist_.size());
    // A cell is free when some point of it may be: its centre within half a diagonal.
    const double relax = kCell * std::numbers::sqrt2 / 2;
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        const wf::Vec2 c{lower_.x + i * kCell, lower_.y + j * kCell};
        const int k = j * nx_ + i;
        free[k] = index.Clearance(c) >= clear - relax;
        if (free[k] &&
            std::hypot(c.x - task.goal.center.x, c.y - task.goal.center.y) <= task.goal.radius) {
          dist_[k] = 0;
          open.push({0.0, k});
        }
      }
    }
    while (!open.empty()) {
      const auto [d, k] = open.top();
      open.pop();
      if (d > dist_[k]) continue;
      const int i = k % nx_, j = k / nx_;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int a = i + di, b = j + dj;
          if ((di == 0 && dj == 0) || a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
          const int n = b * nx_ + a;
          const double nd = d + kCell * std::hypot(di, dj);
          if (free[n] && nd < dist_[n]) {
            dist_[n] = nd;
            open.push({nd, n});
          }
        }
      }
    }
  }
  int Cell(const wf::Pose& p) const {
    const int i = std::clamp(static_cast<int>(std::lround((p.x - lower_.x) / kCell)), 0, nx_ - 1);
    const int j = std::clamp(static_cast<int>(std::lround((p.y - lower_.y) / kCell)), 0, ny_ - 1);
    return j * nx_ + i;
  }
  double At(const wf::Pose& p) const { return dist_[Cell(p)]; }

 private:
  wf::Vec2 lower_;
  int nx_ = 0, ny_ = 0;
  std::vector<double> dist_;
};

// A pose's cell of `size` meters and heading bucket of 2 pi / `buckets`, as one key.
std::int64_t PoseKey(const wf::Pose& p, double size, int buckets) {
  const auto i = static_cast<std::int64_t>(std::lround(p.x / size));
  const auto j = static_cast<std::int64_t>(std::lround(p.y / size));
  const double turn = p.yaw / (2 * std::numbers::pi);
  const int bucket = static_cast<int>(std::floor((turn - std::floor(turn)) * buckets)) % buckets;
  return ((i * 2000003) + j) * buckets + bucket;
}

bool InGoal(const wf::Task& task, const wf::Pose& p) {
  return std::hypot(p.x - task.goal.center.x, p.y - task.goal.center.y) <= task.goal.radius;
}

int MaxSteps(const wf::Task& task, const wf::EnvConfig& env) {
  return static_cast<int>(std::ceil(task.time_limit / env.world.control_period - 1e-9));
}

// Replays `actions` from the task's start through the evaluator.
wf::TaskResult Replay(wf::Env& env, const wf::Task& task, const std::vector<int>& actions) {
  size_t next = 0;
  const wf::ActionSet set = env.config().actions;
  const wf::Controller replay = [&](const wf::Observation&) {
    const int a = next < actions.size() ? actions[next++] : 4;
    return wf::Command{set.v(a), set.w(a)};
  };
  return wf::EvaluateTask(env, replay, task, 0, false);
}

struct Node {
  wf::Pose pose;
  int parent = -1;  // index into the previous step's nodes
  int action = -1;
  double score = 0;  // meters to the goal, geodesic
};

struct BeamOutcome {
  bool found = false;
  int steps = 0;             // of the found sequence, or the last step with a survivor
  double best_left = kInf;   // meters, geodesic, nearest any survivor came to the goal
  double start_left = kInf;  // meters, geodesic, from the start
  std::int64_t simulated = 0;
  std::vector<int> actions;
};

std::vector<int> Unwind(const std::vector<std::vector<Node>>& layers, int last) {
  std::vector<int> actions;
  for (int d = static_cast<int>(layers.size()) - 1; d >= 1; --d) {
    actions.push_back(layers[d][last].action);
    last = layers[d][last].parent;
  }
  std::reverse(actions.begin(), actions.end());
  return actions;
}

// The next beam: duplicates merged (the nearest of each 1 cm cell and 2 degree bucket), then up to
// half the beam spread over 10 cm cells and 30 degree buckets (the nearest of each), the rest the
// nearest left; sorted nearest first.
std::vector<Node> Select(std::vector<Node> next, int beam) {
  std::stable_sort(next.begin(), next.end(),
                   [](const Node& a, const Node& b) { return a.score < b.score; });
  std::unordered_set<std::int64_t> fine, coarse;
  std::vector<Node> unique, kept;
  for (const Node& c : next) {
    if (fine.insert(PoseKey(c.pose, kMergeCell, kYawBuckets)).second) unique.push_back(c);
  }
  std::vector<char> taken(unique.size(), 0);
  for (size_t k = 0; k < unique.size() && static_cast<int>(kept.size()) < beam / 2; ++k) {
    if (coarse.insert(PoseKey(unique[k].pose, 10 * kMergeCell, kYawBuckets / 15)).second) {
      kept.push_back(unique[k]);
      taken[k] = 1;
    }
  }
  for (size_t k = 0; k < unique.size() && static_cast<int>(kept.size()) < beam; ++k) {
    if (!taken[k]) kept.push_back(unique[k]);
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const Node& a, const Node& b) { return a.score < b.score; });
  return kept;
}

BeamOutcome BeamSearch(wf::Env& env, const wf::Map& map, const wf::WallIndex& index,
                       const wf::Task& task, int beam) {
  const Geodesic geo(map, index, task, env.config().collision_distance);
  BeamOutcome out;
  out.start_left = geo.At(task.start);
  std::vector<std::vector<Node>> layers{{Node{task.start, -1, -1, out.start_left}}};
  const int max_steps = MaxSteps(task, env.config());
  for (int step = 1; step <= max_steps; ++step) {
    std::vector<Node> next;
    const auto& layer = layers.back();
    for (int n = 0; n < static_cast<int>(layer.size()); ++n) {
      for (int a = 0; a < wf::kNumActions; ++a) {
        env.ResetTo(layer[n].pose);
        const wf::StepResult r = env.Step(a);
        ++out.simulated;
        if (r.collided) continue;
        next.push_back({env.pose(), n, a, geo.At(env.pose())});
        if (InGoal(task, env.pose())) {
          layers.push_back(std::move(next));
          out.found = true;
          out.steps = step;
          out.best_left = 0;
          out.actions = Unwind(layers, static_cast<int>(layers.back().size()) - 1);
          return out;
        }
      }
    }
    std::vector<Node> kept = Select(std::move(next), beam);
    if (kept.empty()) break;
    out.steps = step;
    out.best_left = std::min(out.best_left, kept.front().score);
    layers.push_back(std::move(kept));
  }
  return out;
}

// Depth-first search for one table that passes every task in order.
class TableSearch {
 public:
  struct Course {
    wf::Env* env;
    const wf::Task* task;
  };
  TableSearch(std::vector<Course> courses, const wf::QTable& order, std::int64_t budget)
      : courses_(std::move(courses)), order_(order), budget_(budget) {
    table_.fill(-1);
  }
  // Whether a table was found; table() holds it (unvisited states -1).
  bool Run() { return Continue(0, courses_[0].task->start, 0); }
  const std::array<int, wf::kNumStates>& table() const { return table_; }
  std::int64_t simulated() const { return simulated_; }
  std::int64_t branches() const { return branches_; }
  bool exhausted() const { return simulated_ >= budget_; }
  int deepest_course() const { return deepest_; }

 private:
  std::array<int, wf::kNumActions> Ranking(int state) const {
    std::array<int, wf::kNumActions> r{};
    for (int a = 0; a < wf::kNumActions; ++a) r[a] = a;
    std::stable_sort(r.begin(), r.end(),
                     [&](int a, int b) { return order_.at(state, a) > order_.at(state, b); });
    return r;
  }
  // Continues course `c` from `pose` after `steps` steps with the current partial table.
  bool Continue(size_t c, wf::Pose pose, int steps) {
    deepest_ = std::max(deepest_, static_cast<int>(c));
    wf::Env& env = *courses_[c].env;
    const wf::Task& task = *courses_[c].task;
    const int max_steps = MaxSteps(task, env.config());
    int state = env.ResetTo(pose).state();
    while (steps < max_steps && simulated_ < budget_) {
      if (table_[state] < 0) {
        for (const int a : Ranking(state)) {
          ++branches_;
          table_[state] = a;
          if (Continue(c, pose, steps)) return true;
          if (simulated_ >= budget_) break;
        }
        table_[state] = -1;
        return false;
      }
      const wf::StepResult r = env.Step(table_[state]);
      ++simulated_;
      ++steps;
      if (r.collided) return false;
      pose = env.pose();
      if (InGoal(task, pose)) {
        return c + 1 == courses_.size() || Continue(c + 1, courses_[c + 1].task->start, 0);
      }
      state = r.observation->state();
    }
    return false;
  }

  std::vector<Course> courses_;
  const wf::QTable& order_;
  std::int64_t budget_;
  std::array<int, wf::kNumStates> table_{};
  std::int64_t simulated_ = 0, branches_ = 0;
  int deepest_ = 0;
};

struct Options {
  std::string maps;
  std::vector<std::string> sets;
  int beam = 500;
  bool table = false;
  std::string order;
  std::int64_t budget = 20000000;
  std::string write;
  std::string tasks;  // comma-separated names; empty: every task
};

Options Parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string flag = argv[k];
    if (flag == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    if (flag == "--table") {
      o.table = true;
      continue;
    }
    if (k + 1 >= argc) throw wf::InputError(flag, "a value after it (--help)");
    const std::string value = argv[++k];
    if (flag == "--maps") {
      o.maps = value;
    } else if (flag == "--set") {
      o.sets.push_back(value);
    } else if (flag == "--beam") {
      o.beam = std::stoi(value);
    } else if (flag == "--order") {
      o.order = value;
    } else if (flag == "--budget") {
      o.budget = std::stoll(value);
    } else if (flag == "--write") {
      o.write = value;
    } else if (flag == "--tasks") {
      o.tasks = "," + value + ",";
    } else {
      throw wf::InputError(flag, "a known option (--help)");
    }
  }
  if (o.maps.empty()) throw wf::InputError("--maps", "one or more map files");
  return o;
}

wf::QTable OrderTable(const std::string& path, const wf::ActionSet& actions) {
  wf::QTable q;
  if (path.empty()) return q;
  try {
    return wf::LoadQTable(path, actions);
  } catch (const wf::InputError&) {
    return wf::LoadQTable(path, wf::ActionSet{});  // a table named by the report's speeds
  }
}

int Run(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  wf::ConfigSources sources;
  sources.sets = o.sets;
  wf::Config config = wf::ResolveConfig(sources);
  config.env.lidar.noise_stddev = 0;
  config.env.lidar.dropout = 0;
  config.env.v_noise = 0;
  config.env.w_noise = 0;
  const wf::Suite suite = wf::Suite::Load(o.maps, "--maps", config.index);
  std::vector<std::unique_ptr<wf::Env>> envs;
  std::vector<TableSearch::Course> courses;
  std::printf("task, sequence found, steps, geodesic m from start, nearest m left, simulated\n");
  for (size_t m = 0; m < suite.size(); ++m) {
    envs.push_back(std::make_unique<wf::Env>(suite.index(m), config.env));
    for (const wf::Task& task : suite.map(m).tasks) {
      if (!o.tasks.empty() && o.tasks.find("," + task.name + ",") == std::string::npos) continue;
      courses.push_back({envs.back().get(), &task});
      const BeamOutcome b = BeamSearch(*envs.back(), suite.map(m), suite.index(m), task, o.beam);
      bool replayed = false;
      if (b.found) replayed = Replay(*envs.back(), task, b.actions).success;
      std::printf("%s, %s, %d, %.2f, %.2f, %lld\n", task.name.c_str(),
                  b.found ? (replayed ? "yes (replayed)" : "yes (replay FAILED)") : "no", b.steps,
                  b.start_left, b.best_left, static_cast<long long>(b.simulated));
      std::fflush(stdout);
    }
  }
  if (!o.table || courses.empty()) return 0;
  const wf::QTable order = OrderTable(o.order, config.env.actions);
  TableSearch search(courses, order, o.budget);
  const bool found = search.Run();
  std::printf("table search: %s after %lld simulated steps, %lld branches (deepest course %d)\n",
              found ? "found" : (search.exhausted() ? "budget spent" : "none exists"),
              static_cast<long long>(search.simulated()), static_cast<long long>(search.branches()),
              search.deepest_course() + 1);
  if (!found) return 0;
  wf::QTable q = order;
  int assigned = 0;
  for (int s = 0; s < wf::kNumStates; ++s) {
    if (search.table()[s] < 0) continue;
    ++assigned;
    for (int a = 0; a < wf::kNumActions; ++a) q.at(s, a) = a == search.table()[s] ? 1 : 0;
  }
  std::printf("states assigned: %d; replayed by the evaluator:", assigned);
  for (const auto& c : courses) {
    const wf::TaskResult r = wf::EvaluateTask(*c.env, q, *c.task);
    std::printf(" %s %s", c.task->name.c_str(), r.success ? "PASS" : "FAIL");
  }
  std::printf("\n");
  for (int s = 0; s < wf::kNumStates; ++s) {
    if (search.table()[s] >= 0) {
      std::printf("  %s -> %s\n", wf::StateName(s).c_str(),
                  wf::ActionName(config.env.actions, search.table()[s]).c_str());
    }
  }
  if (!o.write.empty()) wf::SaveQTable(q, config.env.actions, o.write);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const wf::InputError& e) {
    std::fprintf(stderr, "action-search: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "action-search: %s\n", e.what());
    return 2;
  }
}
