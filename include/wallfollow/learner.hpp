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
};

// What a learner holds: the table it acts on and, for Double Q-learning, the second table (the
// policy then acts on q + q2). `visits[s]` counts the updates of state s.
struct Learner {
  QTable q;
  QTable q2;
  std::array<std::int64_t, kNumStates> visits{};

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
  int a_next = 0;         // the next action (SARSA)
  bool terminal = false;  // no bootstrap
  double epsilon = 0;     // the policy's epsilon (Expected SARSA)
  bool flip = false;      // which table Double Q-learning updates
};

// Applies one update of `c.rule` to `l`, counting the visit of t.s.
void Update(Learner& l, const LearnerConfig& c, const TdStep& t);

}  // namespace wallfollow
