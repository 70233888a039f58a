#pragma once

#include <string>
#include <vector>
#include <wallfollow/map.hpp>

namespace wallfollow {

// The benchmark's generated scenes (README "Performance"):
//   maze1000     a 20 m x 20 m perfect maze drawn in 0.5 m pieces (1,936 surfaces as drawn)
//   scatter1000  a 20 m x 20 m room with 260 free-standing 0.8 m walls (1,048 surfaces)
//   rosgrid      a 400 x 400 map_server floor plan at 5 cm, through the ROS importer
// "largemaze" is the shipped map, loaded by the caller.
std::vector<std::string> BenchSceneNames();

// Generates a scene by name, deterministically. Throws InputError for an unknown name.
Map GenerateBenchScene(const std::string& name);

}  // namespace wallfollow
