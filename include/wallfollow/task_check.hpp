#pragma once

#include <string>
#include <vector>
#include <wallfollow/map.hpp>

namespace wallfollow {

// The one check every task passes, wherever it comes from (a map file, --start/--goal, a
// generated course): the numbers every later step relies on, so nothing downstream (Box2D's
// float32 body, a figure's file name, a runs.csv column) meets a value it cannot represent.

// Coordinates, radii and yaw: within +-kMaxPoseValue (meters, radians), where Box2D's float32
// still resolves a millimetre.
constexpr double kMaxPoseValue = 1e4;

// Whether every field of `pose` is finite and within +-kMaxPoseValue.
bool PoseRepresentable(const Pose& pose);

// A task name: 1 to 64 characters of ASCII letters, digits, '_', '-', '.' and ' ' (no '/', ',', or
// control characters: it names a figure file and a CSV column). Throws InputError naming `where`.
void CheckTaskName(const std::string& name, const std::string& where);

// Checks `task` against `map`: its name (CheckTaskName), a representable start inside the map's
// bounds and in free space, a goal of positive radius inside the bounds that does not already
// contain the start (it would pass in one step), and a positive finite time limit. Throws
// InputError naming `where` and the task.
void CheckTask(const Map& map, const Task& task, const std::string& where);

// CheckTask for each task, and each name once. Throws InputError naming `where`.
void CheckTasks(const Map& map, const std::vector<Task>& tasks, const std::string& where);

}  // namespace wallfollow
