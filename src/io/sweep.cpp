#include <algorithm>
#include <cassert>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/parallel.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/sweep.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {
namespace {

// The most runs one sweep plans (combinations times --runs): each is a folder and a record in
// memory, and the run index must stay printable as run-NNN in an int.
constexpr std::int64_t kMaxSweepRuns = 1000000;

}  // namespace

std::vector<std::vector<std::pair<std::string, std::string>>> ExpandGrid(
    const std::vector<std::string>& grid_flags, const Config& base) {
  std::vector<std::vector<std::pair<std::string, std::string>>> combos = {{}};
  std::vector<std::string> keys;
  for (const std::string& flag : grid_flags) {
    const size_t eq = flag.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == flag.size()) {
      throw InputError("--grid", "expected key=v1,v2,..., got '" + flag + "'");
    }
    const std::string key = flag.substr(0, eq);
    if (key == "train.suite" || key == "validate.suite" || key.rfind("index.", 0) == 0) {
      throw InputError("--grid", key +
                                     ": the worlds are shared by every run of a sweep; run one "
                                     "sweep per value instead");
    }
    if (key.rfind("actions.", 0) == 0) {
      throw InputError("--grid",
                       key + ": list-valued keys cannot be swept (values are comma-separated)");
    }
    // A key swept twice would label each run with one value while it ran with the other.
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) {
      throw InputError(
          "--grid", key + ": given twice; list all its values in one --grid " + key + "=v1,v2,...");
    }
    keys.push_back(key);
    const auto values = Split(flag.substr(eq + 1), ',', EmptyItems::kKeep);
    std::set<std::string> seen;
    for (const auto& v : values) {
      if (!seen.insert(Trim(v)).second) {
        throw InputError("--grid",
                         key + ": each value once, but '" + Trim(v) + "' is listed twice");
      }
    }
    if (combos.size() * values.size() > static_cast<size_t>(kMaxSweepRuns)) {
      throw InputError("--grid", "at most " + std::to_string(kMaxSweepRuns) +
                                     " combinations in one sweep (split it with --shard)");
    }
    for (const auto& v : values) {
      Config probe = base;
      SetConfigValue(probe, key, v, "--grid " + key);
    }
    std::vector<std::vector<std::pair<std::string, std::string>>> next;
    for (const auto& combo : combos) {
      for (const auto& v : values) {
        auto c = combo;
        c.emplace_back(key, v);
        next.push_back(std::move(c));
      }
    }
    combos = std::move(next);
  }
  return combos;
}

std::vector<RunSpec> PlanSweep(const Config& base, const std::vector<std::string>& grid_flags,
                               int runs) {
  std::vector<RunSpec> specs;
  const auto combos = ExpandGrid(grid_flags, base);
  // Checked before anything is built: runs x combinations is the sweep's size.
  if (runs < 1 || static_cast<std::int64_t>(combos.size()) * runs > kMaxSweepRuns) {
    throw InputError("--runs", "at most " + std::to_string(kMaxSweepRuns) +
                                   " runs in one sweep (--runs x grid combinations), got " +
                                   std::to_string(runs) + " x " + std::to_string(combos.size()));
  }
  for (size_t k = 0; k < combos.size(); ++k) {
    for (int r = 0; r < runs; ++r) {
      RunSpec s;
      s.run = static_cast<int>(k) * runs + r;
      s.combo = static_cast<int>(k);
      s.settings = combos[k];
      s.config = base;
      for (const auto& [key, value] : combos[k]) SetConfigValue(s.config, key, value, "--grid");
      // Seeds count up from the combination's train.seed: the gridded one when it is swept. The
      // last run's seed must not wrap around to 0 (it would repeat another sweep's runs).
      if (s.config.train.seed >
          std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(runs - 1)) {
        throw InputError("--runs", "seeds up to 18446744073709551615, but train.seed " +
                                       std::to_string(s.config.train.seed) + " and " +
                                       std::to_string(runs) + " runs count beyond it");
      }
      s.config.train.seed += static_cast<std::uint64_t>(r);
      ValidateConfig(s.config);
      specs.push_back(std::move(s));
    }
  }
  return specs;
}

}  // namespace wallfollow
