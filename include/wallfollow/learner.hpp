#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <wallfollow/qtable.hpp>
#include <wallfollow/rng.hpp>

namespace wallfollow {

// The tabular TD rule. kQLearning is Algorithm 1 of the report.
enum class LearningRule {
  kQLearning,      // target r + gamma max_a Q(s', a)
  kSarsa,          // target r + gamma Q(s', a'), a' the action the policy takes next
  kExpectedSarsa,  // target r + gamma E_pi[Q(s', .)] under the epsilon-greedy policy
  kDoubleQ,        // two tables, each updated towards the other's value of its own argmax
};
LearningRule ParseLearningRule(const std::string& name);  // throws InputError("", expectation)
const char* LearningRuleName(LearningRule rule);

struct LearnerConfig {
  double alpha = 0.2;  // learning rate
  double gamma = 0.9;  // discount factor
  LearningRule rule = LearningRule::kQLearning;
  // Step size of an entry's first updates: max(alpha, alpha_start / n) at its n-th update (0: off,
  // alpha throughout). 1 makes the early estimates sample means of their targets.
  double alpha_start = 0.0;
  // Eligibility-trace decay, 0..1 (0: one-step TD, the report's). With lambda > 0 the rule q is
  // Watkins's Q(lambda), whose trace is cut after an exploratory action, and sarsa is
  // Sarsa(lambda); both with replacing traces. The other rules take no trace.
  double lambda = 0.0;
};

// Replacing eligibility traces (Singh & Sutton 1996) over the table's entries: the weight with
// which each entry takes the current TD error. Entries whose weight decays below kTraceCutoff
// drop out, so an update touches only the last few dozen (state, action) pairs. Fixed size: it
// never allocates.
struct EligibilityTraces {
  static constexpr double kTraceCutoff = 1e-4;            // weights below it are dropped (set to 0)
  std::array<double, kNumStates * kNumActions> weight{};  // 0..1 per entry
  std::array<std::int16_t, kNumStates * kNumActions> active{};  // the entries of weight > 0
  int count = 0;                                                // entries in `active`

  // Zeroes every weight (the start of an episode).
  void Clear();
};

// What a learner holds: the table it acts on and, for Double Q-learning, the second table (the
// policy then acts on q + q2). `visits[s]` counts the updates of state s, `tries` those of each
// (state, action).
struct Learner {
  QTable q;
  QTable q2;
  std::array<std::int64_t, kNumStates> visits{};
  std::array<std::int64_t, kNumStates * kNumActions> tries{};  // updates per entry, QTable order
  EligibilityTraces traces;  // used when lambda > 0; cleared at each episode's start

  // The table a user receives: q, or (q + q2) / 2 for Double Q-learning.
  QTable Table(LearningRule rule) const;
};

// The greedy action of the policy's table (q + q2 for Double Q-learning), numpy's tie rule.
int GreedyAction(const Learner& l, LearningRule rule, int state);

// Epsilon-greedy: draw r in [0, 1); exploit if r > epsilon, otherwise a uniform random action.
inline int SelectAction(const QTable& q, int state, double epsilon, Rng& rng) {
  if (rng.Uniform() > epsilon) return q.Greedy(state);
  return static_cast<int>(rng.Below(kNumActions));
}
inline int SelectAction(const Learner& l, LearningRule rule, int state, double epsilon, Rng& rng) {
  if (rng.Uniform() > epsilon) return GreedyAction(l, rule, state);
  return static_cast<int>(rng.Below(kNumActions));
}

// Count-based exploration (train.min_tries): the first action of `state` with fewer than
// `min_tries` updates and the fewest of them, or -1 if every action has at least `min_tries`.
int UntriedAction(const Learner& l, int state, int min_tries);

// One Q-learning update. A terminal transition (collision) does not bootstrap from s'.
inline void TdUpdate(QTable& q, const LearnerConfig& c, int s, int a, double r, int s_next,
                     bool terminal) {
  const double target = terminal ? r : r + c.gamma * q.MaxValue(s_next);
  q.at(s, a) += c.alpha * (target - q.at(s, a));
}

// One transition as a learner sees it.
struct TdStep {
  int s = 0, a = 0;
  double r = 0;  // reward units
  int s_next = 0;
  int a_next = 0;         // the next action (SARSA, and Q(lambda)'s trace cut)
  bool terminal = false;  // no bootstrap
  double epsilon = 0;     // the policy's epsilon (Expected SARSA)
  bool flip = false;      // which table Double Q-learning updates
};

// Applies one update of `c.rule` (with `c.lambda`'s traces) to `l`, counting the visit of t.s.
void Update(Learner& l, const LearnerConfig& c, const TdStep& t);

}  // namespace wallfollow
