#include <algorithm>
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

void EligibilityTraces::Clear() {
  for (int k = 0; k < count; ++k) weight[active[k]] = 0.0;
  count = 0;
}

namespace {

// The step size of an entry's next update: alpha, or max(alpha, alpha_start / n) after its n-th.
double StepSize(const Learner& l, const LearnerConfig& c, int entry) {
  if (c.alpha_start <= 0) return c.alpha;
  const std::int64_t n = std::max<std::int64_t>(1, l.tries[static_cast<size_t>(entry)]);
  return std::max(c.alpha, c.alpha_start / static_cast<double>(n));
}

// One step of Q(lambda) or Sarsa(lambda) towards `target`: the visited entry's trace is set to 1
// (its state's other actions to 0), every traced entry moves by alpha * delta * weight, then the
// traces decay by gamma * lambda, or end after a terminal step or (`cut`) an exploratory action.
void TraceUpdate(Learner& l, const LearnerConfig& c, const TdStep& t, double target, bool cut) {
  EligibilityTraces& e = l.traces;
  const double delta = target - l.q.at(t.s, t.a);
  const int row = t.s * kNumActions;
  for (int a = 0; a < kNumActions; ++a) e.weight[row + a] = 0.0;  // pruned below
  const int entry = row + t.a;
  bool listed = false;
  for (int k = 0; k < e.count && !listed; ++k) listed = e.active[k] == entry;
  if (!listed) e.active[e.count++] = static_cast<std::int16_t>(entry);
  e.weight[entry] = 1.0;
  const double decay = t.terminal || cut ? 0.0 : c.gamma * c.lambda;
  int kept = 0;
  for (int k = 0; k < e.count; ++k) {
    const int i = e.active[k];
    l.q.values[i] += StepSize(l, c, i) * delta * e.weight[i];
    e.weight[i] *= decay;
    if (e.weight[i] >= EligibilityTraces::kTraceCutoff) {
      e.active[kept++] = static_cast<std::int16_t>(i);
    } else {
      e.weight[i] = 0.0;
    }
  }
  e.count = kept;
}

}  // namespace

int UntriedAction(const Learner& l, int state, int min_tries) {
  int best = -1;
  std::int64_t fewest = min_tries;
  for (int a = 0; a < kNumActions; ++a) {
    const std::int64_t n = l.tries[(state * kNumActions) + a];
    if (n < fewest) {
      fewest = n;
      best = a;
    }
  }
  return best;
}

void Update(Learner& l, const LearnerConfig& config, const TdStep& t) {
  ++l.visits[t.s];
  ++l.tries[(t.s * kNumActions) + t.a];
  LearnerConfig c = config;
  c.alpha = StepSize(l, config, t.s * kNumActions + t.a);
  if (c.lambda > 0.0 && c.rule == LearningRule::kQLearning) {
    const double best = l.q.MaxValue(t.s_next);
    // Watkins: the trace follows the greedy policy, so it ends where the next action is not greedy.
    const bool explored = !t.terminal && l.q.at(t.s_next, t.a_next) < best;
    TraceUpdate(l, config, t, t.terminal ? t.r : t.r + c.gamma * best, explored);
    return;
  }
  if (c.lambda > 0.0 && c.rule == LearningRule::kSarsa) {
    TraceUpdate(l, config, t, t.terminal ? t.r : t.r + c.gamma * l.q.at(t.s_next, t.a_next), false);
    return;
  }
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
