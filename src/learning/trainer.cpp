#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <optional>
#include <thread>
#include <wallfollow/error.hpp>
#include <wallfollow/parallel.hpp>
#include <wallfollow/trainer.hpp>

#include "episode_start.hpp"

namespace wallfollow {
namespace {

// The bookkeeping after each episode, shared by serial and batched training: convergence,
// validation checks, budgets. Returns true when training stops.
class Stopping {
 public:
  Stopping(const TrainConfig& c, const TrainOptions& o, TrainHooks* hooks)
      : c_(c), o_(o), hooks_(hooks) {
    validating_ = o.validator != nullptr && c.validation.every > 0;
  }

  bool AfterEpisode(TrainResult& result, const Learner& learner) {
    const EpisodeRecord& rec = result.episodes.back();
    const int k = rec.episode;
    if (hooks_ != nullptr) hooks_->OnEpisode(rec, learner.q);
    if (validating_) {
      if (IsCheck(k) && Validate(result, learner, k)) return true;
    } else if (HasConverged(result.episodes, c_.convergence_window, c_.return_threshold)) {
      return Stop(result, "converged", true, k);
    }
    if (BudgetReached(result)) return Stop(result, "max_total_steps", false, k);
    return false;
  }

  // Whether a validation check follows episode k.
  bool IsCheck(int k) const { return validating_ && (k + 1) % c_.validation.every == 0; }
  bool BudgetReached(const TrainResult& result) const {
    return c_.max_total_steps > 0 &&
           static_cast<std::uint64_t>(result.total_steps) >= c_.max_total_steps;
  }
  // The courses the next check must pass for its table to be kept.
  int Needed(const TrainResult& result) const {
    return result.kept_check < 0 ? 0 : best_score_.passed;
  }
  // Records the score `s` of `table`, the check after episode k; true when it stops the run.
  bool Apply(TrainResult& result, const QTable& table, const ValidationScore& s, int k) {
    const int check = static_cast<int>(result.checks.size());
    result.checks.push_back({k, s});
    // Ties keep the later table: it has learned from more experience.
    if (result.kept_check < 0 || s.passed > best_score_.passed ||
        (s.passed == best_score_.passed && s.quality >= best_score_.quality)) {
      best_ = table;
      best_score_ = s;
      result.kept_check = check;
    }
    if (hooks_ != nullptr) hooks_->OnValidation(result.checks.back(), result.kept_check == check);
    passing_ = s.passed == s.total ? passing_ + 1 : 0;
    return passing_ >= c_.validation.patience && Stop(result, "validated", true, k);
  }

  // The table handed out: the best validated one if there was a check, else the final one.
  void Finish(TrainResult& result, const Learner& learner) {
    result.q = result.kept_check >= 0 ? best_ : learner.Table(c_.learner.rule);
    if (result.stop_reason.empty()) result.stop_reason = "max_episodes";
    result.visits = learner.visits;
    result.unvisited = ApplyFallback(result.q, learner.visits, c_.fallback);
  }

 private:
  bool Validate(TrainResult& result, const Learner& learner, int k) {
    const QTable table = learner.Table(c_.learner.rule);
    const int check = static_cast<int>(result.checks.size());
    return Apply(result, table, o_.validator->Check(table, check, Needed(result)), k);
  }

  static bool Stop(TrainResult& result, const char* reason, bool converged, int k) {
    result.stop_reason = reason;
    result.converged = converged;
    if (converged) result.converged_episode = k;
    return true;
  }

