// Fuzz target: a ROS map_server YAML and its image (PGM or PNG), split by "---8<---".
#include <cstdint>
#include <string>
#include <wallfollow/error.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/wall_index.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wallfollow;
  const auto [yaml, image] = fuzz::SplitInput(data, size);
  const bool png = image.rfind("\x89PNG", 0) == 0;
  fuzz::WriteScratch(png ? "map.png" : "map.pgm", image);
  const std::string doc = yaml + "\nimage: " + (png ? "map.png" : "map.pgm") + "\n";
  try {
    const Map map = LoadMap(fuzz::WriteScratch("map.yaml", doc));
    const WallIndex index(map);
    (void)index.Clearance({0.0, 0.0});
  } catch (const InputError&) {
  }
  return 0;
}
