#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include <wallfollow/map.hpp>

namespace wallfollow {

// The benchmark's generated scenes (README "Performance"):
//   maze1000     a 20 m x 20 m perfect maze drawn in 0.5 m pieces (1,936 surfaces as drawn)
//   scatter1000  a 20 m x 20 m room with 260 free-standing 0.8 m walls (1,048 surfaces)
//   rosgrid      a 400 x 400 map_server floor plan at 5 cm, through the ROS importer
//   slam60       a 1200 x 1200 SLAM-like building at 5 cm (60 m x 60 m): corridors, rooms,
//                doorways, furniture, pixel noise and unknown patches, through the ROS importer
// "largemaze" is the shipped map, loaded by the caller.
std::vector<std::string> BenchSceneNames();

// Generates a scene by name, deterministically. Throws InputError for an unknown name.
Map GenerateBenchScene(const std::string& name);

// A SLAM-like occupancy image of a building, `width` x `height` cells of `resolution` meters, in
// map_server gray values (254 free, 0 occupied, 205 unknown), row 0 at the top. Rows of rooms
// with doorways along corridors, furniture (some turned), pillars, a slanted wall, unknown
// patches, speckle of one to three cells and rough wall faces. Deterministic in `seed`. With
// `rotation` (radians) the building is drawn turned by that angle about the image centre, as SLAM
// draws a building mapped at an angle to its walls: every wall a staircase of cells.
std::vector<std::uint8_t> GenerateSlamImage(int width, int height, double resolution,
                                            std::uint64_t seed, double rotation = 0.0);

// A SLAM-like piece of a building for the generated "building" courses, `cells` x `cells` of
// `resolution` meters in map_server gray values, turned by an angle drawn from `seed` (every wall a
// staircase of cells): a rectangle of outer walls with side rooms off it through 0.7-1.2 m doors,
// inside it a room whose 4-7 corners range from acute to reflex, its walls broken by 0.6-1.5 m
// doorways and gaps, stub walls into the corridor round it, furniture against walls and pillars
// 0.6-1.2 m from them, speckle and rough wall faces.
// Deterministic in `seed`.
std::vector<std::uint8_t> GenerateSlamRoomImage(int cells, double resolution, std::uint64_t seed);

// Writes GenerateSlamImage(cells, cells, resolution, seed, rotation) as map_server files
// DIR/NAME.pgm and DIR/NAME.yaml (created or replaced atomically); returns the YAML's path.
std::string WriteSlamBuilding(const std::string& dir, const std::string& name, int cells,
                              std::uint64_t seed, double resolution = 0.05, double rotation = 0.0);

}  // namespace wallfollow
