#include "episode_start.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

namespace wallfollow {

int ExploringStart(Env& env, const Learner& learner, Rng& rng) {
  const Map& m = env.map();
  const double min_range = env.config().collision_distance + kExploringMargin;
  Pose best;
  std::int64_t best_visits = std::numeric_limits<std::int64_t>::max();
  for (int k = 0; k < kExploringCandidates; ++k) {
    const Pose p{rng.Uniform(m.lower.x, m.upper.x), rng.Uniform(m.lower.y, m.upper.y),
                 rng.Uniform(-std::numbers::pi, std::numbers::pi)};
    if (env.Collides({p.x, p.y})) continue;
    const int state = env.ResetTo(p).state();
    const auto scan = env.scan();
    if (*std::min_element(scan.begin(), scan.end()) < min_range) continue;
    if (learner.visits[state] < best_visits) {
      best_visits = learner.visits[state];
      best = p;
    }
  }
  const std::uint64_t noise_seed = rng.Next();
  if (best_visits == std::numeric_limits<std::int64_t>::max()) return env.Reset(rng).state();
  return env.ResetTo(best, noise_seed).state();
}

EpisodeStart BeginEpisode(Env& env, Learner& learner, const TrainConfig& c, Rng& rng) {
  learner.traces.Clear();
  if (c.explore_starts > 0.0 && rng.Uniform() < c.explore_starts) {
    const int state = ExploringStart(env, learner, rng);
    return {state, static_cast<int>(rng.Below(kNumActions))};
  }
  return {env.Reset(rng).state(), -1};
}

int ChooseAction(const Learner& learner, const TrainConfig& c, int state, double epsilon,
                 Rng& rng) {
  const int untried = c.min_tries > 0 ? UntriedAction(learner, state, c.min_tries) : -1;
  return untried >= 0 ? untried : SelectAction(learner, c.learner.rule, state, epsilon, rng);
}

Behaviour::Behaviour(const Env& env, const TrainConfig& c, int episode, Rng& rng)
    : c_(c),
      pd_(PdConfigFor(env.config().perception, env.config().actions)),
      actions_(env.config().actions) {
  const double p = GuideAt(c, episode);
  if (!(p > 0.0)) return;
  if (c.guide_per == GuideUnit::kEpisode) {
    guided_episode_ = rng.Uniform() < p;
  } else {
    p_step_ = p;
  }
}

int Behaviour::Act(const Learner& learner, const Observation& o, double epsilon, Rng& rng) const {
  if (guided_episode_ || (p_step_ > 0.0 && rng.Uniform() < p_step_)) {
    return c_.guide_by == GuideBy::kRule ? RuleAction(o.state()) : PdAction(pd_, actions_, o);
  }
  return ChooseAction(learner, c_, o.state(), epsilon, rng);
}

}  // namespace wallfollow
