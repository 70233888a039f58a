#pragma once

#include <cstdint>
#include <memory>
#include <vector>
#include <wallfollow/env_set.hpp>
#include <wallfollow/parallel.hpp>
#include <wallfollow/rng.hpp>

namespace wallfollow {

// n environments stepped together on a worker pool, EnvPool style: one call steps all of them and
// writes batched outputs into caller-owned buffers. An environment whose episode ends (collision:
// terminated; max_steps reached: truncated) is reset at once and returns the new episode's first
// observation. Episode e of environment i draws from Rng(DeriveSeed(DeriveSeed(seed, i), e)), so
// the outputs depend on (seed, i) and the actions alone, never on the thread count.
class VecEnv {
 public:
  // `worlds` must outlive the VecEnv. max_steps > 0.
  VecEnv(const WorldList& worlds, const EnvConfig& config, int n, std::uint64_t seed, int threads,
         int max_steps);

  int size() const { return static_cast<int>(slots_.size()); }
  int num_beams() const { return beams_; }

  // Resets every environment (episode counters restart at 0 under `seed`). Writes n * num_beams
  // ranges and n states.
  void Reset(std::uint64_t seed, float* obs, std::int32_t* state);
  // Steps environment i with actions[i]; writes the observations (after an auto-reset where the
  // episode ended), states, rewards and the end flags of the step.
  void Step(const std::int32_t* actions, float* obs, std::int32_t* state, double* reward,
            std::uint8_t* terminated, std::uint8_t* truncated);

 private:
  struct Slot {
    std::unique_ptr<EnvSet> envs;
    Env* env = nullptr;  // the current episode's world, owned by envs
    std::uint64_t episode = 0;
    int steps = 0;
  };
  void ResetSlot(size_t i, float* obs, std::int32_t* state);

  std::vector<Slot> slots_;
  WorkerPool pool_;
  std::uint64_t seed_;
  int beams_;
  int max_steps_;
};

}  // namespace wallfollow
