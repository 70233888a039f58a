#pragma once

#include <memory>
#include <vector>
#include <wallfollow/env.hpp>
#include <wallfollow/rng.hpp>
#include <wallfollow/wall_index.hpp>

namespace wallfollow {

// The maps a learner trains on and how often each is drawn. Non-owning: the indices (and their
// maps) must outlive every EnvSet made from it.
struct WorldList {
  std::vector<const WallIndex*> indices;
  std::vector<double> weights;  // relative, one per index; empty: uniform
};

// Several environments, one per map, for training on many worlds: each episode first draws its
// world from the episode's generator (no draw when there is only one, so a one-map run draws
// exactly what the report's algorithm draws).
class EnvSet {
 public:
  // One Env per world of `worlds`, each with `config`.
  EnvSet(const WorldList& worlds, const EnvConfig& config);
  // A single, caller-owned environment (which must outlive this set).
  explicit EnvSet(Env& env);

  size_t size() const { return envs_.size(); }
  Env& at(size_t k) { return *envs_[k]; }
  // Draws an episode's world.
  size_t Draw(Rng& rng) const;
  // Replaces the relative weight of every world (size() of them, not all zero).
  void SetWeights(const std::vector<double>& weights);

 private:
  std::vector<std::unique_ptr<Env>> owned_;
  std::vector<Env*> envs_;          // non-owning views, into owned_ or the caller's
  std::vector<double> cumulative_;  // normalised cumulative weights
};

}  // namespace wallfollow
