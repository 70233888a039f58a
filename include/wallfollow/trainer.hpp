#pragma once

#include <atomic>
#include <cstdint>
#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/learner.hpp>
#include <wallfollow/qtable.hpp>

namespace wallfollow {

// Episodes, exploration schedule and convergence (Table II defaults).
struct TrainConfig {
  LearnerConfig learner;
  double epsilon0 = 0.9;            // initial exploration rate
  double beta = 0.985;              // exploration decay per episode: epsilon_k = epsilon0 * beta^k
  double return_threshold = 50000;  // reward units; an episode ends once its return exceeds it
  int max_steps = 50000;            // control steps per episode
  int max_episodes = 3000;          // cap on a training run
  int convergence_window = 5;       // converged when this many last episodes exceed the threshold
  std::uint64_t seed = 1;           // fixes every random draw of the run
};

// How an episode ended.
enum class Outcome { kCollision, kThreshold, kMaxSteps };
const char* OutcomeName(Outcome o);

struct EpisodeRecord {
  int episode = 0;
  double epsilon = 0;
  double episode_return = 0;  // reward units
  int steps = 0;
  Outcome outcome = Outcome::kMaxSteps;
  int max_streak = 0;  // longest wall-following streak, steps
  Pose start;
};

// One recorded TD transition, with the robot's position after it (for visit grids).
struct Transition {
  std::int16_t state = 0, action = 0, next_state = 0;
  bool terminal = false;
  double reward = 0;   // reward units
  float x = 0, y = 0;  // meters
};

// Optional observers of a training run, called from the training thread.
class TrainHooks {
 public:
  virtual ~TrainHooks() = default;
  // After every control step, with the robot's new pose and state.
  virtual void OnStep(const Pose& /*pose*/, int /*state*/) {}
  // After every episode, with the table as it is then.
  virtual void OnEpisode(const EpisodeRecord& /*record*/, const QTable& /*q*/) {}
};

struct TrainResult {
  QTable q;
  std::vector<EpisodeRecord> episodes;
  bool converged = false;
  int converged_episode = -1;  // the episode whose end met the convergence rule
  std::int64_t total_steps = 0;
  bool interrupted = false;  // stopped by the stop flag
};

// epsilon_k = epsilon0 * beta^k for episode k (0-based). The pseudo-code's line 4 multiplies
// epsilon by beta^episode_count at every step; we read it as this per-episode schedule.
double EpsilonAt(const TrainConfig& c, int episode);

// Whether the last `window` returns all exceed `threshold`.
bool HasConverged(const std::vector<EpisodeRecord>& episodes, int window, double threshold);

// Runs one episode of Algorithm 1 on `env`, learning online into `q`. The episode's randomness
// comes only from `rng`. If `record` is given, every transition is appended to it.
EpisodeRecord RunEpisode(Env& env, QTable& q, const TrainConfig& c, int episode, Rng& rng,
                         TrainHooks* hooks, std::vector<Transition>* record = nullptr);

// Trains until convergence or max_episodes (or until *stop becomes true). Episode k draws from
// Rng(DeriveSeed(seed, k)), so the result depends on the seed alone.
TrainResult Train(Env& env, const TrainConfig& c, const QTable& initial = {},
                  TrainHooks* hooks = nullptr, const std::atomic<bool>* stop = nullptr);

}  // namespace wallfollow
