#include <cmath>
#include <wallfollow/trainer.hpp>

namespace wallfollow {

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kCollision:
      return "collision";
    case Outcome::kThreshold:
      return "threshold";
    case Outcome::kMaxSteps:
      return "max_steps";
  }
  return "?";
}

double EpsilonAt(const TrainConfig& c, int episode) {
  return c.epsilon0 * std::pow(c.beta, episode);
}

bool HasConverged(const std::vector<EpisodeRecord>& episodes, int window, double threshold) {
  if (window <= 0 || static_cast<int>(episodes.size()) < window) return false;
  for (size_t k = episodes.size() - window; k < episodes.size(); ++k) {
    if (!(episodes[k].episode_return > threshold)) return false;
  }
  return true;
}

EpisodeRecord RunEpisode(Env& env, QTable& q, const TrainConfig& c, int episode, Rng& rng,
                         TrainHooks* hooks, std::vector<Transition>* record) {
  EpisodeRecord rec;
  rec.episode = episode;
  rec.epsilon = EpsilonAt(c, episode);
  int state = env.Reset(rng).state();
  rec.start = env.pose();
  while (true) {
    const int action = SelectAction(q, state, rec.epsilon, rng);
    const StepResult r = env.Step(action);
    const int next = r.observation->state();
    TdUpdate(q, c.learner, state, action, r.reward, next, r.collided);
    const int state_before = state;
    state = next;
    if (hooks != nullptr) hooks->OnStep(env.pose(), state_before);
    rec.episode_return += r.reward;
    ++rec.steps;
    if (r.streak > rec.max_streak) rec.max_streak = r.streak;
    if (record != nullptr) {
      const Pose p = env.pose();
      record->push_back({static_cast<std::int16_t>(state_before), static_cast<std::int16_t>(action),
                         static_cast<std::int16_t>(next), r.collided, r.reward,
                         static_cast<float>(p.x), static_cast<float>(p.y)});
    }
    if (r.collided) {
      rec.outcome = Outcome::kCollision;
      break;
    }
    if (rec.episode_return > c.return_threshold) {
      rec.outcome = Outcome::kThreshold;
      break;
    }
    if (rec.steps >= c.max_steps) {
      rec.outcome = Outcome::kMaxSteps;
      break;
    }
  }
  return rec;
}

TrainResult Train(Env& env, const TrainConfig& c, const QTable& initial, TrainHooks* hooks,
                  const std::atomic<bool>* stop) {
  TrainResult result;
  result.q = initial;
  for (int k = 0; k < c.max_episodes; ++k) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      result.interrupted = true;
      break;
    }
    Rng rng(DeriveSeed(c.seed, static_cast<std::uint64_t>(k)));
    result.episodes.push_back(RunEpisode(env, result.q, c, k, rng, hooks));
    result.total_steps += result.episodes.back().steps;
    if (hooks != nullptr) hooks->OnEpisode(result.episodes.back(), result.q);
    if (HasConverged(result.episodes, c.convergence_window, c.return_threshold)) {
      result.converged = true;
      result.converged_episode = k;
      break;
    }
  }
  return result;
}

}  // namespace wallfollow
