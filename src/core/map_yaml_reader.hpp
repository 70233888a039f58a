// The pieces shared by the two YAML map formats (wallfollow maps and ROS map_server maps):
// a field reader that turns every problem into an InputError at the node's line, the starts and
// tasks both formats may carry, and the hand-over from the YAML loader to the ROS importer.
// Private to src/core.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {

constexpr double kMaxCoordinate = 1e4;  // meters
// The smallest wall thickness, wall length and obstacle radius: what Box2D's float32 still
// resolves at kMaxCoordinate (1e-300 read as 0, a solid of no area).
constexpr double kMinSolidSize = 1e-3;  // meters

// Reads YAML values, turning every problem into an InputError at the node's line.
class MapReader {
 public:
  explicit MapReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& expected) const {
    const int line = node.IsDefined() ? node.Mark().line + 1 : 0;
    throw InputError(source_, line, field + ": expected " + expected);
  }

  double Number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsDefined()) Fail(node, field, "a number (missing)");
    if (!node.IsScalar()) Fail(node, field, "a number");
    const std::optional<double> value = ParseDecimal(node.Scalar());
    if (!value) Fail(node, field, "a finite number, got '" + node.Scalar() + "'");
    return *value;
  }

  double Positive(const YAML::Node& node, const std::string& field) const {
    const double v = Number(node, field);
    if (v <= 0.0) Fail(node, field, "a positive number, got " + node.Scalar());
    return v;
  }

  // Coordinates, lengths and radii: within +-kMaxCoordinate meters, where Box2D's float32 still
  // resolves a millimetre.
  std::vector<double> Tuple(const YAML::Node& node, const std::string& field, size_t n,
                            const std::string& shape) const {
    if (!node.IsDefined()) Fail(node, field, shape + " (missing)");
    if (!node.IsSequence() || node.size() != n) Fail(node, field, shape);
    std::vector<double> out;
    for (size_t i = 0; i < n; ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      out.push_back(Number(node[i], f));
      if (std::abs(out.back()) > kMaxCoordinate) {
        Fail(node[i], f, "a value within +-" + FormatDouble(kMaxCoordinate) + " (meters, radians)");
      }
    }
    return out;
  }

  double Length(const YAML::Node& node, const std::string& field) const {
    const double v = Positive(node, field);
    if (v > kMaxCoordinate) Fail(node, field, "at most " + FormatDouble(kMaxCoordinate) + " m");
    if (v < kMinSolidSize) Fail(node, field, "at least " + FormatDouble(kMinSolidSize) + " m");
    return v;
  }

  double Angle(const YAML::Node& node, const std::string& field) const {
    const double v = Number(node, field);
    if (std::abs(v) > kMaxCoordinate) {
      Fail(node, field, "a value within +-" + FormatDouble(kMaxCoordinate) + " (radians)");
    }
    return v;
  }

  Pose PoseOf(const YAML::Node& node, const std::string& field) const {
    const auto v = Tuple(node, field, 3, "[x, y, yaw] in meters and radians");
    return {v[0], v[1], v[2]};
  }

  Circle CircleOf(const YAML::Node& node, const std::string& field) const {
    const auto v = Tuple(node, field, 3, "[x, y, r] in meters");
    if (v[2] <= 0.0) Fail(node, field, "a positive radius");
    return {{v[0], v[1]}, v[2]};
  }

  std::string String(const YAML::Node& node, const std::string& field) const {
    if (!node.IsDefined()) Fail(node, field, "a string (missing)");
    if (!node.IsScalar()) Fail(node, field, "a string");
    return node.Scalar();
  }

  // A map's name: reports, summary.json and the figures' legends tell worlds apart by it.
  std::string Name(const YAML::Node& node, const std::string& field) const {
    const std::string name = String(node, field);
    if (Trim(name).empty()) Fail(node, field, "a non-empty name");
    return name;
  }

  bool Bool(const YAML::Node& node, const std::string& field) const {
    if (!node.IsDefined()) Fail(node, field, "true/false or 0/1 (missing)");
    if (!node.IsScalar()) Fail(node, field, "true/false or 0/1");
    bool b = false;
    if (YAML::convert<bool>::decode(node, b)) return b;
    const std::optional<std::int64_t> i = ParseInteger(node.Scalar(), 0, 1);
    if (i) return *i == 1;
    Fail(node, field, "true/false or 0/1, got '" + node.Scalar() + "'");
  }

  void CheckKeys(const YAML::Node& node, const std::string& field,
                 std::initializer_list<const char*> allowed) const {
    if (!node.IsMap()) Fail(node, field, "a mapping");
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        Fail(kv.first, field.empty() ? key : field + "." + key, "one of the keys " + list);
      }
    }
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// Reads `starts` and `tasks` into `map`, whose solids are already loaded, rejecting start poses
// inside them.
void ParsePoses(const YAML::Node& root, const MapReader& r, Map& map);

// Passes every task through the one task check (wallfollow/task_check.hpp), naming its line, and
// refuses a task name given twice. Run once the bounds are known.
void CheckParsedTasks(const YAML::Node& root, const MapReader& r, const Map& map);

// The file a ROS map's `image` field names: as written when absolute, else beside the YAML file
// `yaml_path` (map_server's rule).
inline std::string RosImagePath(const std::string& yaml_path, const std::string& image) {
  const std::filesystem::path p = image;
  return p.is_relative() ? (std::filesystem::path(yaml_path).parent_path() / p).string() : image;
}

// Imports the ROS map_server map whose YAML file `path` holds `root` (it has an `image` key):
// reads the image beside it and turns its occupancy grid into geometry.
Map LoadRosMap(const YAML::Node& root, const MapReader& r, const std::string& path);

}  // namespace wallfollow
