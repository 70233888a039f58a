#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>
#include <wallfollow/map.hpp>

namespace wallfollow {

// The families of generated courses. Every course starts the robot 0.75 m from a wall on its
// right, heading along it, and puts the goal where only following that wall leads.
constexpr const char* kCourseFamilies[] = {
    "inside_corner",   // a left turn of 30-150 degrees into a wall ahead
    "outside_corner",  // the wall turns away by 30-150 degrees
    "wall_end",        // round the free end of a thin or thick wall and back
    "dead_end",        // a corridor 1.2-3 m wide, closed at its end
    "pillar",          // three quarters round a round or square pillar
    "zigzag",          // a wall that alternates +-20-60 degree turns
    "curve",           // a polygonal arc, convex or concave
    "doorway",         // out of a room through a doorway and back along its outside
    "slam_grid",       // a noisy occupancy-grid room (ROS map_server) with a notch
    "pillar_wall",     // past a pillar 0.6-1.5 m from the wall
    "nook",            // an outside corner, then an inside one, with clutter in the nook
    "clutter",         // a wall with legs, boxes and shelves against it
};
constexpr int kNumCourseFamilies = sizeof(kCourseFamilies) / sizeof(kCourseFamilies[0]);
// A family outside the twelve that gen: suites take in turn (so that their courses stay the
// same): SLAM-like pieces of buildings (GenerateSlamRoomImage) with up to four starts 0.75 m from a
// wall and a task from each, its goal where the PD controller got after 20 s. Suites "bld:N:SEED".
constexpr const char* kBuildingFamily = "building";
constexpr int kBuildingFamilyIndex = kNumCourseFamilies;

// One generated course: an ordinary map file's text (and image, for occupancy grids).
struct GeneratedCourse {
  std::string name;    // "<family>-<seed>", also the task's name
  std::string family;  // one of kCourseFamilies
  std::uint64_t seed = 0;
  int attempts = 1;                // drafts drawn until the reference controller solved one
  bool solved = false;             // whether the PD controller reaches the goal of the kept draft
  std::string yaml;                // a wallfollow map, or a ROS map_server YAML when `gray` is set
  std::string image;               // the image file name the ROS YAML refers to ("<name>.pgm")
  int width = 0, height = 0;       // cells
  std::vector<std::uint8_t> gray;  // 8-bit PGM pixels, row 0 at the top
  // A building course's map as parsing `yaml` and `gray` gives it (imported once, when drawn).
  std::shared_ptr<const Map> map;
};

// Generates the course of `family` (an index into kCourseFamilies, or kBuildingFamilyIndex) from
// `seed`. Drafts are drawn
// from DeriveSeed(seed, attempt) until the classical PD controller reaches the goal (at most 32;
// the last draft is kept otherwise, and `attempts` says so). Deterministic in (family, seed).
GeneratedCourse GenerateCourse(int family, std::uint64_t seed);

// The map of a generated course, exactly as loading its written files gives it.
Map CourseMap(const GeneratedCourse& course);

// Writes `<dir>/<name>.yaml` (and `<name>.pgm`), atomically. Returns the YAML path.
std::string WriteCourse(const GeneratedCourse& course, const std::string& dir);

}  // namespace wallfollow
