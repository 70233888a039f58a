#include <png.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <wallfollow/error.hpp>
#include <wallfollow/image.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>

#include "yaml_util.hpp"

namespace wallfollow {
namespace {

constexpr double kDefaultWallThickness = 0.077;     // meters, the course world's walls
constexpr double kDefaultTimeLimit = 60.0;          // simulated seconds
constexpr double kMaxCoordinate = 1e4;              // meters
constexpr double kMaxTimeLimit = 1e6;               // simulated seconds, within the step counter
constexpr size_t kMaxImageCells = size_t{1} << 28;  // cells; a 16384 x 16384 map

// Reads YAML values, turning every problem into an InputError at the node's line.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& expected) const {
    const int line = node.IsDefined() ? node.Mark().line + 1 : 0;
    throw InputError(source_, line, field + ": expected " + expected);
  }

  double Number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsDefined()) Fail(node, field, "a number (missing)");
    if (!node.IsScalar()) Fail(node, field, "a number");
    double value = 0.0;
    if (!YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
      Fail(node, field, "a finite number, got '" + node.Scalar() + "'");
    }
    return value;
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

  bool Bool(const YAML::Node& node, const std::string& field) const {
    if (!node.IsDefined()) Fail(node, field, "true/false or 0/1 (missing)");
    if (!node.IsScalar()) Fail(node, field, "true/false or 0/1");
    bool b = false;
    if (YAML::convert<bool>::decode(node, b)) return b;
    int i = 0;
    if (YAML::convert<int>::decode(node, i) && (i == 0 || i == 1)) return i == 1;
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

Box SegmentBox(Vec2 a, Vec2 b, double thickness) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  // Square caps: each piece extends half a thickness past its end points, closing corners.
  return {{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)},
          0.5 * len + 0.5 * thickness,
          0.5 * thickness,
          std::atan2(dy, dx)};
}

void CheckStartFree(const Reader& r, const Map& map, const YAML::Node& node,
                    const std::string& field, const Pose& p) {
  if (ClearanceBruteForce(map, {p.x, p.y}) <= 0.0) {
    r.Fail(node, field,
           "a pose in free space, but (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
               ") is inside a wall");
  }
}

// Reads `starts` and `tasks` into `map`, whose solids are already loaded, rejecting start poses
// inside them.
void ParsePoses(const YAML::Node& root, const Reader& r, Map& map) {
  if (const YAML::Node starts = root["starts"]) {
    if (!starts.IsSequence()) r.Fail(starts, "starts", "a list of [x, y, yaw]");
    for (size_t i = 0; i < starts.size(); ++i) {
      const std::string field = "starts[" + std::to_string(i) + "]";
      map.starts.push_back(r.PoseOf(starts[i], field));
      CheckStartFree(r, map, starts[i], field, map.starts.back());
    }
  }
  if (const YAML::Node tasks = root["tasks"]) {
    if (!tasks.IsSequence()) r.Fail(tasks, "tasks", "a list of tasks");
    for (size_t i = 0; i < tasks.size(); ++i) {
      const YAML::Node t = tasks[i];
      const std::string field = "tasks[" + std::to_string(i) + "]";
      r.CheckKeys(t, field, {"name", "start", "goal", "time_limit"});
      Task task;
      task.name = t["name"] ? r.String(t["name"], field + ".name") : "task" + std::to_string(i);
      if (!t["start"]) r.Fail(t, field + ".start", "[x, y, yaw] (missing)");
      if (!t["goal"]) r.Fail(t, field + ".goal", "[x, y, r] (missing)");
      task.start = r.PoseOf(t["start"], field + ".start");
      CheckStartFree(r, map, t["start"], field + ".start", task.start);
      task.goal = r.CircleOf(t["goal"], field + ".goal");
      task.time_limit =
          t["time_limit"] ? r.Positive(t["time_limit"], field + ".time_limit") : kDefaultTimeLimit;
      if (task.time_limit > kMaxTimeLimit) {
        r.Fail(t["time_limit"], field + ".time_limit",
               "at most " + FormatDouble(kMaxTimeLimit) + " s (the step counter's range)");
      }
      map.tasks.push_back(task);
    }
  }
}