  const TrainConfig& c_;
  const TrainOptions& o_;
  TrainHooks* hooks_;  // the options' hooks, or a gate in front of them
  bool validating_ = false;
  int passing_ = 0;
  QTable best_;
  ValidationScore best_score_;
};

Learner InitialLearner(const TrainConfig& c, const TrainOptions& o) {
  Learner l;
  if (o.initial != nullptr) {
    l.q = *o.initial;
  } else {
    l.q.values.fill(c.q_init);
  }
  if (c.learner.rule == LearningRule::kDoubleQ) l.q2 = l.q;
  return l;
}

bool StopRequested(const TrainOptions& o) {
  return o.stop != nullptr && o.stop->load(std::memory_order_relaxed);
}

void MarkInterrupted(TrainResult& result) {
  result.interrupted = true;
  result.stop_reason = "interrupted";
}

// Failure-focused world sampling (train.focus): each world's weight grows with the running rate
// of its episodes that ended in a collision. Updated after each episode, in episode order.
class WorldFocus {
 public:
  WorldFocus(const TrainConfig& c, const WorldList* worlds, size_t size) : focus_(c.focus) {
    if (worlds != nullptr && !worlds->weights.empty()) base_ = worlds->weights;
    if (base_.empty()) base_.assign(size, 1.0);
    failure_.assign(size, 0.0);
    weights_ = base_;
  }
  bool on() const { return focus_ > 0 && base_.size() > 1; }
  void Record(const EpisodeRecord& rec) {
    if (!on()) return;
    constexpr double kRate = 0.2;  // weight of the newest episode in a world's failure rate
    const auto w = static_cast<size_t>(rec.world);
    failure_[w] += kRate * ((rec.outcome == Outcome::kCollision ? 1.0 : 0.0) - failure_[w]);
    weights_[w] = base_[w] * (1.0 + focus_ * failure_[w]);
  }
  void Apply(EnvSet& envs) const {
    if (on()) envs.SetWeights(weights_);
  }

 private:
  double focus_;
  std::vector<double> base_, failure_, weights_;
};

int BinDistance(int a, int b) {
  int d = 0;
  for (int k = 0; k < 4; ++k, a /= 3, b /= 3) d += std::abs(a % 3 - b % 3);
  return d;
}

}  // namespace

UnvisitedFallback ParseFallback(const std::string& name) {
  if (name == "none") return UnvisitedFallback::kNone;
  if (name == "nearest") return UnvisitedFallback::kNearest;
  throw InputError("", "none or nearest");
}

const char* FallbackName(UnvisitedFallback f) {
  return f == UnvisitedFallback::kNearest ? "nearest" : "none";
}

ValidationQuality ParseValidationQuality(const std::string& name) {
  if (name == "good") return ValidationQuality::kGood;
  if (name == "speed") return ValidationQuality::kSpeed;
  throw InputError("", "good or speed");
}

const char* ValidationQualityName(ValidationQuality q) {
  return q == ValidationQuality::kSpeed ? "speed" : "good";
}

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kCollision:
      return "collision";
    case Outcome::kThreshold:
      return "threshold";
    case Outcome::kMaxSteps:
      return "max_steps";
    case Outcome::kTruncated:
      return "truncated";
    case Outcome::kInterrupted:
      return "interrupted";
  }
  return "?";
}

GuideUnit ParseGuideUnit(const std::string& name) {
  if (name == "step") return GuideUnit::kStep;
  if (name == "episode") return GuideUnit::kEpisode;
  throw InputError("", "step or episode");
}

const char* GuideUnitName(GuideUnit u) { return u == GuideUnit::kEpisode ? "episode" : "step"; }

GuideBy ParseGuideBy(const std::string& name) {
  if (name == "pd") return GuideBy::kPd;
  if (name == "rule") return GuideBy::kRule;
  throw InputError("", "pd or rule");
}

const char* GuideByName(GuideBy g) { return g == GuideBy::kRule ? "rule" : "pd"; }

double GuideAt(const TrainConfig& c, int episode) {
  if (!(c.guide > 0.0)) return 0.0;
  return c.guide * std::pow(c.guide_decay, episode);
}

double EpsilonAt(const TrainConfig& c, int episode) {
  return std::max(c.epsilon_min, c.epsilon0 * std::pow(c.beta, episode));
}

bool HasConverged(const std::vector<EpisodeRecord>& episodes, int window, double threshold) {
  if (window <= 0 || static_cast<int>(episodes.size()) < window) return false;
  for (size_t k = episodes.size() - window; k < episodes.size(); ++k) {
    if (!(episodes[k].episode_return > threshold)) return false;
  }
  return true;
}

