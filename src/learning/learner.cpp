#include <wallfollow/error.hpp>
#include <wallfollow/learner.hpp>

namespace wallfollow {

LearningRule ParseLearningRule(const std::string& name) {
  if (name == "q") return LearningRule::kQLearning;
  if (name == "sarsa") return LearningRule::kSarsa;
  if (name == "expected_sarsa") return LearningRule::kExpectedSarsa;
  if (name == "double_q") return LearningRule::kDoubleQ;
  throw InputError("", "one of q, sarsa, expected_sarsa, double_q");
}

const char* LearningRuleName(LearningRule rule) {
  switch (rule) {
    case LearningRule::kQLearning:
      return "q";
    case LearningRule::kSarsa:
      return "sarsa";
    case LearningRule::kExpectedSarsa:
      return "expected_sarsa";
    case LearningRule::kDoubleQ:
      return "double_q";
  }
  return "?";
}

QTable Learner::Table(LearningRule rule) const {
  if (rule != LearningRule::kDoubleQ) return q;
  QTable out;
  for (size_t k = 0; k < out.values.size(); ++k) out.values[k] = 0.5 * (q.values[k] + q2.values[k]);
  return out;
}

int GreedyAction(const Learner& l, LearningRule rule, int state) {
  if (rule != LearningRule::kDoubleQ) return l.q.Greedy(state);
  int best = 0;
  double best_v = l.q.at(state, 0) + l.q2.at(state, 0);
  for (int a = 1; a < kNumActions; ++a) {
    const double v = l.q.at(state, a) + l.q2.at(state, a);
    if (v > best_v) {
      best_v = v;
      best = a;
    }
  }
  return best;
}

void Update(Learner& l, const LearnerConfig& c, const TdStep& t) {
  ++l.visits[t.s];
  switch (c.rule) {
    case LearningRule::kQLearning:
      TdUpdate(l.q, c, t.s, t.a, t.r, t.s_next, t.terminal);
      return;
    case LearningRule::kSarsa: {
      const double target = t.terminal ? t.r : t.r + c.gamma * l.q.at(t.s_next, t.a_next);
      l.q.at(t.s, t.a) += c.alpha * (target - l.q.at(t.s, t.a));
      return;
    }
    case LearningRule::kExpectedSarsa: {
      double expected = 0;
      if (!t.terminal) {
        double mean = 0;
        for (int a = 0; a < kNumActions; ++a) mean += l.q.at(t.s_next, a);
        mean /= kNumActions;
        expected = (1.0 - t.epsilon) * l.q.MaxValue(t.s_next) + t.epsilon * mean;
      }
      const double target = t.r + c.gamma * expected;
      l.q.at(t.s, t.a) += c.alpha * (target - l.q.at(t.s, t.a));
      return;
    }
    case LearningRule::kDoubleQ: {
      QTable& upd = t.flip ? l.q2 : l.q;
      const QTable& other = t.flip ? l.q : l.q2;
      const double target =
          t.terminal ? t.r : t.r + c.gamma * other.at(t.s_next, upd.Greedy(t.s_next));
      upd.at(t.s, t.a) += c.alpha * (target - upd.at(t.s, t.a));
      return;
    }
  }
}

}  // namespace wallfollow