Map ParseMapNode(const YAML::Node& root, const Reader& r, const std::string& default_name) {
  r.CheckKeys(root, "", {"name", "wall_thickness", "walls", "obstacles", "starts", "tasks"});
  Map map;
  map.source = r.source();
  map.name = root["name"] ? r.String(root["name"], "name") : default_name;
  const double thickness = root["wall_thickness"]
                               ? r.Length(root["wall_thickness"], "wall_thickness")
                               : kDefaultWallThickness;

  const YAML::Node walls = root["walls"];
  if (!walls || !walls.IsSequence()) r.Fail(root, "walls", "a list of walls");
  for (size_t i = 0; i < walls.size(); ++i) {
    const YAML::Node w = walls[i];
    const std::string field = "walls[" + std::to_string(i) + "]";
    r.CheckKeys(w, field, {"points", "center", "length", "angle", "thickness"});
    const double t = w["thickness"] ? r.Length(w["thickness"], field + ".thickness") : thickness;
    std::vector<Vec2> pts;
    if (w["points"]) {
      const YAML::Node p = w["points"];
      if (!p.IsSequence() || p.size() < 2)
        r.Fail(p, field + ".points", "at least two [x, y] points");
      for (size_t k = 0; k < p.size(); ++k) {
        const auto v = r.Tuple(p[k], field + ".points[" + std::to_string(k) + "]", 2, "[x, y]");
        pts.push_back({v[0], v[1]});
      }
    } else if (w["center"]) {
      const auto c = r.Tuple(w["center"], field + ".center", 2, "[x, y]");
      const double len = r.Length(w["length"], field + ".length");
      const double ang = w["angle"] ? r.Number(w["angle"], field + ".angle") : 0.0;
      const double hx = 0.5 * len * std::cos(ang), hy = 0.5 * len * std::sin(ang);
      pts = {{c[0] - hx, c[1] - hy}, {c[0] + hx, c[1] + hy}};
    } else {
      r.Fail(w, field, "either points: [[x, y], ...] or center/length/angle");
    }
    for (size_t k = 0; k + 1 < pts.size(); ++k) {
      if (std::hypot(pts[k + 1].x - pts[k].x, pts[k + 1].y - pts[k].y) < 1e-9) {
        r.Fail(w, field + ".points", "distinct consecutive points");
      }
      map.boxes.push_back(SegmentBox(pts[k], pts[k + 1], t));
    }
  }
  if (const YAML::Node obs = root["obstacles"]) {
    if (!obs.IsSequence()) r.Fail(obs, "obstacles", "a list of [x, y, r]");
    for (size_t i = 0; i < obs.size(); ++i) {
      map.circles.push_back(r.CircleOf(obs[i], "obstacles[" + std::to_string(i) + "]"));
    }
  }
  for (const Box& b : map.boxes) AppendBoxSurfaces(b, map.surfaces);

  ParsePoses(root, r, map);
  ComputeBounds(map);
  return map;
}