std::vector<int> ApplyFallback(QTable& q, const std::array<std::int64_t, kNumStates>& visits,
                               UnvisitedFallback fallback) {
  std::vector<int> unvisited;
  for (int s = 0; s < kNumStates; ++s) {
    if (visits[s] == 0) unvisited.push_back(s);
  }
  if (fallback != UnvisitedFallback::kNearest || unvisited.size() == kNumStates) return unvisited;
  const QTable learned = q;
  for (int s : unvisited) {
    int best = -1, best_d = 1 << 30;
    for (int t = 0; t < kNumStates; ++t) {
      if (visits[t] == 0) continue;
      const int d = BinDistance(s, t);
      if (d < best_d) {
        best_d = d;
        best = t;
      }
    }
    for (int a = 0; a < kNumActions; ++a) q.at(s, a) = learned.at(best, a);
  }
  return unvisited;
}

namespace {

// The step budget inside a batch: the steps each episode has run so far, published every 1024
// steps. Episode j is applied only if the episodes before it ran fewer than `remaining` steps in
// all (the run stops after the one that reaches the budget), so once their published counts
// (lower bounds of their final ones) reach `remaining`, j is surely discarded and stops at once.
// Which episodes are applied never depends on the timing, so the result does not either.
class BatchBudget {
 public:
  BatchBudget(int batch, std::uint64_t remaining) : steps_(batch), remaining_(remaining) {}
  void Publish(int slot, int steps) { steps_[slot].store(steps, std::memory_order_relaxed); }
  bool Discarded(int slot) const {
    std::uint64_t before = 0;
    for (int i = 0; i < slot; ++i) before += steps_[i].load(std::memory_order_relaxed);
    return before >= remaining_;
  }

 private:
  std::vector<std::atomic<int>> steps_;
  std::uint64_t remaining_;
};

EpisodeRecord RunEpisodeIn(EnvSet& envs, Learner& l, const TrainConfig& c, int episode, Rng& rng,
                           TrainHooks* hooks, std::vector<Transition>* record,
                           const std::atomic<bool>* stop, BatchBudget* budget, int slot) {
  const LearningRule rule = c.learner.rule;
  const bool picks_next = rule == LearningRule::kSarsa || c.learner.lambda > 0.0;
  EpisodeRecord rec;
  rec.episode = episode;
  rec.epsilon = EpsilonAt(c, episode);
  rec.world = static_cast<int>(envs.Draw(rng));
  Env& env = envs.at(static_cast<size_t>(rec.world));
  if (hooks != nullptr) hooks->OnEpisodeBegin(episode, rec.world);
  auto [state, first] = BeginEpisode(env, l, c, rng);  // first: an exploring start's action
  rec.start = env.pose();
  const Behaviour behaviour(env, c, episode, rng);
  // SARSA and the traced rules pick a' before their update, the others each action after the last
  // update (Algorithm 1's order, which the report preset's golden hash pins).
  int action = first >= 0   ? first
               : picks_next ? behaviour.Act(l, env.observation(), rec.epsilon, rng)
                            : 0;
  int since_follow = 0;
  while (true) {
    if (!picks_next && (first < 0 || rec.steps > 0)) {
      action = behaviour.Act(l, env.observation(), rec.epsilon, rng);
    }
    const StepResult r = env.Step(action);
    TdStep t;
    t.s = state;
    t.a = action;
    t.r = r.reward;
    t.s_next = r.observation->state();
    t.terminal = r.collided;
    t.epsilon = rec.epsilon;
    if (picks_next && !r.collided) t.a_next = behaviour.Act(l, *r.observation, rec.epsilon, rng);
    if (rule == LearningRule::kDoubleQ) t.flip = rng.Uniform() < 0.5;
    Update(l, c.learner, t);
    state = t.s_next;
    action = t.a_next;
    if (hooks != nullptr) hooks->OnStep(env.pose(), t.s);
    rec.episode_return += r.reward;
    ++rec.steps;
    if (r.streak > rec.max_streak) rec.max_streak = r.streak;
    since_follow = r.streak > 0 ? 0 : since_follow + 1;
    if (record != nullptr) {
      const Pose p = env.pose();
      record->push_back({static_cast<std::int16_t>(t.s), static_cast<std::int16_t>(t.a),
                         static_cast<std::int16_t>(t.s_next), static_cast<std::int16_t>(t.a_next),
                         t.terminal, t.flip, r.reward, static_cast<float>(p.x),
                         static_cast<float>(p.y)});
    }
    if (r.collided) {
      rec.outcome = Outcome::kCollision;
      break;
    }
    if (rec.episode_return > c.return_threshold) {
      rec.outcome = Outcome::kThreshold;
      break;
    }
    if (c.truncate_after > 0 && since_follow >= c.truncate_after) {
      rec.outcome = Outcome::kTruncated;
      break;
    }
    if (rec.steps >= c.max_steps) {
      rec.outcome = Outcome::kMaxSteps;
      break;
    }
    if ((rec.steps & 1023) != 0) continue;
    // A stop request ends even a very long episode promptly; the caller drops it. So does the
    // step budget an episode of a batch will surely not be applied under.
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      rec.outcome = Outcome::kInterrupted;
      break;
    }
    if (budget != nullptr) {
      budget->Publish(slot, rec.steps);
      if (budget->Discarded(slot)) {
        rec.outcome = Outcome::kInterrupted;
        break;
      }
    }
  }
  if (budget != nullptr) budget->Publish(slot, rec.steps);
  return rec;
}

