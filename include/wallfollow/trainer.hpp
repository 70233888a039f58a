#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/env_set.hpp>
#include <wallfollow/learner.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/repair.hpp>

namespace wallfollow {

// What the written table holds for states the learner never visited.
enum class UnvisitedFallback {
  kNone,     // the initial values (zeros: the greedy action is action 0)
  kNearest,  // the row of the nearest visited state (fewest bin steps; ties: lowest index)
};
UnvisitedFallback ParseFallback(const std::string& name);  // throws InputError("", expectation)
const char* FallbackName(UnvisitedFallback f);

// What breaks a tie between validation checks that pass as many courses.
enum class ValidationQuality {
  kGood,   // the mean fraction of steps with the right sector Good, over the courses
  kSpeed,  // the mean forward speed over the courses, a failed course counting 0
};
ValidationQuality ParseValidationQuality(const std::string& name);  // throws InputError("", ...)
const char* ValidationQualityName(ValidationQuality q);

// What a guided exploration's draw decides (train.guide_per).
enum class GuideUnit {
  kStep,     // each step takes the demonstrator's action with the guide probability
  kEpisode,  // each episode is driven by the demonstrator throughout with that probability
};
GuideUnit ParseGuideUnit(const std::string& name);  // throws InputError("", expectation)
const char* GuideUnitName(GuideUnit u);

// The demonstrator of guided exploration (train.guide_by).
enum class GuideBy {
  kPd,    // the PD wall follower's command snapped to the nearest action
  kRule,  // the hand-written rule over the 81 states (RuleAction, scripts/rule_table.py)
};
GuideBy ParseGuideBy(const std::string& name);  // throws InputError("", expectation)
const char* GuideByName(GuideBy g);

// Selection of the table to keep by greedy runs on validation courses during training.
struct ValidationConfig {
  int every = 0;                        // episodes between checks (0: no validation)
  int patience = 3;                     // stop after this many checks in a row passing every course
  std::string suite = "gen:27:200000";  // the validation courses (a suite spec, see suite.hpp)
  ValidationQuality quality = ValidationQuality::kGood;  // the tie-break between checks
  // The checks' runs with LiDAR noise (each > 0 replaces lidar.noise_stddev or lidar.dropout
  // there): a table is kept for how it drives with noisy ranges. Seeded per check.
  double noise_stddev = 0.0;  // m, Gaussian range noise of the checks' runs (0: lidar.*'s)
  double dropout = 0.0;       // probability of a dropped beam in the checks' runs (0: lidar.*'s)
};

// Episodes, exploration schedule and stopping. The defaults are the report's (Table II).
struct TrainConfig {
  LearnerConfig learner;
  double epsilon0 = 0.9;            // initial exploration rate
  double beta = 0.985;              // exploration decay per episode: epsilon_k = epsilon0 * beta^k
  double epsilon_min = 0.0;         // floor of the exploration rate
  double q_init = 0.0;              // reward units, initial value of every entry (optimism > 0)
  double return_threshold = 50000;  // reward units; an episode ends once its return exceeds it
  int max_steps = 50000;            // control steps per episode
  int truncate_after = 0;           // steps without a wall-following reward that truncate (0: off)
  int max_episodes = 3000;          // cap on a training run
  std::uint64_t max_total_steps = 0;  // cap on a run's control steps (0: none)
  int convergence_window = 5;         // converged when this many last episodes exceed the threshold
  std::string suite;                  // generated training courses added to the maps ("": none)
  double map_weight = 0.2;            // share of episodes on the given maps when `suite` is set
  // Failure-focused sampling: a world's weight is multiplied by (1 + focus * f), f the running
  // mean (over its last episodes, rate 0.2) of its episodes that ended in a collision (0: off).
  double focus = 0.0;
  // Share of episodes with an exploring start (0..1, 0: off): the episode starts at the least
  // updated state among random free poses of its world, with a uniformly drawn first action.
  double explore_starts = 0.0;
  // Count-based exploration: in a state where an action has fewer than this many updates, the
  // behaviour takes the least tried one instead of the epsilon-greedy choice (0: off).
  int min_tries = 0;
  // Guided exploration: with probability guide * guide_decay^k in episode k (per step or per
  // episode, `guide_per`) the behaviour takes the demonstrator's action (`guide_by`: the PD wall
  // follower's command snapped to the nearest action, or the hand-written rule) instead of its
  // own choice. Q-learning is off-policy:
  // the updates are the same, only what the learner experiences changes (0: off).
  double guide = 0.0;        // probability at episode 0, 0..1
  double guide_decay = 1.0;  // factor per episode, 0..1
  GuideUnit guide_per = GuideUnit::kStep;
  GuideBy guide_by = GuideBy::kPd;
  UnvisitedFallback fallback = UnvisitedFallback::kNone;
  ValidationConfig validation;
  // Table repair after training (repair.hpp): a budgeted search over the kept table's greedy
  // actions on the training or validation courses, under the validation checks' noise (off: 0).
  RepairConfig repair;
  std::uint64_t seed = 1;  // fixes every random draw of the run
};

// How an episode ended.
enum class Outcome { kCollision, kThreshold, kMaxSteps, kTruncated, kInterrupted };
const char* OutcomeName(Outcome o);

struct EpisodeRecord {
  int episode = 0;
  int world = 0;  // index of the episode's world in the EnvSet
  double epsilon = 0;
  double episode_return = 0;  // reward units
  int steps = 0;
  Outcome outcome = Outcome::kMaxSteps;
  int max_streak = 0;  // longest wall-following streak, steps
  Pose start;
};

// One recorded TD transition, with the robot's position after it (for visit grids).
struct Transition {
  std::int16_t state = 0, action = 0, next_state = 0, next_action = 0;
  bool terminal = false;
  bool flip = false;   // Double Q-learning's table choice
  double reward = 0;   // reward units
  float x = 0, y = 0;  // meters
};

struct ValidationCheck;

// Optional observers of a training run, called from the training thread.
class TrainHooks {
 public:
  virtual ~TrainHooks() = default;
  // Before the steps of an episode, with the index of its world.
  virtual void OnEpisodeBegin(int /*episode*/, int /*world*/) {}
  // After every control step, with the robot's new pose and the state the step started in.
  virtual void OnStep(const Pose& /*pose*/, int /*state*/) {}
  // After every episode, with the table as it is then.
  virtual void OnEpisode(const EpisodeRecord& /*record*/, const QTable& /*q*/) {}
  // After every validation check (which follows that episode's OnEpisode), with whether its table
  // is now the kept one.
  virtual void OnValidation(const ValidationCheck& /*check*/, bool /*kept*/) {}
};

// Calls every hook in order (e.g. progress and figures together).
class HookList : public TrainHooks {
 public:
  void Add(TrainHooks* hook) {
    if (hook != nullptr) hooks_.push_back(hook);
  }
  bool empty() const { return hooks_.empty(); }
  void OnEpisodeBegin(int episode, int world) override {
    for (TrainHooks* h : hooks_) h->OnEpisodeBegin(episode, world);
  }
  void OnStep(const Pose& pose, int state) override {
    for (TrainHooks* h : hooks_) h->OnStep(pose, state);
  }
  void OnEpisode(const EpisodeRecord& record, const QTable& q) override {
    for (TrainHooks* h : hooks_) h->OnEpisode(record, q);
  }
  void OnValidation(const ValidationCheck& check, bool kept) override {
    for (TrainHooks* h : hooks_) h->OnValidation(check, kept);
  }

