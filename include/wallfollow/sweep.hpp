#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include <wallfollow/config.hpp>

namespace wallfollow {

// Planning a sweep of many independent learners: grid combinations times seeds.

// One learner of a sweep.
struct RunSpec {
  int run = 0;                                                // global index in the sweep
  int combo = 0;                                              // index of its grid combination
  std::vector<std::pair<std::string, std::string>> settings;  // its grid values, key -> text
  Config config;                                              // resolved, seed included
};

// Expands repeated "key=v1,v2,..." grid flags into combinations (first flag slowest). Each
// combination applies its values to `base` with SetConfigValue; throws InputError, also for a key
// given twice, a value listed twice or more than a million combinations.
std::vector<std::vector<std::pair<std::string, std::string>>> ExpandGrid(
    const std::vector<std::string>& grid_flags, const Config& base);

// The runs of a sweep: for each combination, `runs` learners with seeds seed, seed + 1, ... where
// seed is the combination's train.seed (gridded or the base's). Run index = combo * runs + r.
// Throws InputError for more than a million runs.
std::vector<RunSpec> PlanSweep(const Config& base, const std::vector<std::string>& grid_flags,
                               int runs);

}  // namespace wallfollow
