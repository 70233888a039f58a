#include <cmath>
#include <set>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/task_check.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {
namespace {

constexpr size_t kMaxTaskName = 64;

bool Representable(double v) { return std::isfinite(v) && std::abs(v) <= kMaxPoseValue; }

bool Inside(const Map& map, Vec2 p) {
  return p.x >= map.lower.x && p.x <= map.upper.x && p.y >= map.lower.y && p.y <= map.upper.y;
}

}  // namespace

bool PoseRepresentable(const Pose& pose) {
  return Representable(pose.x) && Representable(pose.y) && Representable(pose.yaw);
}

void CheckTaskName(const std::string& name, const std::string& where) {
  bool ok = !name.empty() && name.size() <= kMaxTaskName && name.front() != ' ' &&
            name.back() != ' ' && name != "." && name != "..";
  for (const char c : name) {
    const bool allowed = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                         (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.' || c == ' ';
    ok = ok && allowed;
  }
  if (!ok) {
    throw InputError(where,
                     "a task name of 1 to 64 ASCII letters, digits, '_', '-', '.' or spaces (it "
                     "names a figure file and a CSV column), got '" +
                         name + "'");
  }
}

void CheckTask(const Map& map, const Task& task, const std::string& where) {
  CheckTaskName(task.name, where);
  const std::string what = "task " + task.name + ": ";
  if (!PoseRepresentable(task.start)) {
    throw InputError(where, what + "a start of finite numbers within +-" +
                                FormatDouble(kMaxPoseValue) + " (meters, radians), got (" +
                                FormatDouble(task.start.x) + ", " + FormatDouble(task.start.y) +
                                ", " + FormatDouble(task.start.yaw) + ")");
  }
  const Circle& g = task.goal;
  if (!Representable(g.center.x) || !Representable(g.center.y) || !Representable(g.radius) ||
      !(g.radius > 0)) {
    throw InputError(where, what + "a goal of finite numbers within +-" +
                                FormatDouble(kMaxPoseValue) + " and a positive radius");
  }
  const Vec2 start{task.start.x, task.start.y};
  // An imported grid map's bounds hold its own poses; its image is what it knows. Where the
  // point is and where the map lies, so a typed coordinate is found at once.
  const auto outside = [&](const char* which, const Vec2& p) {
    return InputError(
        where, what + which + " inside the map" + (map.area.empty() ? "'s bounds" : "'s image") +
                   " (" + FormatRounded(map.lower.x) + ".." + FormatRounded(map.upper.x) + " x " +
                   FormatRounded(map.lower.y) + ".." + FormatRounded(map.upper.y) + "), but (" +
                   FormatDouble(p.x) + ", " + FormatDouble(p.y) + ") is outside it");
  };
  if (!Inside(map, start) || !InArea(map, start)) throw outside("a start", start);
  if (!Inside(map, g.center) || !InArea(map, g.center)) throw outside("a goal", g.center);
  if (ClearanceBruteForce(map, start) <= 0.0) {
    throw InputError(where, what + "a start in free space, but (" + FormatDouble(start.x) + ", " +
                                FormatDouble(start.y) + ") is inside a wall");
  }
  if (std::hypot(start.x - g.center.x, start.y - g.center.y) <= g.radius) {
    throw InputError(where, what +
                                "a goal circle that does not contain the start (it would pass "
                                "without moving)");
  }
  if (!(task.time_limit > 0) || !std::isfinite(task.time_limit)) {
    throw InputError(where, what + "a positive finite time limit");
  }
}

void CheckTasks(const Map& map, const std::vector<Task>& tasks, const std::string& where) {
  std::set<std::string> names;
  for (const Task& t : tasks) {
    CheckTask(map, t, where);
    if (!names.insert(t.name).second) {
      throw InputError(where, "each task name once, but '" + t.name + "' is given twice");
    }
  }
}

}  // namespace wallfollow