RosMapInfo ParseRosInfo(const YAML::Node& root, const Reader& r) {
  r.CheckKeys(root, "",
              {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode",
               "unknown", "despeckle", "simplify", "starts", "tasks", "name"});
  RosMapInfo info;
  info.image = r.String(root["image"], "image");
  info.resolution = r.Positive(root["resolution"], "resolution");
  if (info.resolution > 100) r.Fail(root["resolution"], "resolution", "at most 100 m per cell");
  info.origin = r.PoseOf(root["origin"], "origin");
  if (root["negate"]) info.negate = r.Bool(root["negate"], "negate");
  if (root["occupied_thresh"])
    info.occupied_thresh = r.Number(root["occupied_thresh"], "occupied_thresh");
  if (root["free_thresh"]) info.free_thresh = r.Number(root["free_thresh"], "free_thresh");
  if (info.occupied_thresh <= 0.0 || info.occupied_thresh > 1.0) {
    r.Fail(root["occupied_thresh"], "occupied_thresh", "a probability in (0, 1]");
  }
  if (info.free_thresh < 0.0 || info.free_thresh >= info.occupied_thresh) {
    r.Fail(root["free_thresh"], "free_thresh", "a probability in [0, occupied_thresh)");
  }
  if (root["mode"]) {
    info.mode = r.String(root["mode"], "mode");
    if (info.mode != "trinary" && info.mode != "scale" && info.mode != "raw") {
      r.Fail(root["mode"], "mode", "trinary, scale or raw");
    }
  }
  if (root["unknown"]) {
    const std::string u = r.String(root["unknown"], "unknown");
    if (u != "wall" && u != "free") r.Fail(root["unknown"], "unknown", "wall or free");
    info.unknown_is_wall = u == "wall";
  }
  if (root["despeckle"]) {
    const double d = r.Number(root["despeckle"], "despeckle");
    if (d < 0 || d > 1e6 || d != std::floor(d)) {
      r.Fail(root["despeckle"], "despeckle", "a whole number of cells from 0 (off) to 1000000");
    }
    info.despeckle = static_cast<int>(d);
  }
  if (root["simplify"]) {
    info.simplify = r.Number(root["simplify"], "simplify");
    if (info.simplify < 0 || info.simplify > 0.5 * info.resolution) {
      r.Fail(root["simplify"], "simplify",
             "a tolerance from 0 to half a cell (" + FormatDouble(0.5 * info.resolution) + " m)");
    }
  }
  return info;
}

