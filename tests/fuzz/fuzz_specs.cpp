// Fuzz target: the specs users type and Python passes, line by line. "grid K=V,..." lines are
// --grid flags planned into a sweep; "task X Y YAW GX GY R" lines are custom tasks checked against
// a small map and, when accepted, placed in the world (Box2D must never see a value it asserts
// on); "robot NAME" picks a robot profile; any other line is a --set assignment or a Python
// settings entry, resolved as the bindings resolve them (ResolveConfig over a preset), and a
// configuration that resolves drives an environment as wallfollow.Env does: reset to a free pose
// and to a random start, a step of every action and one command.
#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>
#include <wallfollow/config.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/sweep.hpp>
#include <wallfollow/task_check.hpp>
#include <wallfollow/text.hpp>
#include <wallfollow/wall_index.hpp>

namespace {

constexpr size_t kMaxFuzzCombos = 2000;  // keeps one input fast; the planner's own bound is 1e6

const wallfollow::Map& SmallMap() {
  static const wallfollow::Map map = wallfollow::ParseMap(
      "walls:\n  - points: [[-3, -3], [3, -3], [3, 3], [-3, 3], [-3, -3]]\n", "fuzz-map.yaml");
  return map;
}

void FuzzTask(const std::string& line) {
  using namespace wallfollow;
  std::istringstream in(line.substr(5));
  std::vector<double> v;
  std::string word;
  while (in >> word && v.size() < 6) v.push_back(std::strtod(word.c_str(), nullptr));
  if (v.size() < 6) return;
  Task t;
  t.name = "fuzz";
  t.start = {v[0], v[1], v[2]};
  t.goal = {{v[3], v[4]}, v[5]};
  try {
    CheckTask(SmallMap(), t, "fuzz");
  } catch (const InputError&) {
    return;
  }
  static const WallIndex index(SmallMap());
  Env env(index, EnvConfig{});
  env.ResetTo(t.start);
  env.Step(4);
}

void FuzzGrid(const std::vector<std::string>& flags) {
  size_t combos = 1;
  for (const auto& f : flags) {
    combos *= static_cast<size_t>(std::count(f.begin(), f.end(), ',') + 1);
    if (combos > kMaxFuzzCombos) return;
  }
  try {
    (void)wallfollow::PlanSweep(wallfollow::Config{}, flags, 2);
  } catch (const wallfollow::InputError&) {
  }
}

// What the bindings do with settings that resolve: an environment on a map, reset and stepped.
// A pose or spawn the settings' robot does not fit is an InputError, as in Python.
void FuzzEnv(const wallfollow::Config& config) {
  using namespace wallfollow;
  const WallIndex index(SmallMap(), config.index);
  Env env(index, config.env);
  try {
    env.ResetTo({0, 0, 0});
    for (int a = 0; a < kNumActions; ++a) env.Step(a);
    Rng rng(1);
    env.Reset(rng);
    env.StepCommand(config.env.actions.v(0), -config.env.actions.w(0));
  } catch (const InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wallfollow;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream lines(text);
  std::string line;
  std::vector<std::string> grid;
  ConfigSources sources;
  sources.preset = size % 2 == 0 ? "report" : "default";
  while (std::getline(lines, line)) {
    if (line.rfind("grid ", 0) == 0) {
      grid.push_back(line.substr(5));
    } else if (line.rfind("task ", 0) == 0) {
      FuzzTask(line);
    } else if (line.rfind("robot ", 0) == 0) {
      sources.robot = line.substr(6);
    } else {
      sources.sets.push_back(line);
    }
  }
  FuzzGrid(grid);
  Config config;
  try {
    config = ResolveConfig(sources);
  } catch (const InputError&) {
    return 0;
  }
  (void)ConfigToYaml(config);
  FuzzEnv(config);
  return 0;
}
