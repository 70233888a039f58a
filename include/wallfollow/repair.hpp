#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/map.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/wall_index.hpp>

namespace wallfollow {

// Which courses a table repair runs on (train.repair_on): never evaluation courses.
enum class RepairSuite {
  kTrain,     // the generated training courses (train.suite)
  kValidate,  // the validation courses (validate.suite)
  kBoth,      // both, training courses first
};
RepairSuite ParseRepairSuite(const std::string& name);  // throws InputError("", expectation)
const char* RepairSuiteName(RepairSuite s);

// Table repair by direct search after TD learning (train.repair*): the kept table's greedy
// actions are changed one state at a time where a greedy run on a repair course fails, and a
// change is kept only if the courses passed rise and none passed before is lost.
struct RepairConfig {
  std::uint64_t budget = 0;  // control steps the search may simulate (0: off)
  int window = 30;           // steps before a failure whose states are candidates
  int alternatives = 8;      // other actions tried per candidate state, best Q value first
  // Changes made together for one failing case: when no single change makes it pass, the one
  // under which its run lasts longest is kept for now and the new run's tail tried on top of it.
  int depth = 1;
  RepairSuite on = RepairSuite::kTrain;
  bool noisy = true;  // runs with the validation checks' range noise and dropout (false: none)
  // Runs per course, each with its own fixed noise draw; the second and later start from the
  // task's start jittered by env.start_jitter and env.start_jitter_yaw.
  int draws = 1;
};

// One greedy run a repair judges a table by: a task of a map, with a fixed noise seed (so that
// a run is a function of the table's actions in the states it visits, even with noise).
struct RepairCase {
  const WallIndex* index = nullptr;  // the map's, not owned
  Task task;                         // a task of that map (its start may be jittered)
  std::uint64_t seed = 0;            // the noise seed of its run
};

// A greedy action changed by the repair.
struct RepairChange {
  int state = 0;
  int from = 0, to = 0;  // the greedy action before and after
  int fixed = 0;         // the case whose failure proposed it
  int gained = 0;        // cases passed more after it (and the changes made with it)
};

struct RepairResult {
  bool ran = false;
  int cases = 0;
  int passed_before = 0, passed_after = 0;
  int trials = 0;                     // changes tried
  std::int64_t steps = 0;             // control steps simulated
  bool budget_spent = false;          // stopped by the budget, not for want of candidates
  std::vector<RepairChange> changes;  // in the order they were made
};

// Repairs `q` in place on `cases` under `env` (its noise settings included): greedy runs of
// every case, then, for each failing case in turn, the states of its last `window` steps (the
// latest first) each with its `alternatives` next-best actions (by Q value) made greedy. A change
// is kept when that case then passes and every case that passed still does: only cases whose run
// visited the state can change, so only they are run again. Kept changes swap the new action's Q
// value with the old greedy one's, so that `q` stays a table whose argmax is the repaired policy.
// With `depth` > 1, a case that no single change makes pass keeps the change under which it
// lasts longest and tries the new run's tail on top of it (up to `depth` changes, kept together
// or not at all). Sweeps over the failing cases until one changes nothing or `budget` steps are
// simulated. Deterministic: the result depends on (q, cases, env, config) only. Not for the step
// loop: it allocates (a run's tail, the tables tried).
RepairResult RepairTable(QTable& q, const std::vector<RepairCase>& cases, const EnvConfig& env,
                         const RepairConfig& config);

}  // namespace wallfollow
