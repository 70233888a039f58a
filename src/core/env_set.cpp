#include <cassert>
#include <wallfollow/env_set.hpp>

namespace wallfollow {

EnvSet::EnvSet(const WorldList& worlds, const EnvConfig& config) {
  assert(!worlds.indices.empty());
  assert(worlds.weights.empty() || worlds.weights.size() == worlds.indices.size());
  for (const WallIndex* index : worlds.indices) {
    owned_.push_back(std::make_unique<Env>(*index, config));
    envs_.push_back(owned_.back().get());
  }
  SetWeights(worlds.weights.empty() ? std::vector<double>(envs_.size(), 1.0) : worlds.weights);
}

void EnvSet::SetWeights(const std::vector<double>& weights) {
  assert(weights.size() == envs_.size());
  cumulative_.clear();
  double total = 0;
  for (double w : weights) {
    total += w;
    cumulative_.push_back(total);
  }
  assert(total > 0);
  for (double& c : cumulative_) c /= total;
}

EnvSet::EnvSet(Env& env) : envs_{&env}, cumulative_{1.0} {}

size_t EnvSet::Draw(Rng& rng) const {
  if (envs_.size() == 1) return 0;
  const double u = rng.Uniform();
  for (size_t k = 0; k + 1 < cumulative_.size(); ++k) {
    if (u < cumulative_[k]) return k;
  }
  return cumulative_.size() - 1;
}

}  // namespace wallfollow
