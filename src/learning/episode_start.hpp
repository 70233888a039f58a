#pragma once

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

constexpr int kExploringCandidates = 64;   // poses drawn per exploring start
constexpr double kExploringMargin = 0.05;  // meters beyond the collision distance

}  // namespace wallfollow
