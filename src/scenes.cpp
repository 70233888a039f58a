#include <algorithm>
#include <cmath>
#include <numbers>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/rng.hpp>
#include <wallfollow/scenes.hpp>

namespace wallfollow {
namespace {

constexpr double kPi = std::numbers::pi;

// A 20 m x 20 m perfect maze of 2 m cells whose walls are drawn as 0.5 m pieces, as a map drawn
// segment by segment would be: 1,936 surfaces as drawn, about 100 once the index merges them.
std::string MazeYaml() {
  constexpr int kCells = 10;
  constexpr double kCell = 2.0, kPiece = 0.5;
  Rng rng(2024);
  // Walls: right[x][y] between (x, y) and (x + 1, y); up[x][y] between (x, y) and (x, y + 1).
  std::vector<int> right(kCells * kCells, 1), up(kCells * kCells, 1), seen(kCells * kCells, 0);
  std::vector<int> stack = {0};
  seen[0] = 1;
  while (!stack.empty()) {
    const int c = stack.back(), x = c % kCells, y = c / kCells;
    int options[4], n = 0;
    if (x + 1 < kCells && !seen[c + 1]) options[n++] = 0;
    if (x > 0 && !seen[c - 1]) options[n++] = 1;
    if (y + 1 < kCells && !seen[c + kCells]) options[n++] = 2;
    if (y > 0 && !seen[c - kCells]) options[n++] = 3;
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const int d = options[rng.Below(static_cast<std::uint32_t>(n))];
    const int next = d == 0 ? c + 1 : d == 1 ? c - 1 : d == 2 ? c + kCells : c - kCells;
    if (d == 0) right[c] = 0;
    if (d == 1) right[c - 1] = 0;
    if (d == 2) up[c] = 0;
    if (d == 3) up[c - kCells] = 0;
    seen[next] = 1;
    stack.push_back(next);
  }
  std::string yaml = "name: maze1000\nwalls:\n";
  auto wall = [&](double x0, double y0, double x1, double y1) {
    const int pieces = static_cast<int>(std::lround(std::hypot(x1 - x0, y1 - y0) / kPiece));
    for (int k = 0; k < pieces; ++k) {
      const double a = static_cast<double>(k) / pieces, b = static_cast<double>(k + 1) / pieces;
      yaml += "  - points: [[" + FormatDouble(x0 + a * (x1 - x0)) + ", " +
              FormatDouble(y0 + a * (y1 - y0)) + "], [" + FormatDouble(x0 + b * (x1 - x0)) + ", " +
              FormatDouble(y0 + b * (y1 - y0)) + "]]\n";
    }
  };
  const double size = kCells * kCell;
  wall(0, 0, size, 0);
  wall(size, 0, size, size);
  wall(size, size, 0, size);
  wall(0, size, 0, 0);
  for (int y = 0; y < kCells; ++y) {
    for (int x = 0; x < kCells; ++x) {
      if (x + 1 < kCells && right[y * kCells + x]) {
        wall((x + 1) * kCell, y * kCell, (x + 1) * kCell, (y + 1) * kCell);
      }
      if (y + 1 < kCells && up[y * kCells + x]) {
        wall(x * kCell, (y + 1) * kCell, (x + 1) * kCell, (y + 1) * kCell);
      }
    }
  }
  return yaml;
}

// A 20 m x 20 m room with 260 free-standing 0.8 m walls at random positions and angles, none
// touching another: 1,040 wall surfaces that no merging can reduce.
std::string ScatterYaml() {
  Rng rng(77);
  std::string yaml =
      "name: scatter1000\nwalls:\n  - points: [[0, 0], [20, 0], [20, 20], [0, 20], [0, 0]]\n";
  std::vector<Vec2> centers;
  while (centers.size() < 260) {
    const Vec2 c{rng.Uniform(1.0, 19.0), rng.Uniform(1.0, 19.0)};
    const bool clear = std::none_of(centers.begin(), centers.end(), [&](const Vec2& o) {
      return std::hypot(o.x - c.x, o.y - c.y) < 0.9;
    });
    if (!clear) continue;
    centers.push_back(c);
    yaml += "  - {center: [" + FormatDouble(c.x) + ", " + FormatDouble(c.y) +
            "], length: 0.8, angle: " + FormatDouble(rng.Uniform(0.0, kPi)) + "}\n";
  }
  return yaml;
}

// A 400 x 400 map_server floor plan (0.05 m cells: 20 m x 20 m) with rooms, doorways and pillars,
// loaded through the ROS importer.
Map RosGrid() {
  constexpr int kSize = 400;
  std::vector<std::uint8_t> gray;
  for (int row = 0; row < kSize; ++row) {
    for (int x = 0; x < kSize; ++x) {
      const int y = kSize - 1 - row;
      const bool border = x < 3 || y < 3 || x >= kSize - 3 || y >= kSize - 3;
      const bool wall = (x % 100 < 3 && (y % 100 < 35 || y % 100 > 65)) ||
                        (y % 100 < 3 && (x % 100 < 35 || x % 100 > 65));
      const bool pillar = x % 50 >= 23 && x % 50 < 27 && y % 50 >= 23 && y % 50 < 27;
      const bool unknown = x > 300 && y > 300 && (x + y) % 97 == 0;
      gray.push_back(border || wall || pillar ? 0 : unknown ? 205 : 254);
    }
  }
  return ParseRosMap(
      "name: rosgrid\nimage: rosgrid.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
      "rosgrid.yaml", kSize, kSize, gray);
}

}  // namespace

std::vector<std::string> BenchSceneNames() {
  return {"largemaze", "maze1000", "scatter1000", "rosgrid"};
}

Map GenerateBenchScene(const std::string& name) {
  if (name == "maze1000") return ParseMap(MazeYaml(), "maze1000");
  if (name == "scatter1000") return ParseMap(ScatterYaml(), "scatter1000");
  if (name == "rosgrid") return RosGrid();
  throw InputError("--scene", "maze1000, scatter1000 or rosgrid, got '" + name + "'");
}

}  // namespace wallfollow
