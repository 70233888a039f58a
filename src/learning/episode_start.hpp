#pragma once

#include <wallfollow/controller.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/learner.hpp>
#include <wallfollow/rng.hpp>
#include <wallfollow/trainer.hpp>

namespace wallfollow {

// Exploring starts (train.explore_starts): an episode that starts where the learner has been
// least. It draws kExploringCandidates free poses uniformly over the map (position and yaw, at
// least kExploringMargin beyond the collision distance from every wall, as the scan sees it) and
// resets `env` to the one whose state the learner has updated least often (ties: the first
// drawn), so that rare states (a wall close ahead, a wall end, a gap) get samples. Every draw
// comes from `rng`. Returns the start's state; the env keeps the spawn mode's start if no
// candidate is free.
int ExploringStart(Env& env, const Learner& learner, Rng& rng);

// An episode's first state, and the first action if it is drawn (else -1).
struct EpisodeStart {
  int state = 0;
  int first_action = -1;
};

// Resets `env` for an episode of `c`: an exploring start with probability c.explore_starts (its
// first action drawn uniformly), else the spawn mode's start; clears the learner's traces.
EpisodeStart BeginEpisode(Env& env, Learner& learner, const TrainConfig& c, Rng& rng);

// The behaviour's action in `state`: the least tried one while c.min_tries asks for it, else
// epsilon-greedy.
int ChooseAction(const Learner& learner, const TrainConfig& c, int state, double epsilon, Rng& rng);

// The behaviour policy of one episode: ChooseAction, or with train.guide the demonstrator's action
// (train.guide_by: the PD wall follower snapped to the nearest action, or the rule) with the guide
// probability of the episode.
// Its draws come from the episode's rng, and none at all while train.guide is 0.
class Behaviour {
 public:
  // Draws whether the episode is guided when train.guide_per is episode.
  Behaviour(const Env& env, const TrainConfig& c, int episode, Rng& rng);
  // The action in the state of `o`, the current observation.
  int Act(const Learner& learner, const Observation& o, double epsilon, Rng& rng) const;
  bool guided_episode() const { return guided_episode_; }

 private:
  const TrainConfig& c_;
  PdConfig pd_;
  ActionSet actions_;
  double p_step_ = 0;            // probability that a step takes the demonstrator's action
  bool guided_episode_ = false;  // the demonstrator drives the whole episode
};

constexpr int kExploringCandidates = 64;   // poses drawn per exploring start
constexpr double kExploringMargin = 0.05;  // meters beyond the collision distance

}  // namespace wallfollow
