#pragma once

#include <wallfollow/qtable.hpp>
#include <wallfollow/rng.hpp>

namespace wallfollow {

// The tabular learning rule of Algorithm 1.
struct LearnerConfig {
  double alpha = 0.2;  // learning rate
  double gamma = 0.9;  // discount factor
};

// Epsilon-greedy: draw r in [0, 1); exploit if r > epsilon, otherwise a uniform random action.
inline int SelectAction(const QTable& q, int state, double epsilon, Rng& rng) {
  if (rng.Uniform() > epsilon) return q.Greedy(state);
  return static_cast<int>(rng.Below(kNumActions));
}

// One TD update. A terminal transition (collision) does not bootstrap from s'.
inline void TdUpdate(QTable& q, const LearnerConfig& c, int s, int a, double r, int s_next,
                     bool terminal) {
  const double target = terminal ? r : r + c.gamma * q.MaxValue(s_next);
  q.at(s, a) += c.alpha * (target - q.at(s, a));
}

}  // namespace wallfollow
