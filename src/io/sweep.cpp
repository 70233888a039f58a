#include <algorithm>
#include <cassert>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/parallel.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/sweep.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {
namespace {}  // namespace

std::vector<std::vector<std::pair<std::string, std::string>>> ExpandGrid(
    const std::vector<std::string>& grid_flags, const Config& base) {
  std::vector<std::vector<std::pair<std::string, std::string>>> combos = {{}};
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
    const auto values = Split(flag.substr(eq + 1), ',');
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
  for (size_t k = 0; k < combos.size(); ++k) {
    for (int r = 0; r < runs; ++r) {
      RunSpec s;
      s.run = static_cast<int>(k) * runs + r;
      s.combo = static_cast<int>(k);
      s.settings = combos[k];
      s.config = base;
      for (const auto& [key, value] : combos[k]) SetConfigValue(s.config, key, value, "--grid");
      s.config.train.seed = base.train.seed + static_cast<std::uint64_t>(r);
      ValidateConfig(s.config);
      specs.push_back(std::move(s));
    }
  }
  return specs;
}

}  // namespace wallfollow
