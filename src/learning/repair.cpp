#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <wallfollow/error.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/repair.hpp>

namespace wallfollow {

RepairSuite ParseRepairSuite(const std::string& name) {
  if (name == "train") return RepairSuite::kTrain;
  if (name == "validate") return RepairSuite::kValidate;
  if (name == "both") return RepairSuite::kBoth;
  throw InputError("", "train, validate or both");
}

const char* RepairSuiteName(RepairSuite s) {
  switch (s) {
    case RepairSuite::kTrain:
      return "train";
    case RepairSuite::kValidate:
      return "validate";
    case RepairSuite::kBoth:
      return "both";
  }
  return "?";
}

namespace {

// A case's greedy run under some table: whether it passed, the action taken in each state it
// visited, and for a failure the distinct states of its last steps, the latest first.
struct CaseRun {
  bool success = false;
  int steps = 0;
  std::array<std::int16_t, kNumStates> action{};  // -1: not visited
  std::vector<std::int16_t> tail;
};

// Makes `a` the greedy action of state `s`, swapping its value with the old greedy action's.
void MakeGreedy(QTable& q, int s, int a) {
  const int g = q.Greedy(s);
  if (g == a) return;
  std::swap(q.at(s, a), q.at(s, g));
  // An earlier action with the same largest value would still win the tie: a step above it
  // that a CSV round trip keeps (a denormal next to 0 would not load).
  if (q.Greedy(s) != a) q.at(s, a) += 1e-6 * std::max(1.0, std::abs(q.at(s, a)));
}

class Runner {
 public:
  Runner(const std::vector<RepairCase>& cases, const EnvConfig& env, int window)
      : cases_(cases), config_(env), window_(std::max(window, 1)) {
    ring_.assign(static_cast<size_t>(window_), -1);
  }

  CaseRun Run(const QTable& q, size_t k) {
    CaseRun out;
    out.action.fill(-1);
    int n = 0;
    const ActionSet& actions = config_.actions;
    const Controller greedy = [&](const Observation& o) {
      const int s = o.state();
      const int a = q.Greedy(s);
      out.action[static_cast<size_t>(s)] = static_cast<std::int16_t>(a);
      ring_[static_cast<size_t>(n % window_)] = static_cast<std::int16_t>(s);
      ++n;
      return Command{actions.v(a), actions.w(a)};
    };
    const RepairCase& c = cases_[k];
    const TaskResult r = EvaluateTask(EnvOf(c.index), greedy, c.task, c.seed, false);
    steps_ += r.steps;
    out.success = r.success;
    out.steps = r.steps;
    if (!out.success) {
      for (int i = 0; i < std::min(n, window_); ++i) {
        const std::int16_t s = ring_[static_cast<size_t>((n - 1 - i) % window_)];
        if (std::find(out.tail.begin(), out.tail.end(), s) == out.tail.end()) out.tail.push_back(s);
      }
    }
    return out;
  }
  std::int64_t steps() const { return steps_; }

 private:
  Env& EnvOf(const WallIndex* index) {
    for (auto& [i, e] : envs_) {
      if (i == index) return *e;
    }
    envs_.emplace_back(index, std::make_unique<Env>(*index, config_));
    return *envs_.back().second;
  }

  const std::vector<RepairCase>& cases_;
  EnvConfig config_;
  int window_;
  std::vector<std::int16_t> ring_;
  std::vector<std::pair<const WallIndex*, std::unique_ptr<Env>>> envs_;
  std::int64_t steps_ = 0;
};

int CountPassed(const std::vector<CaseRun>& runs) {
  return static_cast<int>(
      std::count_if(runs.begin(), runs.end(), [](const CaseRun& r) { return r.success; }));
}

class Repairer {
 public:
  Repairer(QTable& q, const std::vector<RepairCase>& cases, const EnvConfig& env,
           const RepairConfig& config, RepairResult& res)
      : q_(q),
        cases_(cases),
        config_(config),
        res_(res),
        runner_(cases, env, config.window),
        budget_(static_cast<std::int64_t>(
            std::min<std::uint64_t>(config.budget, std::numeric_limits<std::int64_t>::max()))) {}