bool HasSuffix(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

void ReadPgm(const std::string& path, const std::string& data, int& width, int& height,
             std::vector<std::uint8_t>& gray) {
  size_t pos = 2;
  auto next_token = [&](const char* what) -> long {
    while (pos < data.size()) {
      if (data[pos] == '#') {
        while (pos < data.size() && data[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(data[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
    size_t start = pos;
    while (pos < data.size() && std::isdigit(static_cast<unsigned char>(data[pos]))) ++pos;
    if (start == pos) {
      throw InputError(path, std::string(what) +
                                 (pos >= data.size() ? " (the file ends early)" : " (a number)"));
    }
    if (pos - start > 9) throw InputError(path, std::string(what) + " of at most 9 digits");
    return std::stol(data.substr(start, pos - start));
  };
  const bool binary = data[1] == '5';
  const char* header = "a PGM header of width, height and maxval";
  const long w = next_token(header), h = next_token(header), maxval = next_token(header);
  if (w <= 0 || h <= 0 || w > 100000 || h > 100000 || maxval <= 0 || maxval > 65535) {
    throw InputError(path, "a PGM with positive width/height and maxval in 1..65535");
  }
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  if (n > kMaxImageCells) {
    throw InputError(path, "an image of at most " + std::to_string(kMaxImageCells) + " cells");
  }
  auto scale = [&](long v) { return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval); };
  if (binary) {
    ++pos;  // exactly one whitespace byte separates the header from the raster
    const size_t bytes = maxval > 255 ? 2 : 1;
    if (data.size() < pos + n * bytes) {
      throw InputError(path, "a PGM raster of width*height samples (file is truncated)");
    }
    gray.resize(n);
    for (size_t i = 0; i < n; ++i) {
      long v = static_cast<unsigned char>(data[pos + i * bytes]);
      if (bytes == 2) v = (v << 8) | static_cast<unsigned char>(data[pos + i * 2 + 1]);
      gray[i] = scale(std::min(v, maxval));
    }
  } else {
    gray.resize(n);
    for (size_t i = 0; i < n; ++i) {
      gray[i] = scale(std::min(next_token("a P2 raster of width*height samples"), maxval));
    }
  }
}

Vec2 CellCorner(const Pose& origin, double res, double i, double j) {
  const double c = std::cos(origin.yaw), s = std::sin(origin.yaw);
  const double x = i * res, y = j * res;
  return {origin.x + c * x - s * y, origin.y + s * x + c * y};
}

}  // namespace

void ReadGrayImage(const std::string& path, int& width, int& height,
                   std::vector<std::uint8_t>& gray) {
  if (HasSuffix(path, ".png")) return ReadGrayPng(path, kMaxImageCells, width, height, gray);
  const std::string data = ReadFile(path);
  if (data.size() >= 2 && data[0] == 'P' && (data[1] == '5' || data[1] == '2')) {
    return ReadPgm(path, data, width, height, gray);
  }
  if (data.size() >= 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(data.data()), 0, 8) == 0) {
    return ReadGrayPng(path, kMaxImageCells, width, height, gray);
  }
  throw InputError(path, "a PGM (P2/P5) or PNG image");
}

OccupancyImage ClassifyOccupancy(const RosMapInfo& info, int width, int height,
                                 const std::vector<std::uint8_t>& gray) {
  OccupancyImage grid;
  grid.width = width;
  grid.height = height;
  grid.cells.resize(gray.size());
  for (size_t i = 0; i < gray.size(); ++i) {
    const double v = gray[i];
    bool solid;
    if (info.mode == "raw") {
      // Raw: the sample is the occupancy in percent; anything above 100 is unknown.
      if (v > 100.0) {
        solid = info.unknown_is_wall;
      } else {
        solid = v / 100.0 > info.occupied_thresh ||
                (v / 100.0 >= info.free_thresh && info.unknown_is_wall);
      }
    } else {
      const double p = info.negate ? v / 255.0 : (255.0 - v) / 255.0;
      if (p > info.occupied_thresh) {
        solid = true;
      } else if (p < info.free_thresh) {
        solid = false;
      } else {
        solid = info.unknown_is_wall;
      }
    }
    grid.cells[i] = solid ? 1 : 0;
  }
  return grid;
}

// Cell (i, j) of an occupancy image, j counted from the bottom row; outside is free.
class Cells {
 public:
  explicit Cells(const OccupancyImage& g) : g_(g) {}
  bool solid(int i, int j) const {
    if (i < 0 || j < 0 || i >= g_.width || j >= g_.height) return false;
    return g_.cells[static_cast<size_t>(g_.height - 1 - j) * g_.width + i] != 0;
  }

 private:
  const OccupancyImage& g_;
};

// Greedy rectangles: horizontal runs, extended upwards while the next row has the same run.
// Runs of a row and the open rectangles are both sorted by their first cell, so one merge walk
// per row pairs them.
void AddOccupiedBoxes(const OccupancyImage& grid, double resolution, const Pose& origin, Map& map) {
  const Cells cells(grid);
  const int w = grid.width, h = grid.height;
  struct Run {
    int i0, i1, j0;  // cells [i0, i1), first row j0
  };
  std::vector<Run> open, next, row;
  auto emit = [&](const Run& r, int j1) {
    const Vec2 a = CellCorner(origin, resolution, r.i0, r.j0);
    const Vec2 b = CellCorner(origin, resolution, r.i1, j1);
    Box box;
    box.center = {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    box.half_length = 0.5 * (r.i1 - r.i0) * resolution;
    box.half_width = 0.5 * (j1 - r.j0) * resolution;
    box.angle = origin.yaw;
    map.boxes.push_back(box);
  };
  for (int j = 0; j <= h; ++j) {
    row.clear();
    for (int i = 0; i < w && j < h;) {
      if (!cells.solid(i, j)) {
        ++i;
        continue;
      }
      int k = i;
      while (k < w && cells.solid(k, j)) ++k;
      row.push_back({i, k, j});
      i = k;
    }
    next.clear();
    size_t o = 0;
    for (const Run& r : row) {
      while (o < open.size() && open[o].i0 < r.i0) emit(open[o++], j);
      if (o < open.size() && open[o].i0 == r.i0 && open[o].i1 == r.i1) {
        next.push_back(open[o++]);
      } else {
        next.push_back(r);
      }
    }
    while (o < open.size()) emit(open[o++], j);
    open.swap(next);
  }
}

// Boundary surfaces, merged along each grid line; free space on the left of a -> b. `flip`
// traces the vertical grid lines (i and j swapped).
void AddBoundary(const OccupancyImage& grid, double resolution, const Pose& origin, bool flip,
                 Map& map) {
  const Cells cells(grid);
  const int lines = flip ? grid.width : grid.height, length = flip ? grid.height : grid.width;
  // solid(u, v): u along the line, v across it; `before` is the cell on the line's lower side.
  const auto solid = [&](int u, int v) { return flip ? cells.solid(v, u) : cells.solid(u, v); };
  const auto add = [&](int u0, int u1, int v) {
    const auto corner = [&](int u) {
      return flip ? CellCorner(origin, resolution, v, u) : CellCorner(origin, resolution, u, v);
    };
    map.surfaces.push_back({corner(u0), corner(u1)});
  };
  for (int v = 0; v <= lines; ++v) {
    for (int u = 0; u < length;) {
      const bool before = solid(u, v - 1), after = solid(u, v);
      if (before == after) {
        ++u;
        continue;
      }
      int k = u;
      while (k < length && solid(k, v - 1) == before && solid(k, v) == after) ++k;
      // Horizontal lines run +x when the solid is below; vertical ones run +y when it is right.
      if (before != flip) {
        add(u, k, v);
      } else {
        add(k, u, v);
      }
      u = k;
    }
  }
}

void Despeckle(OccupancyImage& grid, int min_cells, int* speckle_cells, int* hole_cells) {
  const int w = grid.width, h = grid.height;
  if (min_cells <= 1 || w == 0 || h == 0) return;
  std::vector<std::uint8_t> seen(grid.cells.size(), 0);
  std::vector<std::int64_t> stack, blob;
  // Flood fills each component of `value` cells; removes it when small (and, for holes, when it
  // does not touch the border: free space that reaches the border is outside, not a hole).
  const auto sweep = [&](std::uint8_t value, bool diagonal, int* changed) {
    for (std::int64_t start = 0; start < static_cast<std::int64_t>(grid.cells.size()); ++start) {
      if (seen[start] || grid.cells[start] != value) continue;
      stack.assign(1, start);
      seen[start] = 1;
      blob.clear();
      std::int64_t size = 0;
      bool border = false;
      while (!stack.empty()) {
        const std::int64_t c = stack.back();
        stack.pop_back();
        if (++size < min_cells) blob.push_back(c);
        const int x = static_cast<int>(c % w), y = static_cast<int>(c / w);
        border = border || x == 0 || y == 0 || x == w - 1 || y == h - 1;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || (!diagonal && dx != 0 && dy != 0)) continue;
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const std::int64_t n = static_cast<std::int64_t>(ny) * w + nx;
            if (!seen[n] && grid.cells[n] == value) {
              seen[n] = 1;
              stack.push_back(n);
            }
          }
        }
      }
      if (size < min_cells && (value == 1 || !border)) {
        for (const std::int64_t c : blob) grid.cells[c] = value == 1 ? 0 : 1;
        *changed += static_cast<int>(size);
      }
    }
  };
  sweep(1, true, speckle_cells);
  // Cells just freed are not holes to fill again.
  std::fill(seen.begin(), seen.end(), 0);
  sweep(0, false, hole_cells);
}

namespace {

using StartIndex = std::map<std::pair<long long, long long>, std::vector<int>>;

std::pair<long long, long long> PointKey(Vec2 p) {
  return {std::llround(p.x * 1e6), std::llround(p.y * 1e6)};
}

// The closed loop of surfaces through `first` (following unused surfaces that start where the
// last one ends), as the midpoints of its cell-sized pieces.
void TraceLoop(const std::vector<Surface>& in, const StartIndex& starts, int first,
               double resolution, std::vector<std::uint8_t>& used, std::vector<Vec2>& line) {
  line.clear();
  for (int e = first; e >= 0;) {
    used[e] = 1;
    const Surface& s = in[e];
    const int pieces = std::max(
        1, static_cast<int>(std::lround(std::hypot(s.b.x - s.a.x, s.b.y - s.a.y) / resolution)));
    for (int k = 0; k < pieces; ++k) {
      const double t = (k + 0.5) / pieces;
      line.push_back({s.a.x + t * (s.b.x - s.a.x), s.a.y + t * (s.b.y - s.a.y)});
    }
    int next = -1;
    const auto it = starts.find(PointKey(s.b));
    if (it != starts.end()) {
      for (int c : it->second) {
        if (!used[c]) {
          next = c;
          break;
        }
      }
    }
    e = next;
  }
}

// Joins boundary surfaces end to start into closed loops and simplifies each: the loop's vertices
// become the midpoints of its cell-sized edges (a polyline within sqrt(2)/4 of a cell of the cell
// edges, on which a staircase at 45 degrees is straight), then Douglas-Peucker keeps the ends
// and, recursively, the point farthest from the chord while it is farther than what is left of
// the tolerance. The result lies within `tolerance` meters of the cell edges.
std::vector<Surface> SimplifyBoundary(const std::vector<Surface>& in, double resolution,
                                      double tolerance) {
  const double dp = tolerance - std::sqrt(2.0) / 4 * resolution;
  if (dp < 0) return in;
  StartIndex starts;
  for (size_t n = 0; n < in.size(); ++n) starts[PointKey(in[n].a)].push_back(static_cast<int>(n));
  std::vector<std::uint8_t> used(in.size(), 0);
  std::vector<Surface> out;
  std::vector<Vec2> line;
  std::vector<std::pair<size_t, size_t>> todo;
  std::vector<std::uint8_t> keep;
  const auto simplify = [&]() {
    keep.assign(line.size(), 0);
    keep.front() = keep.back() = 1;
    todo.assign(1, {0, line.size() - 1});
    while (!todo.empty()) {
      const auto [i, j] = todo.back();
      todo.pop_back();
      const Vec2 a = line[i], b = line[j];
      const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
      double far = -1;
      size_t at = i;
      for (size_t k = i + 1; k < j; ++k) {
        const double d = len > 0 ? std::abs((line[k].x - a.x) * dy - (line[k].y - a.y) * dx) / len
                                 : std::hypot(line[k].x - a.x, line[k].y - a.y);
        if (d > far) far = d, at = k;
      }
      if (far > dp) {
        keep[at] = 1;
        todo.push_back({i, at});
        todo.push_back({at, j});
      }
    }
    size_t last = 0;
    for (size_t k = 1; k < line.size(); ++k) {
      if (keep[k]) {
        out.push_back({line[last], line[k]});
        last = k;
      }
    }
  };
  for (size_t n = 0; n < in.size(); ++n) {
    if (used[n]) continue;
    TraceLoop(in, starts, static_cast<int>(n), resolution, used, line);
    // Closed: simplified as two halves, so that the far side survives.
    line.push_back(line.front());
    if (line.size() < 4) {
      for (size_t k = 0; k + 1 < line.size(); ++k) out.push_back({line[k], line[k + 1]});
      continue;
    }
    const std::vector<Vec2> loop = line;
    const size_t half = loop.size() / 2;
    line.assign(loop.begin(), loop.begin() + static_cast<std::ptrdiff_t>(half) + 1);
    simplify();
    line.assign(loop.begin() + static_cast<std::ptrdiff_t>(half), loop.end());
    simplify();
  }
  return out;
}

}  // namespace

Map MapFromOccupancy(OccupancyImage grid, double resolution, const Pose& origin,
                     const ImportOptions& options) {
  Map map;
  map.import.width = grid.width;
  map.import.height = grid.height;
  map.import.resolution = resolution;
  map.import.despeckle = options.despeckle;
  map.import.simplify = options.simplify;
  Despeckle(grid, options.despeckle, &map.import.speckle_cells, &map.import.hole_cells);
  AddOccupiedBoxes(grid, resolution, origin, map);
  AddBoundary(grid, resolution, origin, false, map);
  AddBoundary(grid, resolution, origin, true, map);
  map.import.traced_surfaces = static_cast<int>(map.surfaces.size());
  if (options.simplify > 0.0) {
    map.surfaces = SimplifyBoundary(map.surfaces, resolution, options.simplify);
  }
  return map;
}

std::string ImportLine(const Map& map) {
  const ImportInfo& i = map.import;
  if (i.width == 0) return "";
  char line[512];
  std::snprintf(line, sizeof line,
                "imported %s: %d x %d cells at %g m; despeckle %d removed %d speckle and filled "
                "%d hole cells; %zu boxes, %zu surfaces%s; %.3f s",
                map.source.c_str(), i.width, i.height, i.resolution, i.despeckle, i.speckle_cells,
                i.hole_cells, map.boxes.size(), map.surfaces.size(),
                i.simplify > 0 ? (" (" + std::to_string(i.traced_surfaces) + " before simplify " +
                                  FormatDouble(i.simplify) + " m)")
                                     .c_str()
                               : "",
                i.seconds);
  return line;
}

namespace {

Map RosMapFromNode(const YAML::Node& root, const Reader& r, const RosMapInfo& info, int width,
                   int height, const std::vector<std::uint8_t>& gray, const std::string& path) {
  const double extent = std::max(std::abs(info.origin.x), std::abs(info.origin.y)) +
                        std::max(width, height) * info.resolution;
  if (extent > kMaxCoordinate) {
    r.Fail(root["resolution"], "resolution",
           "a map within +-" + FormatDouble(kMaxCoordinate) + " m of the origin, but it reaches " +
               FormatDouble(extent) + " m");
  }
  const auto t0 = std::chrono::steady_clock::now();
  Map map = MapFromOccupancy(ClassifyOccupancy(info, width, height, gray), info.resolution,
                             info.origin, {info.despeckle, info.simplify});
  map.import.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  map.source = path;
  map.name =
      root["name"] ? r.String(root["name"], "name") : std::filesystem::path(path).stem().string();
  // Starts and tasks may be added to a ROS map YAML as a wallfollow extension.
  ParsePoses(root, r, map);
  ComputeBounds(map);
  return map;
}

}  // namespace

Map ParseMap(const std::string& yaml_text, const std::string& source) {
  return GuardYaml(source, "a well-formed map", [&] {
    const Reader r(source);
    const YAML::Node root = LoadYaml(yaml_text, source);
    if (!root.IsMap())
      throw InputError(source, 1, "a YAML mapping with walls (or a ROS map with image)");
    return ParseMapNode(root, r, std::filesystem::path(source).stem().string());
  });
}

namespace {

Map LoadMapFile(const std::string& path) {
  const std::string text = ReadFile(path);
  // An image given where its map_server YAML belongs.
  const bool pgm = text.size() > 3 && text[0] == 'P' && (text[1] == '2' || text[1] == '5') &&
                   std::isspace(static_cast<unsigned char>(text[2]));
  const bool png = text.rfind("\x89PNG", 0) == 0;
  if (pgm || png) {
    throw InputError(path, std::string("a map YAML file, but this is a ") + (pgm ? "PGM" : "PNG") +
                               " image; give the map_server YAML that names it (image:, "
                               "resolution:, origin:)");
  }
  const Reader r(path);
  const YAML::Node root = LoadYaml(text, path);
  if (!root.IsMap())
    throw InputError(path, 1, "a YAML mapping with walls (or a ROS map with image)");
  if (!root["image"]) return ParseMapNode(root, r, std::filesystem::path(path).stem().string());

  const RosMapInfo info = ParseRosInfo(root, r);
  std::filesystem::path image = info.image;
  if (image.is_relative()) image = std::filesystem::path(path).parent_path() / image;
  int width = 0, height = 0;
  std::vector<std::uint8_t> gray;
  ReadGrayImage(image.string(), width, height, gray);
  return RosMapFromNode(root, r, info, width, height, gray, path);
}

}  // namespace

Map LoadMap(const std::string& path) {
  return GuardYaml(path, "a well-formed map", [&] { return LoadMapFile(path); });
}

Map ParseRosMap(const std::string& yaml_text, const std::string& source, int width, int height,
                const std::vector<std::uint8_t>& gray) {
  return GuardYaml(source, "a well-formed map", [&] {
    const Reader r(source);
    const YAML::Node root = LoadYaml(yaml_text, source);
    if (!root.IsMap() || !root["image"]) throw InputError(source, 1, "a ROS map YAML with image");
    return RosMapFromNode(root, r, ParseRosInfo(root, r), width, height, gray, source);
  });
}

}  // namespace wallfollow
