// Fuzz target: wallfollow map YAML, then the simulator on whatever loads (index, Box2D, LiDAR).
#include <cstdint>
#include <string>
#include <wallfollow/env.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/wall_index.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wallfollow;
  try {
    const Map map = ParseMap(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    if (map.boxes.size() + map.circles.size() > 200) return 0;
    const WallIndex index(map);
    Env env(index, EnvConfig{});
    const Pose start = map.starts.empty() ? Pose{} : map.starts.front();
    env.ResetTo(start);
    for (int a = 0; a < 9; ++a) env.Step(a);
  } catch (const InputError&) {
  }
  return 0;
}