// The hooks of a run whose validation check runs on another thread. While a check is pending, the
// calls of the episodes after it are logged; once it is applied they are replayed, or dropped when
// it stops the run there, so the hooks see the serial run's calls in its order. The logs keep their
// capacity: after the first checks nothing is allocated.
class HookGate : public TrainHooks {
 public:
  // Room for the calls of `episodes` episodes of up to `max_steps` steps (at most 2^18 calls: a
  // longer log grows), so that the step loop does not allocate.
  HookGate(TrainHooks* hooks, int episodes, int max_steps) : hooks_(hooks) {
    if (hooks == nullptr) return;
    constexpr std::int64_t kMaxReserved = 1 << 18;
    const std::int64_t calls = static_cast<std::int64_t>(episodes) * (std::int64_t{max_steps} + 2);
    events_.reserve(static_cast<size_t>(std::min(calls, kMaxReserved)));
    records_.reserve(static_cast<size_t>(episodes));
    tables_.reserve(static_cast<size_t>(episodes));
  }
  void Defer() { deferring_ = true; }
  void Forward() { deferring_ = false; }
  void Replay() {
    for (const Event& e : events_) {
      if (e.kind == Event::kBegin) hooks_->OnEpisodeBegin(e.a, e.b);
      if (e.kind == Event::kStep) hooks_->OnStep(e.pose, e.a);
      if (e.kind == Event::kEpisode) {
        hooks_->OnEpisode(records_[static_cast<size_t>(e.a)], tables_[static_cast<size_t>(e.a)]);
      }
    }
    Drop();
  }
  void Drop() {
    events_.clear();
    records_.clear();
    tables_.clear();
  }

  void OnEpisodeBegin(int episode, int world) override {
    if (deferring_) {
      events_.push_back({Event::kBegin, episode, world, {}});
    } else {
      hooks_->OnEpisodeBegin(episode, world);
    }
  }
  void OnStep(const Pose& pose, int state) override {
    if (deferring_) {
      events_.push_back({Event::kStep, state, 0, pose});
    } else {
      hooks_->OnStep(pose, state);
    }
  }
  void OnEpisode(const EpisodeRecord& record, const QTable& q) override {
    if (!deferring_) {
      hooks_->OnEpisode(record, q);
      return;
    }
    events_.push_back({Event::kEpisode, static_cast<int>(records_.size()), 0, {}});
    records_.push_back(record);
    tables_.push_back(q);
  }
  void OnValidation(const ValidationCheck& check, bool kept) override {
    assert(!deferring_);  // a check is applied only once its episode's calls are through
    hooks_->OnValidation(check, kept);
  }

 private:
  struct Event {
    enum Kind { kBegin, kStep, kEpisode } kind;
    int a, b;  // episode and world, the step's state, or the episode's index into records_
    Pose pose;
  };
  TrainHooks* hooks_;
  bool deferring_ = false;
  std::vector<Event> events_;
  std::vector<EpisodeRecord> records_;
  std::vector<QTable> tables_;
};

// A validation check running on its own thread, with what undoing the episodes trained meanwhile
// needs: the learner, and the run's counts, as they were after its episode.
struct PendingCheck {
  PendingCheck() = default;
  PendingCheck(const PendingCheck&) = delete;
  PendingCheck& operator=(const PendingCheck&) = delete;
  ~PendingCheck() {
    if (worker.joinable()) worker.join();  // an exception left the run while it was checking
  }
  std::thread worker;
  std::exception_ptr error;  // what the check threw, rethrown on the training thread
  QTable table;
  ValidationScore score;
  int episode = -1;
  Learner learner;
  size_t episodes = 0;
  std::int64_t total_steps = 0, simulated_steps = 0;
};