  void Run() {
    runs_.resize(cases_.size());
    for (size_t k = 0; k < cases_.size(); ++k) runs_[k] = runner_.Run(q_, k);
    res_.passed_before = CountPassed(runs_);
    bool changed = true;
    while (changed && !Spent()) {
      changed = false;
      for (size_t i = 0; i < cases_.size() && !Spent(); ++i) {
        if (!runs_[i].success) changed = Fix(i) || changed;
      }
    }
    res_.passed_after = CountPassed(runs_);
    res_.steps = runner_.steps();
    res_.budget_spent = Spent();
  }

 private:
  bool Spent() const { return runner_.steps() >= budget_; }

  // The other actions of state `s` under `q`, best value first, at most config.alternatives.
  std::vector<int> Alternatives(const QTable& q, int s) const {
    const int g = q.Greedy(s);
    std::vector<int> order;
    for (int a = 0; a < kNumActions; ++a) {
      if (a != g) order.push_back(a);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return q.at(s, a) > q.at(s, b); });
    order.resize(std::min(order.size(), static_cast<size_t>(std::max(config_.alternatives, 0))));
    return order;
  }

  // Tries to make failing case i pass: single changes of the states in its run's tail; with
  // config.depth > 1, when none passes, the change that made the run last longest is kept for
  // now and the states of the new run's tail are tried on top of it, up to `depth` changes.
  bool Fix(size_t i) {
    QTable base = q_;
    CaseRun current = runs_[i];
    std::vector<RepairChange> chain;
    for (int level = 0; level < std::max(config_.depth, 1) && !Spent(); ++level) {
      std::optional<std::pair<QTable, CaseRun>> longest;
      RepairChange longest_change;
      for (const std::int16_t s : current.tail) {
        for (const int a : Alternatives(base, s)) {
          if (Spent()) return false;
          ++res_.trials;
          QTable changed = base;
          MakeGreedy(changed, s, a);
          CaseRun r = runner_.Run(changed, i);
          const RepairChange change{s, base.Greedy(s), a, static_cast<int>(i), 0};
          if (r.success) {
            std::vector<RepairChange> all = chain;
            all.push_back(change);
            if (Accept(i, changed, std::move(r), all)) return true;
            continue;
          }
          if (r.steps > current.steps && (!longest || r.steps > longest->second.steps)) {
            longest.emplace(changed, std::move(r));
            longest_change = change;
          }
        }
      }
      if (!longest) return false;
      base = longest->first;
      current = std::move(longest->second);
      chain.push_back(longest_change);
    }
    return false;
  }

  // Keeps table `changed` (the changes `chain` on q_) under which case i passes (`ri`), if every
  // case that passed still does: only the runs that visited a changed state can differ, so only
  // they are run again (those that passed first: a loss rejects it).
  bool Accept(size_t i, const QTable& changed, CaseRun ri, std::vector<RepairChange>& chain) {
    trial_.clear();
    trial_.emplace_back(i, std::move(ri));
    int gained = 1;
    for (int pass = 0; pass < 2; ++pass) {
      for (size_t j = 0; j < cases_.size(); ++j) {
        if (j == i || runs_[j].success != (pass == 0)) continue;
        const bool visited = std::any_of(chain.begin(), chain.end(), [&](const RepairChange& c) {
          return runs_[j].action[static_cast<size_t>(c.state)] >= 0;
        });
        if (!visited) continue;
        if (Spent()) return false;  // a change that cannot be checked within the budget
        CaseRun rj = runner_.Run(changed, j);
        if (runs_[j].success && !rj.success) return false;
        if (!runs_[j].success && rj.success) ++gained;
        trial_.emplace_back(j, std::move(rj));
      }
    }
    q_ = changed;
    for (auto& [j, r] : trial_) runs_[j] = std::move(r);
    for (RepairChange& c : chain) {
      c.gained = gained;
      res_.changes.push_back(c);
    }
    return true;
  }

  QTable& q_;
  const std::vector<RepairCase>& cases_;
  const RepairConfig& config_;
  RepairResult& res_;
  Runner runner_;
  std::int64_t budget_;
  std::vector<CaseRun> runs_;
  std::vector<std::pair<size_t, CaseRun>> trial_;
};

}  // namespace

RepairResult RepairTable(QTable& q, const std::vector<RepairCase>& cases, const EnvConfig& env,
                         const RepairConfig& config) {
  RepairResult res;
  if (config.budget == 0 || cases.empty()) return res;
  res.ran = true;
  res.cases = static_cast<int>(cases.size());
  Repairer(q, cases, env, config, res).Run();
  return res;
}

}  // namespace wallfollow
