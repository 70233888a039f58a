#include <algorithm>
#include <cassert>
#include <wallfollow/vec_env.hpp>

namespace wallfollow {

VecEnv::VecEnv(const WorldList& worlds, const EnvConfig& config, int n, std::uint64_t seed,
               int threads, int max_steps)
    : slots_(static_cast<size_t>(n)),
      pool_(std::max(1, std::min(threads, n))),
      seed_(seed),
      beams_(config.lidar.num_beams),
      max_steps_(max_steps) {
  assert(n > 0 && max_steps > 0);
  for (Slot& s : slots_) s.envs = std::make_unique<EnvSet>(worlds, config);
}

void VecEnv::ResetSlot(size_t i, float* obs, std::int32_t* state) {
  Slot& s = slots_[i];
  Rng rng(DeriveSeed(DeriveSeed(seed_, i), s.episode++));
  s.env = &s.envs->at(s.envs->Draw(rng));
  state[i] = s.env->Reset(rng).state();
  s.steps = 0;
  const auto scan = s.env->scan();
  std::copy(scan.begin(), scan.end(), obs + i * static_cast<size_t>(beams_));
}

void VecEnv::Reset(std::uint64_t seed, float* obs, std::int32_t* state) {
  seed_ = seed;
  for (Slot& s : slots_) s.episode = 0;
  pool_.Run(slots_.size(), [&](size_t i) { ResetSlot(i, obs, state); });
}

void VecEnv::Step(const std::int32_t* actions, float* obs, std::int32_t* state, double* reward,
                  std::uint8_t* terminated, std::uint8_t* truncated) {
  pool_.Run(slots_.size(), [&](size_t i) {
    Slot& s = slots_[i];
    const StepResult r = s.env->Step(actions[i]);
    ++s.steps;
    reward[i] = r.reward;
    terminated[i] = r.collided ? 1 : 0;
    truncated[i] = !r.collided && s.steps >= max_steps_ ? 1 : 0;
    if (terminated[i] || truncated[i]) {
      ResetSlot(i, obs, state);
      return;
    }
    state[i] = r.observation->state();
    const auto scan = s.env->scan();
    std::copy(scan.begin(), scan.end(), obs + i * static_cast<size_t>(beams_));
  });
}

}  // namespace wallfollow