// Train() with each validation check on a second thread while the next episodes train (they do not
// depend on it). A check is applied before the next one starts and before the run ends; when it
// stops the run, the episodes trained after it are undone. The result and the hooks' calls are
// the serial run's, bit for bit.
TrainResult TrainOverlapped(EnvSet& envs, const WorldList* worlds, const TrainConfig& c,
                            const TrainOptions& o) {
  TrainResult result;
  Learner learner = InitialLearner(c, o);
  HookGate gate(o.hooks, c.validation.every, c.max_steps);
  TrainHooks* const hooks = o.hooks != nullptr ? &gate : nullptr;
  Stopping stopping(c, o, hooks);
  WorldFocus focus(c, worlds, envs.size());
  PendingCheck pending;
  // Applies the pending check, if any; true when it stops the run at its episode.
  const auto resolve = [&] {
    if (!pending.worker.joinable()) return false;
    pending.worker.join();
    if (pending.error) std::rethrow_exception(pending.error);
    gate.Forward();
    if (stopping.Apply(result, pending.table, pending.score, pending.episode)) {
      gate.Drop();
      learner = pending.learner;
      result.episodes.resize(pending.episodes);
      result.total_steps = pending.total_steps;
      result.simulated_steps = pending.simulated_steps;
      return true;
    }
    gate.Replay();
    return false;
  };
  for (int k = 0; k < c.max_episodes; ++k) {
    focus.Apply(envs);
    if (StopRequested(o)) {
      if (!resolve()) MarkInterrupted(result);
      break;
    }
    Rng rng(DeriveSeed(c.seed, static_cast<std::uint64_t>(k)));
    EpisodeRecord rec = RunEpisode(envs, learner, c, k, rng, hooks, nullptr, o.stop);
    if (rec.outcome == Outcome::kInterrupted) {
      if (!resolve()) MarkInterrupted(result);
      break;
    }
    result.episodes.push_back(rec);
    result.total_steps += rec.steps;
    result.simulated_steps += rec.steps;
    focus.Record(rec);
    const bool last = k + 1 == c.max_episodes || stopping.BudgetReached(result);
    if ((stopping.IsCheck(k) || last) && resolve()) break;
    if (!stopping.IsCheck(k) || last) {
      if (stopping.AfterEpisode(result, learner)) break;
      continue;
    }
    // AfterEpisode's work, with the check started on the worker instead of waited for (the
    // budget is not reached: `last` is false).
    if (hooks != nullptr) hooks->OnEpisode(result.episodes.back(), learner.q);
    pending.table = learner.Table(c.learner.rule);
    pending.episode = k;
    pending.learner = learner;
    pending.episodes = result.episodes.size();
    pending.total_steps = result.total_steps;
    pending.simulated_steps = result.simulated_steps;
    gate.Defer();
    const int check = static_cast<int>(result.checks.size());
    const int needed = stopping.Needed(result);
    pending.worker = std::thread([&pending, &o, check, needed] {
      try {
        pending.score = o.validator->Check(pending.table, check, needed);
      } catch (...) {
        pending.error = std::current_exception();
      }
    });
  }
  resolve();  // none is pending here: the last episode applied it
  stopping.Finish(result, learner);
  return result;
}

}  // namespace

EpisodeRecord RunEpisode(EnvSet& envs, Learner& l, const TrainConfig& c, int episode, Rng& rng,
                         TrainHooks* hooks, std::vector<Transition>* record,
                         const std::atomic<bool>* stop) {
  return RunEpisodeIn(envs, l, c, episode, rng, hooks, record, stop, nullptr, 0);
}

TrainResult Train(EnvSet& envs, const TrainConfig& c, const TrainOptions& o) {
  return Train(envs, nullptr, c, o);
}