 private:
  std::vector<TrainHooks*> hooks_;  // non-owning
};

// The result of greedy runs of a table on validation courses. Higher is better, compared as
// (passed, quality).
struct ValidationScore {
  int passed = 0;
  int total = 0;
  double quality = 0;    // tie-break, e.g. the mean fraction of steps in the Good band
  bool complete = true;  // false: stopped early, `passed` counts the courses run before
};

// Judges a table during training (the learning layer provides one over validation courses).
class Validator {
 public:
  virtual ~Validator() = default;
  // Runs check number `check` of `q`. A complete score must depend only on (q, check). It may
  // stop early, once fewer than `needed` courses can still pass (the score is then not
  // `complete`, and may depend on the checks before): the trainer keeps only a table that
  // passes at least as many as the best before.
  virtual ValidationScore Check(const QTable& q, int check, int needed) = 0;
};

struct ValidationCheck {
  int episode = 0;  // the check ran after this episode (0-based)
  ValidationScore score;
};

struct TrainOptions {
  const QTable* initial = nullptr;          // start table; nullptr: every entry train.q_init
  TrainHooks* hooks = nullptr;              // not owned
  Validator* validator = nullptr;           // not owned; used when validation.every > 0
  const std::atomic<bool>* stop = nullptr;  // set to stop after the current episode
  // Train(): run each validation check on a second thread while the next episodes train (the
  // same result and hook calls, bit for bit; the validator is then called on that thread).
  bool overlap_validation = false;
};

struct TrainResult {
  QTable q;  // the table handed to the user: the kept table, with the fallback applied
  std::vector<EpisodeRecord> episodes;
  bool converged = false;      // the stopping rule was met (convergence or validation)
  int converged_episode = -1;  // the episode whose end met it
  std::int64_t total_steps = 0;
  // Control steps simulated: total_steps and those of batch episodes that were discarded.
  std::int64_t simulated_steps = 0;
  int batch_episodes = 1;    // episodes per batch it was trained with (1: Algorithm 1 as is)
  bool interrupted = false;  // stopped by the stop flag
  std::string stop_reason;   // converged, validated, max_episodes, max_total_steps, interrupted
  std::array<std::int64_t, kNumStates> visits{};  // updates per state
  std::vector<int> unvisited;                     // states never updated (fallback applied)
  std::vector<ValidationCheck> checks;
  int kept_check = -1;  // index into checks of the kept table (-1: the final table)
  RepairResult repair;  // what the table repair changed in `q` (TrainOn, train.repair > 0)
};

// guide * guide_decay^k for episode k (0-based): the probability of the demonstrator's action.
double GuideAt(const TrainConfig& c, int episode);

// max(epsilon_min, epsilon0 * beta^k) for episode k (0-based). The pseudo-code's line 4
// multiplies epsilon by beta^episode_count at every step; we read it as this per-episode schedule.
double EpsilonAt(const TrainConfig& c, int episode);

// Whether the last `window` returns all exceed `threshold`.
bool HasConverged(const std::vector<EpisodeRecord>& episodes, int window, double threshold);

// Runs one episode: draws its world from `envs` with `rng`, then runs Algorithm 1's inner loop
// with the configured rule, learning online into `learner`. The episode's randomness comes only
// from `rng`. If `record` is given, every transition is appended to it. If *stop becomes true the
// episode ends within 1024 steps with outcome kInterrupted (the trainers then drop it).
EpisodeRecord RunEpisode(EnvSet& envs, Learner& learner, const TrainConfig& c, int episode,
                         Rng& rng, TrainHooks* hooks, std::vector<Transition>* record = nullptr,
                         const std::atomic<bool>* stop = nullptr);

// Trains until the stopping rule, max_episodes or max_total_steps (or *stop). Episode k draws
// from Rng(DeriveSeed(seed, k)), so the result depends on the seed alone.
TrainResult Train(EnvSet& envs, const TrainConfig& c, const TrainOptions& options = {});
// The same, with the base weights of `worlds` (the list `envs` was made from) for train.focus.
TrainResult Train(EnvSet& envs, const WorldList* worlds, const TrainConfig& c,
                  const TrainOptions& options = {});
TrainResult Train(Env& env, const TrainConfig& c, const TrainOptions& options = {});

// Trains one learner with `batch` episodes at a time spread over `threads` threads. Each episode
// of a batch learns online on its own copy of the learner taken at the start of the batch; when
// the batch ends its transitions are applied to the master in episode order, and the stopping
// rules are checked after each episode in that order (later episodes are discarded). batch = 1
// is exactly Train(). The result depends on (seed, batch), never on threads (of which at most
// UsableThreads(threads) run). Under max_total_steps an episode of a batch stops as soon as the
// episodes before it are known to reach the budget (it could not be applied), so a large batch
// runs about the budget's steps, not batch x max_steps. Hooks and the validator are called on the
// calling thread, in episode order.
TrainResult TrainBatched(const WorldList& worlds, const EnvConfig& env_config, const TrainConfig& c,
                         int batch, int threads, const TrainOptions& options = {});

// Fills the rows of states never visited by the fallback rule and returns them.
std::vector<int> ApplyFallback(QTable& q, const std::array<std::int64_t, kNumStates>& visits,
                               UnvisitedFallback fallback);

}  // namespace wallfollow