TrainResult Train(EnvSet& envs, const WorldList* worlds, const TrainConfig& c,
                  const TrainOptions& o) {
  TrainResult result;
  if (o.overlap_validation && o.validator != nullptr && c.validation.every > 0) {
    return TrainOverlapped(envs, worlds, c, o);
  }
  Learner learner = InitialLearner(c, o);
  Stopping stopping(c, o, o.hooks);
  WorldFocus focus(c, worlds, envs.size());
  for (int k = 0; k < c.max_episodes; ++k) {
    focus.Apply(envs);
    if (StopRequested(o)) {
      MarkInterrupted(result);
      break;
    }
    Rng rng(DeriveSeed(c.seed, static_cast<std::uint64_t>(k)));
    EpisodeRecord rec = RunEpisode(envs, learner, c, k, rng, o.hooks, nullptr, o.stop);
    if (rec.outcome == Outcome::kInterrupted) {
      MarkInterrupted(result);
      break;
    }
    result.episodes.push_back(rec);
    result.total_steps += result.episodes.back().steps;
    result.simulated_steps += rec.steps;
    focus.Record(rec);
    if (stopping.AfterEpisode(result, learner)) break;
  }
  stopping.Finish(result, learner);
  return result;
}

TrainResult Train(Env& env, const TrainConfig& c, const TrainOptions& o) {
  EnvSet envs(env);
  return Train(envs, c, o);
}

TrainResult TrainBatched(const WorldList& worlds, const EnvConfig& env_config, const TrainConfig& c,
                         int batch, int threads, const TrainOptions& o) {
  assert(batch >= 1 && threads >= 1);
  threads = std::min(UsableThreads(threads), batch);
  std::vector<std::unique_ptr<EnvSet>> envs;
  for (int t = 0; t < threads; ++t) envs.push_back(std::make_unique<EnvSet>(worlds, env_config));
  std::vector<Learner> copies(batch);
  std::vector<std::vector<Transition>> logs(batch);
  std::vector<EpisodeRecord> records(batch);
  TrainResult result;
  result.batch_episodes = batch;
  Learner learner = InitialLearner(c, o);
  Stopping stopping(c, o, o.hooks);
  WorldFocus focus(c, &worlds, worlds.indices.size());
  bool done = false;
  for (int first = 0; first < c.max_episodes && !done; first += batch) {
    for (auto& e : envs) focus.Apply(*e);
    if (StopRequested(o)) {
      MarkInterrupted(result);
      break;
    }
    const int count = std::min(batch, c.max_episodes - first);
    std::optional<BatchBudget> budget;
    if (c.max_total_steps > 0) {
      budget.emplace(count, c.max_total_steps - static_cast<std::uint64_t>(result.total_steps));
    }
    BatchBudget* const b = budget ? &*budget : nullptr;
    std::atomic<int> next{0};
    OnThreads(threads, [&](int t) {
      for (int j = next++; j < count; j = next++) {
        logs[j].clear();
        if (b != nullptr && b->Discarded(j)) continue;  // never applied: not even started
        copies[j] = learner;
        Rng rng(
            DeriveSeed(c.seed, static_cast<std::uint64_t>(first) + static_cast<std::uint64_t>(j)));
        records[j] =
            RunEpisodeIn(*envs[t], copies[j], c, first + j, rng, nullptr, &logs[j], o.stop, b, j);
      }
    });
    for (int j = 0; j < count; ++j) {
      result.simulated_steps += static_cast<std::int64_t>(logs[j].size());
    }
    if (StopRequested(o)) {  // the batch was cut short: none of it is applied
      MarkInterrupted(result);
      break;
    }
    for (int j = 0; j < count && !done; ++j) {
      if (o.hooks != nullptr) o.hooks->OnEpisodeBegin(first + j, records[j].world);
      learner.traces.Clear();
      for (const Transition& tr : logs[j]) {
        TdStep t;
        t.s = tr.state;
        t.a = tr.action;
        t.r = tr.reward;
        t.s_next = tr.next_state;
        t.a_next = tr.next_action;
        t.terminal = tr.terminal;
        t.epsilon = records[j].epsilon;
        t.flip = tr.flip;
        Update(learner, c.learner, t);
        if (o.hooks != nullptr) o.hooks->OnStep({tr.x, tr.y, 0.0}, tr.state);
      }
      result.episodes.push_back(records[j]);
      result.total_steps += records[j].steps;
      focus.Record(records[j]);
      done = stopping.AfterEpisode(result, learner);
    }
  }
  stopping.Finish(result, learner);
  return result;
}

}  // namespace wallfollow
