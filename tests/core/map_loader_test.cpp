#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <wallfollow/error.hpp>
#include <wallfollow/image.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/rng.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

constexpr const char* kSquare = R"(
name: square
wall_thickness: 0.1
walls:
  - points: [[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]
  - {center: [2, 2], length: 1, angle: 0, thickness: 0.2}
obstacles:
  - [1, 3, 0.25]
starts:
  - [1, 1, 0]
tasks:
  - {name: t, start: [1, 1, 0], goal: [3, 3, 0.5], time_limit: 30}
)";

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseMap(yaml, "m.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MapLoader, ParsesWallsObstaclesStartsAndTasks) {
  const Map m = ParseMap(kSquare, "m.yaml");
  EXPECT_EQ(m.name, "square");
  ASSERT_EQ(m.boxes.size(), 5u);
  EXPECT_EQ(m.surfaces.size(), 20u);
  ASSERT_EQ(m.circles.size(), 1u);
  EXPECT_DOUBLE_EQ(m.circles[0].radius, 0.25);
  // Square caps: the bottom wall spans x in [-0.05, 4.05], y in [-0.05, 0.05].
  EXPECT_NEAR(m.boxes[0].half_length, 2.05, 1e-12);
  EXPECT_NEAR(m.boxes[0].half_width, 0.05, 1e-12);
  EXPECT_NEAR(m.boxes[4].half_width, 0.1, 1e-12);
  EXPECT_NEAR(m.lower.x, -0.05, 1e-12);
  EXPECT_NEAR(m.upper.y, 4.05, 1e-12);
  ASSERT_EQ(m.tasks.size(), 1u);
  EXPECT_EQ(m.tasks[0].name, "t");
  EXPECT_DOUBLE_EQ(m.tasks[0].goal.radius, 0.5);
  EXPECT_DOUBLE_EQ(m.tasks[0].time_limit, 30);
  // The wall's inner face is at y = 0.05, so (1, 1) is 0.95 m from it.
  EXPECT_NEAR(ClearanceBruteForce(m, {1, 1}), 0.95, 1e-12);
  EXPECT_LT(ClearanceBruteForce(m, {2, 2}), 0.0);
}

TEST(MapLoader, SurfacesFaceFreeSpace) {
  const Map m = ParseMap(kSquare, "m.yaml");
  // Free space lies on the left of every surface of the outer wall's bottom box.
  for (int k = 0; k < 4; ++k) {
    const Surface& s = m.surfaces[k];
    const Vec2 mid{0.5 * (s.a.x + s.b.x), 0.5 * (s.a.y + s.b.y)};
    const Vec2 left{mid.x - (s.b.y - s.a.y) * 0.01, mid.y + (s.b.x - s.a.x) * 0.01};
    EXPECT_GT(ClearanceBruteForce(m, left), 0.0) << k;
  }
}

TEST(MapLoader, MalformedYamlNamesTheLine) {
  const std::string e = ErrorOf("walls:\n  - points: [[0, 0], [1, 1]\n");
  EXPECT_NE(e.find("m.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST(MapLoader, ADuplicateKeyInATaskIsRefusedWithItsLine) {
  const std::string e = ErrorOf(
      "walls:\n  - points: [[0, 0], [4, 0]]\ntasks:\n  - name: a\n    start: [1, 1, 0]\n"
      "    goal: [3, 1, 0.5]\n    start: [2, 1, 0]\n");
  EXPECT_EQ(e, "m.yaml:7: each key once in a mapping, but 'start' is given again");
}

TEST(MapLoader, MissingWallsIsAnError) {
  const std::string e = ErrorOf("name: x\n");
  EXPECT_NE(e.find("walls"), std::string::npos) << e;
}

TEST(MapLoader, NonNumericCoordinateNamesFieldAndLine) {
  const std::string e = ErrorOf("walls:\n  - points: [[0, 0], [abc, 1]]\n");
  EXPECT_EQ(e, "m.yaml:2: walls[0].points[1][0]: expected a finite number, got 'abc'");
}

TEST(MapLoader, ASecondYamlDocumentOrAHexNumberIsRefused) {
  // YAML::Load would read the first document and drop the rest silently.
  EXPECT_EQ(ErrorOf("walls:\n  - points: [[0, 0], [4, 0]]\n---\nwalls: []\n"),
            "m.yaml:3: one YAML document, but the file holds another after it ('---')");
  EXPECT_EQ(ErrorOf("walls:\n  - points: [[0, 0], [0x10, 0]]\n"),
            "m.yaml:2: walls[0].points[1][0]: expected a finite number, got '0x10'");
}

TEST(MapLoader, RejectsNanAndNegativeThickness) {
  EXPECT_NE(ErrorOf("walls:\n  - points: [[0, .nan], [1, 1]]\n").find("finite"), std::string::npos);
  EXPECT_NE(ErrorOf("wall_thickness: -1\nwalls: []\n").find("positive"), std::string::npos);
  EXPECT_NE(ErrorOf("walls: []\nobstacles: [[0, 0, -1]]\n").find("positive radius"),
            std::string::npos);
}

TEST(MapLoader, AWallGivenBothAsPointsAndAsCentreIsRefused) {
  EXPECT_NE(ErrorOf("walls:\n  - {points: [[0, 0], [1, 0]], center: [0, 2], length: 4, angle: 0}\n")
                .find("m.yaml:2: walls[0]: expected either points: [[x, y], ...] or "
                      "center/length/angle, not both"),
            std::string::npos);
  EXPECT_NE(ErrorOf("walls:\n  - {points: [[0, 0], [1, 0]], angle: 0.5}\n").find("not both"),
            std::string::npos);
}

TEST(MapLoader, AWallsAngleIsBoundedAsAYawIs) {
  // angle: 1e300 was taken (its cosine no orientation anyone typed), a start's yaw refused.
  EXPECT_EQ(ErrorOf("walls:\n  - {center: [0, 0], length: 1,\n     angle: 1e300}\n"),
            "m.yaml:3: walls[0].angle: expected a value within +-10000 (radians)");
}

TEST(MapLoader, UnknownKeyIsAnError) {
  const std::string e = ErrorOf("walls: []\nwal: 3\n");
  EXPECT_NE(e.find("m.yaml:2: wal: expected one of the keys"), std::string::npos) << e;
}

TEST(MapLoader, StartInsideWallIsAnError) {
  const std::string e =
      ErrorOf("walls:\n  - points: [[0, 0], [4, 0]]\nstarts:\n  - [1, 0.01, 0]\n");
  EXPECT_NE(e.find("m.yaml:4: starts[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("inside a wall"), std::string::npos) << e;
}

TEST(MapLoader, LoadsEveryShippedMap) {
  for (const char* name :
       {"largemaze", "straight", "inside_corner", "outside_corner", "i_turn", "u_turn"}) {
    const Map m = LoadMap(testing::SourcePath(std::string("maps/") + name + ".yaml"));
    EXPECT_FALSE(m.boxes.empty()) << name;
    EXPECT_FALSE(m.tasks.empty()) << name;
  }
}

TEST(MapLoader, LargeMazeMatchesTheCourseWorld) {
  const Map m = LoadMap(testing::SourcePath("maps/largemaze.yaml"));
  EXPECT_EQ(m.boxes.size(), 8u);  // four sides and four interior walls
  EXPECT_NEAR(m.upper.x, 4.0385, 1e-9);
  EXPECT_NEAR(m.lower.y, -4.0385, 1e-9);
  // The 4 m wall at (0, -2): its top face is 0.0385 m above its centreline.
  EXPECT_NEAR(ClearanceBruteForce(m, {0, -1.5}), 0.5 - 0.0385, 1e-9);
}

// A 10 x 6 image: a solid 2-cell border of black, one unknown (grey) cell, white inside.
void WriteTestPgm(const std::string& path, bool binary) {
  std::ofstream out(path, std::ios::binary);
  const int w = 10, h = 6;
  out << (binary ? "P5\n" : "P2\n") << "# test\n" << w << " " << h << "\n255\n";
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int v = (x < 2 || y < 2 || x >= w - 2 || y >= h - 2) ? 0 : 254;
      if (x == 5 && y == 3) v = 205;
      if (binary) {
        out.put(static_cast<char>(v));
      } else {
        out << v << (x + 1 < w ? " " : "\n");
      }
    }
  }
}

TEST(RosMap, ImportsPgmByTheMapServerRule) {
  testing::TempDir dir;
  for (bool binary : {true, false}) {
    WriteTestPgm(dir / "room.pgm", binary);
    std::ofstream(dir / "room.yaml")
        << "image: room.pgm\nresolution: 0.5\norigin: [-1.0, -2.0, 0.0]\n"
           "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    const Map m = LoadMap(dir / "room.yaml");
    // Free cells x 2..7, y 2..3 (image rows); the grey cell at (5, 3) is unknown, hence a wall.
    // World: x = -1 + 0.5 i, y = -2 + 0.5 j with j from the bottom, so the free cell (2, row 3)
    // spans x in [0, 0.5], y in [-0.5, 0].
    EXPECT_GT(ClearanceBruteForce(m, {0.25, -0.25}), 0.0);
    EXPECT_LT(ClearanceBruteForce(m, {-0.75, -1.75}), 0.0);  // border cell
    EXPECT_LT(ClearanceBruteForce(m, {1.75, -0.75}), 0.0);   // the unknown cell (5, row 3)
    EXPECT_NEAR(ClearanceBruteForce(m, {1.0, -0.25}), 0.25, 1e-9);
  }
  std::ofstream(dir / "room.yaml")
      << "image: room.pgm\nresolution: 0.5\norigin: [-1.0, -2.0, 0.0]\n"
         "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nunknown: free\n";
  EXPECT_GT(ClearanceBruteForce(LoadMap(dir / "room.yaml"), {1.75, -0.75}), 0.0);
  // Raw occupancy (0 free, 100 occupied, above unknown) is negated first, as map_server does:
  // negate: 1 was ignored in raw mode, so an inverted raw image read as the plain one.
  RosMapInfo raw;
  raw.mode = "raw";
  const std::vector<std::uint8_t> levels = {0, 100, 255, 155};
  EXPECT_EQ(ClassifyOccupancy(raw, 4, 1, levels).cells, (std::vector<std::uint8_t>{0, 1, 1, 1}));
  raw.negate = true;
  raw.unknown_is_wall = false;
  EXPECT_EQ(ClassifyOccupancy(raw, 4, 1, levels).cells, (std::vector<std::uint8_t>{0, 0, 0, 1}));
}

TEST(RosMap, Imports400x400PngToACompactSetOfSegments) {
  testing::TempDir dir;
  const int n = 400;
  std::vector<std::uint8_t> gray(n * n, 254);
  // A border, a grid of rooms with doorways, and some pillars: a SLAM-like floor plan.
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const bool border = x < 3 || y < 3 || x >= n - 3 || y >= n - 3;
      const bool wall = (x % 80 < 2 && (y % 80 < 30 || y % 80 > 50)) ||
                        (y % 80 < 2 && (x % 80 < 30 || x % 80 > 50));
      const bool pillar = (x % 40 >= 18 && x % 40 < 22 && y % 40 >= 18 && y % 40 < 22);
      if (border || wall || pillar) gray[y * n + x] = 0;
    }
  }
  WriteGrayPng(dir / "floor.png", n, n, gray);
  std::ofstream(dir / "floor.yaml") << "image: floor.png\nresolution: 0.05\norigin: [0, 0, 0]\n"
                                       "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const Map m = LoadMap(dir / "floor.yaml");
  EXPECT_LT(m.surfaces.size(), 2500u);
  EXPECT_LT(m.boxes.size(), 2500u);
  EXPECT_GT(m.surfaces.size(), 100u);
  EXPECT_NEAR(m.upper.x, 20.0, 1e-9);
  // The centre of a room is free; a pillar's centre is solid.
  EXPECT_GT(ClearanceBruteForce(m, {2.0, 2.0}), 0.0);
  EXPECT_LT(ClearanceBruteForce(m, {1.0, 1.0}), 0.0);
}

TEST(RosMap, RejectsAnImageThatIsNeitherPgmNorPng) {
  testing::TempDir dir;
  std::ofstream(dir / "bad.jpg") << "not an image";
  std::ofstream(dir / "bad.yaml") << "image: bad.jpg\nresolution: 0.05\norigin: [0, 0, 0]\n";
  try {
    LoadMap(dir / "bad.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a PGM (P2/P5), PPM (P3/P6) or PNG image"),
              std::string::npos)
        << e.what();
  }
}

TEST(RosMap, AnImageThatCannotBeReadNamesTheYamlsImageLine) {
  testing::TempDir dir;
  std::ofstream(dir / "m.yaml") << "resolution: 0.05\norigin: [0, 0, 0]\nimage: gone.pgm\n";
  const std::string e = testing::ErrorOf([&] { LoadMap(dir / "m.yaml"); });
  EXPECT_EQ(e.rfind(dir / "m.yaml" + ":3: image: ", 0), 0u) << e;
  EXPECT_NE(e.find("gone.pgm: a readable file"), std::string::npos) << e;
  // A corrupt image, too.
  std::ofstream(dir / "gone.pgm", std::ios::binary) << "P5\n10 10\n255\n";
  const std::string t = testing::ErrorOf([&] { LoadMap(dir / "m.yaml"); });
  EXPECT_EQ(t.rfind(dir / "m.yaml" + ":3: image: ", 0), 0u) << t;
}

TEST(MapLoader, AQuoteTheFileEndsInsideIsRefusedWithItsLine) {
  EXPECT_EQ(ErrorOf("walls:\n  - points: [[0, 0], [4, 0]]\nname: \"room\n"),
            "m.yaml:3: a closing \" for the quoted value that starts here (the file ends "
            "inside it)");
}

TEST(RosMap, RejectsTruncatedAndHugeImages) {
  testing::TempDir dir;
  std::ofstream(dir / "m.yaml") << "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  std::ofstream(dir / "m.pgm", std::ios::binary) << "P5\n10 10\n255\n" << std::string(50, '\0');
  try {
    LoadMap(dir / "m.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "m.pgm", std::ios::binary) << "P5\n90000 90000\n255\n";
  try {
    LoadMap(dir / "m.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most"), std::string::npos) << e.what();
  }
}

TEST(RosMap, StartsAndTasksAreCheckedAgainstTheGrid) {
  testing::TempDir dir;
  WriteTestPgm(dir / "room.pgm", true);
  std::ofstream(dir / "room.yaml")
      << "image: room.pgm\nresolution: 0.5\norigin: [-1.0, -2.0, 0.0]\n"
         "starts:\n  - [0.25, -0.25, 0]\n"
         "tasks:\n  - {name: t, start: [-0.75, -1.75, 0], goal: [1, -0.25, 0.2]}\n";
  try {
    LoadMap(dir / "room.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("room.yaml:7: tasks[0].start"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("inside a wall"), std::string::npos) << e.what();
  }
}

TEST(RosMap, PosesOutsideTheImageAreRefusedWithTheirLine) {
  // Beyond the image the map has no walls: the bounds grew to hold such a pose, so it was accepted
  // and the robot started (or was sent) into nowhere.
  testing::TempDir dir;
  WriteTestPgm(dir / "room.pgm", true);
  const std::string head = "image: room.pgm\nresolution: 0.5\norigin: [-1.0, -2.0, 0.0]\n";
  const auto error = [&](const std::string& tail) {
    std::ofstream(dir / "room.yaml") << head << tail;
    return testing::ErrorOf([&] { LoadMap(dir / "room.yaml"); });
  };
  EXPECT_NE(error("starts:\n  - [-50, -50, 0]\n")
                .find("room.yaml:5: starts[0]: expected a pose "
                      "inside the map's image"),
            std::string::npos);
  EXPECT_NE(error("tasks:\n  - {name: t, start: [100, 100, 0], goal: [1, -0.25, 0.2]}\n")
                .find("room.yaml:5: tasks[0].start: expected a pose inside the map's image"),
            std::string::npos);
  EXPECT_NE(error("tasks:\n  - {name: t, start: [0.25, -0.25, 0], goal: [100, 100, 0.2]}\n")
                .find("task t: a goal inside the map's image"),
            std::string::npos);
  // Where the goal is and where the map lies: a typed coordinate is found at once.
  EXPECT_NE(error("tasks:\n  - {name: t, start: [0.25, -0.25, 0], goal: [100, 100, 0.2]}\n")
                .find("), but (100, 100) is outside it"),
            std::string::npos);
  EXPECT_EQ(error("starts:\n  - [0.25, -0.25, 0]\n"), "");
}

TEST(RosMap, ASampleAboveMaxvalIsRefused) {
  testing::TempDir dir;
  std::ofstream(dir / "m.yaml") << "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  std::ofstream(dir / "m.pgm") << "P2\n2 2\n255\n0 300 0 0\n";
  EXPECT_NE(testing::ErrorOf([&] {
              LoadMap(dir / "m.yaml");
            }).find("sample of at most maxval 255 (pixel 1, 0)"),
            std::string::npos);
  std::ofstream(dir / "m.pgm", std::ios::binary) << "P5\n2 1\n100\n" << '\x00' << '\xc8';
  EXPECT_NE(testing::ErrorOf([&] { LoadMap(dir / "m.yaml"); }).find("at most maxval 100"),
            std::string::npos);
}

TEST(RosMap, RejectsAMissingOrVanishingResolution) {
  testing::TempDir dir;
  std::ofstream(dir / "m.yaml") << "image: x.pgm\norigin: [0, 0, 0]\n";
  EXPECT_THROW(LoadMap(dir / "m.yaml"), InputError);
  std::ofstream(dir / "m.yaml") << "image: x.pgm\nresolution: 1e-300\norigin: [0, 0, 0]\n";
  EXPECT_THROW(LoadMap(dir / "m.yaml"), InputError);
}

TEST(MapLoader, RefusesWhatTheSimulatorCannotRepresent) {
  const auto error = [](const std::string& yaml) {
    try {
      ParseMap(yaml, "m.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("walls:\n  - points: [[-1e300, 0], [1e300, 0]]\n").find("within +-10000"),
            std::string::npos);
  EXPECT_NE(error("walls:\n  - {center: [0, 0], length: 1e9}\n").find("length"), std::string::npos);
  EXPECT_NE(error("walls:\n  - points: [[0, 0], [4, 0]]\ntasks:\n  - {start: [1, 1, 0], goal: "
                  "[3, 1, 0.3], time_limit: 1e12}\n")
                .find("time_limit: expected at most 1e+06 s"),
            std::string::npos);
}

TEST(MapLoader, RefusesDevicesAndFolders) {
  EXPECT_THROW(LoadMap("/dev/zero"), InputError);
  EXPECT_THROW(LoadMap(testing::SourcePath("maps")), InputError);
}

// An occupancy grid drawn from rows of '#' (solid) and '.' (free), top row first.
OccupancyImage Grid(const std::vector<std::string>& rows) {
  OccupancyImage g;
  g.height = static_cast<int>(rows.size());
  g.width = static_cast<int>(rows.front().size());
  for (const std::string& r : rows) {
    for (char c : r) g.cells.push_back(c == '#' ? 1 : 0);
  }
  return g;
}

std::vector<std::string> Rows(const OccupancyImage& g) {
  std::vector<std::string> rows(g.height, std::string(g.width, '.'));
  for (int j = 0; j < g.height; ++j) {
    for (int i = 0; i < g.width; ++i) rows[j][i] = g.cells[j * g.width + i] ? '#' : '.';
  }
  return rows;
}

TEST(RosMap, DespeckleRemovesSpeckleAndHolesButKeepsObjects) {
  // A single cell; a pair touching a triple diagonally (one 5-cell blob); a 4-cell square
  // (speckle at despeckle 5); a wall with a 2-cell hole inside.
  OccupancyImage g = Grid({"............", ".#......##..", "........###.", "..##........",
                           "..##...#####", ".......#..##", ".......#####"});
  int speckle = 0, holes = 0;
  Despeckle(g, 5, &speckle, &holes);
  const std::vector<std::string> want = {"............", "........##..", "........###.",
                                         "............", ".......#####", ".......#####",
                                         ".......#####"};
  EXPECT_EQ(Rows(g), want);
  EXPECT_EQ(speckle, 5);  // the single cell and the square
  EXPECT_EQ(holes, 2);
  // Free space reaching the border is never a hole, however small.
  OccupancyImage edge = Grid({"#.#", "###", "###"});
  Despeckle(edge, 5, &speckle, &holes);
  EXPECT_EQ(Rows(edge), (std::vector<std::string>{"#.#", "###", "###"}));
  // Off (0 or 1) changes nothing.
  OccupancyImage off = Grid({"...", ".#.", "..."});
  Despeckle(off, 0, &speckle, &holes);
  EXPECT_EQ(Rows(off)[1], ".#.");
}

// The first despeckle, a flood fill from every cell: the reference the run labelling must equal.
void FloodFillDespeckle(OccupancyImage& grid, int min_cells, int* speckle_cells, int* hole_cells) {
  const int w = grid.width, h = grid.height;
  std::vector<std::uint8_t> seen(grid.cells.size(), 0);
  const auto sweep = [&](std::uint8_t value, bool diagonal, int* changed) {
    for (size_t start = 0; start < grid.cells.size(); ++start) {
      if (seen[start] || grid.cells[start] != value) continue;
      std::vector<size_t> stack{start}, blob;
      seen[start] = 1;
      bool border = false;
      while (!stack.empty()) {
        const size_t c = stack.back();
        stack.pop_back();
        blob.push_back(c);
        const int x = static_cast<int>(c % w), y = static_cast<int>(c / w);
        border = border || x == 0 || y == 0 || x == w - 1 || y == h - 1;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if ((dx == 0 && dy == 0) || (!diagonal && dx != 0 && dy != 0)) continue;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const size_t n = static_cast<size_t>(ny) * w + nx;
            if (!seen[n] && grid.cells[n] == value) {
              seen[n] = 1;
              stack.push_back(n);
            }
          }
        }
      }
      if (static_cast<int>(blob.size()) < min_cells && (value == 1 || !border)) {
        for (const size_t c : blob) grid.cells[c] = value == 1 ? 0 : 1;
        *changed += static_cast<int>(blob.size());
      }
    }
  };
  sweep(1, true, speckle_cells);
  std::fill(seen.begin(), seen.end(), 0);
  sweep(0, false, hole_cells);
}

TEST(RosMap, DespeckleEqualsAFloodFillOnRandomSpeckle) {
  Rng rng(24);
  for (int trial = 0; trial < 300; ++trial) {
    OccupancyImage g;
    g.width = 1 + static_cast<int>(rng.Below(40));
    g.height = 1 + static_cast<int>(rng.Below(30));
    // Walls of a few long runs, then speckle and holes of every density.
    const double density = rng.Uniform(0.02, 0.9);
    for (int c = 0; c < g.width * g.height; ++c) g.cells.push_back(rng.Uniform() < density);
    for (int wall = 0; wall < 3; ++wall) {
      const int y = static_cast<int>(rng.Below(g.height));
      const int x0 = static_cast<int>(rng.Below(g.width));
      for (int x = x0; x < g.width && x < x0 + 20; ++x) g.cells[y * g.width + x] = 1;
    }
    const int min_cells = 2 + static_cast<int>(rng.Below(12));
    OccupancyImage want = g;
    int speckle = 0, holes = 0, want_speckle = 0, want_holes = 0;
    Despeckle(g, min_cells, &speckle, &holes);
    FloodFillDespeckle(want, min_cells, &want_speckle, &want_holes);
    ASSERT_EQ(Rows(g), Rows(want)) << "trial " << trial << ", despeckle " << min_cells;
    ASSERT_EQ(speckle, want_speckle) << "trial " << trial;
    ASSERT_EQ(holes, want_holes) << "trial " << trial;
  }
}

double DistanceToSurface(const Surface& s, Vec2 p) {
  const double ex = s.b.x - s.a.x, ey = s.b.y - s.a.y, len2 = ex * ex + ey * ey;
  const double u =
      len2 > 0 ? std::clamp(((p.x - s.a.x) * ex + (p.y - s.a.y) * ey) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - s.a.x - u * ex, p.y - s.a.y - u * ey);
}

// The tolerance of a simplified boundary, both ways: every corner of the exact cell edges lies
// within `tolerance` of some simplified surface, and every point of a simplified surface lies
// within `tolerance` of the boundary of the occupied cells (the exact edges).
void ExpectWithinOf(const Map& simple, const Map& exact, double tolerance) {
  double worst_exact = 0, worst_simple = 0;
  for (const Surface& t : exact.surfaces) {
    double nearest = 1e9;
    for (const Surface& s : simple.surfaces) nearest = std::min(nearest, DistanceToSurface(s, t.a));
    worst_exact = std::max(worst_exact, nearest);
  }
  for (const Surface& s : simple.surfaces) {
    for (int k = 0; k <= 10; ++k) {
      const Vec2 p{s.a.x + k / 10.0 * (s.b.x - s.a.x), s.a.y + k / 10.0 * (s.b.y - s.a.y)};
      double nearest = 1e9;
      for (const Surface& t : exact.surfaces) nearest = std::min(nearest, DistanceToSurface(t, p));
      worst_simple = std::max(worst_simple, nearest);
    }
  }
  EXPECT_LE(worst_exact, tolerance + 1e-9);
  EXPECT_LE(worst_simple, tolerance + 1e-9);
}

// A ROS map of the grid drawn by `rows` (see Grid), with extra YAML lines.
Map RosMapOf(const std::vector<std::string>& rows, const std::string& extra) {
  std::vector<std::uint8_t> gray;
  for (const std::string& r : rows) {
    for (char c : r) gray.push_back(c == '#' ? 0 : 254);
  }
  return ParseRosMap("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + extra, "m.yaml",
                     static_cast<int>(rows.front().size()), static_cast<int>(rows.size()), gray);
}

TEST(RosMap, DespeckleAndSimplifyAreMapKeys) {
  const std::vector<std::string> rows = {"##########", "#........#", "#...#....#", "#........#",
                                         "##########"};
  // By default the stray cell goes; `despeckle: 0` keeps it.
  EXPECT_EQ(RosMapOf(rows, "").import.speckle_cells, 1);
  EXPECT_EQ(RosMapOf(rows, "").import.despeckle, kDefaultDespeckle);
  EXPECT_EQ(RosMapOf(rows, "despeckle: 0\n").import.speckle_cells, 0);
  EXPECT_GT(RosMapOf(rows, "despeckle: 0\n").surfaces.size(), RosMapOf(rows, "").surfaces.size());
  const auto fails = [&](const std::string& extra, const std::string& says) {
    try {
      RosMapOf(rows, extra);
      ADD_FAILURE() << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("m.yaml:4"), std::string::npos) << e.what();
    }
  };
  fails("despeckle: -1\n", "despeckle");
  fails("despeckle: 2.5\n", "whole number");
  fails("simplify: 0.06\n", "one cell");
  fails("simplify: nope\n", "simplify");
  EXPECT_EQ(RosMapOf(rows, "simplify: 0.025\n").import.simplify, 0.025);
  EXPECT_EQ(RosMapOf(rows, "").import.simplify, 0.05);  // one cell by default
}

TEST(RosMap, SimplifyTurnsAStaircaseIntoFewSurfaces) {
  // A wall slanted one cell per row: a staircase of 2 surfaces per row on each side (beyond the
  // image free, so that only the staircase is traced).
  std::vector<std::string> rows;
  for (int j = 0; j < 40; ++j) {
    std::string r(60, '.');
    for (int i = j; i < j + 6; ++i) r[i] = '#';
    rows.push_back(r);
  }
  const Map exact = RosMapOf(rows, "simplify: 0\nunknown: free\n");
  EXPECT_GT(exact.surfaces.size(), 150u);
  for (const char* tolerance : {"0.025", "0.05"}) {
    const Map simple = RosMapOf(rows, std::string("unknown: free\nsimplify: ") + tolerance + "\n");
    EXPECT_LT(simple.surfaces.size(), 20u);
    EXPECT_EQ(simple.import.traced_surfaces, static_cast<int>(exact.surfaces.size()));
    ExpectWithinOf(simple, exact, std::stod(tolerance));
    EXPECT_EQ(simple.boxes.size(), exact.boxes.size());
  }
  // By default: within one cell, as few surfaces.
  EXPECT_LT(RosMapOf(rows, "unknown: free\n").surfaces.size(), 20u);
  ExpectWithinOf(RosMapOf(rows, "unknown: free\n"), exact, 0.05);
}

// A noisy room drawn at an angle to the grid (staircase walls, speckle, bumps, an unknown blob)
// imports to few surfaces, every one within one cell of the occupied cells.
TEST(RosMap, DefaultImportKeepsEverySurfaceWithinOneCellOfTheOccupiedCells) {
  std::vector<std::string> rows(120, std::string(120, '.'));
  Rng rng(4);
  for (int j = 0; j < 120; ++j) {
    for (int i = 0; i < 120; ++i) {
      // A square room rotated by 0.3 rad, its walls 3 cells thick, a pillar, noise.
      const double u = std::cos(0.3) * (i - 60) + std::sin(0.3) * (j - 60);
      const double v = -std::sin(0.3) * (i - 60) + std::cos(0.3) * (j - 60);
      const double m = std::max(std::abs(u), std::abs(v));
      const bool wall = m > 40 && m < 43;
      const bool pillar = std::hypot(u - 15, v + 10) < 4;
      const bool outside = m >= 43;
      if (wall || pillar || outside || rng.Uniform() < 0.01) rows[j][i] = '#';
    }
  }
  const Map exact = RosMapOf(rows, "simplify: 0\n"), simple = RosMapOf(rows, "");
  EXPECT_LT(simple.surfaces.size() * 3, exact.surfaces.size());
  ExpectWithinOf(simple, exact, 0.05);
}

// The fewest chords that fit: a room turned 0.45 rad to the grid whose inner wall faces move in
// and out by a cell (rough faces) imports to 88 surfaces (Douglas-Peucker, which this import used
// before, kept 169 of the 532 cell edges, 528 without the 4 on the image's outer edge, which no
// one inside can see), every one within one cell of the occupied cells.
TEST(RosMap, SimplifyTakesFewChordsOnRoughStaircases) {
  std::vector<std::string> rows(160, std::string(160, '.'));
  for (int j = 0; j < 160; ++j) {
    for (int i = 0; i < 160; ++i) {
      const double u = std::cos(0.45) * (i - 80) + std::sin(0.45) * (j - 80);
      const double v = -std::sin(0.45) * (i - 80) + std::cos(0.45) * (j - 80);
      const double m = std::max(std::abs(u), std::abs(v));
      const std::int64_t h = ((std::int64_t{i} * 73856093) ^ (std::int64_t{j} * 19349663)) % 7;
      const double face = 55 - (h == 0 ? 1 : 0) + (h == 1 ? 1 : 0);
      if (m > face) rows[j][i] = '#';
    }
  }
  const Map exact = RosMapOf(rows, "simplify: 0\n"), simple = RosMapOf(rows, "");
  EXPECT_EQ(exact.surfaces.size(), 528u);
  EXPECT_LE(simple.surfaces.size(), 88u);
  ExpectWithinOf(simple, exact, 0.05);
}

// map_server leaves beyond the image unknown: where free cells reach the image's edge, a map whose
// unknown is a wall is closed one cell beyond it, so that the robot cannot drive off the map.
TEST(RosMap, FreeCellsOnTheImageEdgeAreWalledOffBeyondIt) {
  const std::vector<std::string> rows = {"########", "#......#", ".......#", "#......#",
                                         "########"};
  const Map closed = RosMapOf(rows, "simplify: 0\n");
  EXPECT_EQ(closed.import.edge_cells, 1);
  EXPECT_EQ(closed.import.width, 8);  // the image's size, as read
  // Row 2 of the image is j = 2 from the bottom: y in [0.10, 0.15]; beyond x = 0 is now a wall.
  EXPECT_LT(ClearanceBruteForce(closed, {-0.025, 0.125}), 0.0);
  EXPECT_GT(ClearanceBruteForce(closed, {0.025, 0.125}), 0.0);
  EXPECT_DOUBLE_EQ(closed.lower.x, 0.0);  // the bounds are the image's; the wall lies beyond
  // The LiDAR sees the new wall at x = 0 across the doorway (free on its right, +x).
  const auto at_edge = std::count_if(closed.surfaces.begin(), closed.surfaces.end(), [](auto& s) {
    return std::abs(s.a.x) < 1e-9 && std::abs(s.b.x) < 1e-9 && std::abs(s.a.y - 0.15) < 1e-9 &&
           std::abs(s.b.y - 0.10) < 1e-9;
  });
  EXPECT_EQ(at_edge, 1);
  EXPECT_NE(ImportLine(closed).find("walled 1 free cells off the image's edge"), std::string::npos)
      << ImportLine(closed);
  // Unknown as free: beyond the image is free too, as before.
  const Map open = RosMapOf(rows, "simplify: 0\nunknown: free\n");
  EXPECT_EQ(open.import.edge_cells, 0);
  EXPECT_GT(ClearanceBruteForce(open, {-0.025, 0.125}), 0.0);
  EXPECT_DOUBLE_EQ(open.lower.x, 0.0);
  // A map closed within its image is imported as before: same boxes, same surfaces, same bounds,
  // but for the outer faces of the image's edge, which only unknown as free can reach.
  std::vector<std::string> inner = rows;
  inner[2][0] = '#';
  const Map a = RosMapOf(inner, ""), b = RosMapOf(inner, "unknown: free\n");
  EXPECT_EQ(a.import.edge_cells, 0);
  EXPECT_EQ(a.boxes.size(), b.boxes.size());
  EXPECT_EQ(a.surfaces.size() + 4, b.surfaces.size());
  EXPECT_DOUBLE_EQ(a.lower.x, b.lower.x);
  EXPECT_EQ(ImportLine(a).find("walled"), std::string::npos);
}

TEST(RosMap, ImportLineSaysWhatHappened) {
  const Map m = RosMapOf({"#####", "#...#", "#.#.#", "#...#", "#####"}, "despeckle: 2\n");
  const std::string line = ImportLine(m);
  EXPECT_NE(line.find("m.yaml"), std::string::npos) << line;
  EXPECT_NE(line.find("5 x 5 cells"), std::string::npos) << line;
  EXPECT_NE(line.find("removed 1 speckle"), std::string::npos) << line;
  EXPECT_NE(line.find(std::to_string(m.surfaces.size()) + " surfaces"), std::string::npos) << line;
  EXPECT_EQ(ImportLine(ParseMap("walls:\n  - points: [[0, 0], [1, 0]]\n", "w")), "");
}

}  // namespace
}  // namespace wallfollow

namespace wallfollow {
namespace {

// Every image map_server reads decodes to the same levels: PGM P2/P5, PPM P3/P6, PNG grey, grey
// with alpha, RGB, RGBA and palette; a colour pixel's level is the mean of R, G and B.
TEST(RosMap, ReadsEveryImageMapServerReads) {
  testing::TempDir dir;
  // Three pixels: black, unknown grey and a colour whose channel mean is 200.
  const std::vector<std::uint8_t> rgb = {0, 0, 0, 205, 205, 205, 150, 200, 250};
  const std::vector<std::uint8_t> expected = {0, 205, 200};
  std::ofstream(dir / "p3.ppm") << "P3\n# a comment\n3 1\n255\n0 0 0 205 205 205 150 200 250\n";
  std::ofstream(dir / "p6.ppm", std::ios::binary) << "P6\n3 1\n255\n"
                                                  << std::string(rgb.begin(), rgb.end());
  std::ofstream(dir / "p2.pgm") << "P2\n3 1\n255\n0 205 200\n";
  std::ofstream(dir / "p5.pgm", std::ios::binary) << "P5\n3 1\n255\n"
                                                  << std::string("\x00\xcd\xc8", 3);
  // 16-bit samples scale to 8 bits.
  std::ofstream(dir / "p5x16.pgm", std::ios::binary) << "P5\n3 1\n65535\n"
                                                     << std::string("\x00\x00\xcd\xcd\xc8\xc8", 6);
  RgbImage colour(3, 1);
  colour.rgb = rgb;
  WritePng(dir / "rgb.png", colour);
  const auto write = [&](const std::string& name, png_uint_32 format, const void* pixels,
                         const void* colormap, int entries) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = 3;
    image.height = 1;
    image.format = format;
    image.colormap_entries = static_cast<png_uint_32>(entries);
    ASSERT_TRUE(png_image_write_to_file(&image, (dir / name).c_str(), 0, pixels, 0, colormap))
        << name;
  };
  const std::vector<std::uint8_t> rgba = {0, 0, 0, 255, 205, 205, 205, 0, 150, 200, 250, 128};
  write("rgba.png", PNG_FORMAT_RGBA, rgba.data(), nullptr, 0);
  const std::vector<std::uint8_t> index = {0, 1, 2};
  write("palette.png", PNG_FORMAT_RGB_COLORMAP, index.data(), rgb.data(), 3);
  const std::vector<std::uint8_t> ga = {0, 255, 205, 0, 200, 255};
  write("ga.png", PNG_FORMAT_GA, ga.data(), nullptr, 0);
  for (const char* name : {"p2.pgm", "p5.pgm", "p5x16.pgm", "p3.ppm", "p6.ppm", "rgb.png",
                           "rgba.png", "palette.png", "ga.png"}) {
    int w = 0, h = 0;
    std::vector<std::uint8_t> gray;
    ReadGrayImage(dir / name, w, h, gray);
    EXPECT_EQ(w, 3) << name;
    EXPECT_EQ(h, 1) << name;
    EXPECT_EQ(gray, expected) << name;
  }
  // A truncated binary PPM names what is missing.
  std::ofstream(dir / "short.ppm", std::ios::binary) << "P6\n3 1\n255\n" << std::string(5, 'x');
  int w = 0, h = 0;
  std::vector<std::uint8_t> gray;
  EXPECT_THROW(ReadGrayImage(dir / "short.ppm", w, h, gray), InputError);
}

// What would make an import run for minutes into gigabytes is refused by the image, before the
// labels of despeckling (runs of occupied cells) or the physics' bodies (boxes) are made: a noisy
// 2048 x 2048 image took 9.5 s and 620 MB, a noisy 16384 x 16384 one would have needed tens of GB.
TEST(RosMap, AGridOfMoreRunsOrBoxesThanAnImportHoldsIsRefusedByItsImage) {
  const std::string yaml = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  const auto error = [&](int w, int h, const std::vector<std::uint8_t>& gray) {
    try {
      ParseRosMap(yaml, "m.yaml", w, h, gray);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // Every other column occupied: 2048 runs a row, 4,194,304 in all.
  std::vector<std::uint8_t> stripes(4096 * 2048);
  for (size_t i = 0; i < stripes.size(); ++i) stripes[i] = i % 2 == 0 ? 0 : 254;
  EXPECT_EQ(error(4096, 2048, stripes)
                .rfind("m.yaml:1: image: m.pgm: an occupancy grid of at most 4,000,000 runs", 0),
            0u);
  // Without despeckling, every other cell of every other row occupied: 640 x 640 lone cells, a
  // box each, 409,600 in all; 160 x 160 of them import.
  const std::string bare = yaml + "despeckle: 0\n";
  const auto dots = [](int n) {
    std::vector<std::uint8_t> g(static_cast<size_t>(n) * n, 254);
    for (int y = 0; y < n; y += 2) {
      for (int x = 0; x < n; x += 2) g[static_cast<size_t>(y) * n + x] = 0;
    }
    return g;
  };
  try {
    ParseRosMap(bare, "m.yaml", 1280, 1280, dots(1280));
    ADD_FAILURE() << "imported";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  "m.yaml:1: image: m.pgm: an occupancy grid of at most 400,000 solid boxes", 0),
              0u)
        << e.what();
  }
  const size_t boxes = ParseRosMap(bare, "m.yaml", 320, 320, dots(320)).boxes.size();
  EXPECT_GE(boxes, 25600u);
  EXPECT_LT(boxes, kMaxGridBoxes);
}

// A raster of more than 256 MB of samples (16-bit or colour at the largest size; read whole, it
// took the import past 1 GB) is refused from its header, and a binary maxval must be followed by
// one whitespace byte ("255.0" was read as 255, the raster starting two bytes late).
TEST(RosMap, ARasterBeyondTheBudgetOrAMaxvalGluedToItIsRefused) {
  testing::TempDir dir;
  const auto error = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    int w = 0, h = 0;
    std::vector<std::uint8_t> gray;
    try {
      ReadGrayImage(dir / name, w, h, gray);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("m16.pgm", std::string("P5\n16384 16384\n65535\n") + std::string(2, '\0'))
                .find("a PGM raster of at most 268435456 bytes, but 16384 x 16384 pixels of 2 "
                      "bytes take 536870912 bytes"),
            std::string::npos);
  EXPECT_NE(error("m6.ppm", std::string("P6\n16384 16384\n255\n") + std::string(3, '\0'))
                .find("a PPM raster of at most 268435456 bytes"),
            std::string::npos);
  EXPECT_NE(error("mf.pgm", std::string("P5\n2 1\n255.0\n") + std::string(2, '\xfe'))
                .find("a PGM maxval followed by one whitespace byte, got \\x2e after 255"),
            std::string::npos);
  EXPECT_NE(error("mg.pgm", std::string("P5\n2 1\n255") + std::string(3, '\xfe'))
                .find("got \\xfe after 255"),
            std::string::npos);
  EXPECT_EQ(error("ok.pgm", std::string("P5\n2 1\n255\n") + std::string(2, '\xfe')), "");
}

// The map is the image: a start beside a lone wall, inside the image but far from the wall's
// bounds, is inside the map.
TEST(RosMap, BoundsAreTheImageExtent) {
  std::vector<std::string> rows(40, std::string(60, '.'));
  for (int i = 25; i < 30; ++i) rows[20][i] = '#';
  const Map m = RosMapOf(rows, "unknown: free\nstarts:\n  - [0.3, 0.2, 0]\n");
  EXPECT_DOUBLE_EQ(m.lower.x, 0.0);
  EXPECT_DOUBLE_EQ(m.lower.y, 0.0);
  EXPECT_DOUBLE_EQ(m.upper.x, 3.0);
  EXPECT_DOUBLE_EQ(m.upper.y, 2.0);
}

TEST(RosMap, WarnsOfAnImplausibleResolution) {
  const std::vector<std::uint8_t> gray(100 * 100, 254);
  const auto load = [&](const std::string& resolution) {
    return ParseRosMap("image: m.pgm\nresolution: " + resolution + "\norigin: [0, 0, 0]\n",
                       "m.yaml", 100, 100, gray);
  };
  EXPECT_EQ(load("0.05").import.warning, "");
  const Map typo = load("5");
  EXPECT_NE(typo.import.warning.find("5 m per cell"), std::string::npos) << typo.import.warning;
  EXPECT_NE(ImportLine(typo).find("warning: "), std::string::npos) << ImportLine(typo);
}

// A 16-bit PNG (libpng's simplified writer marks it linear, gAMA 1.0) is read as its raw samples,
// as map_server reads it: 30 % gray stays 77 of 255 (occupied), not the 149 an sRGB conversion
// would make of it (unknown).
TEST(RosMap, A16BitOrGammaTaggedPngIsReadAsItsRawSamples) {
  testing::TempDir dir;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = 2;
  image.height = 1;
  image.format = PNG_FORMAT_LINEAR_Y;
  const std::uint16_t samples[2] = {77 * 257, 65535};
  const std::string path = dir / "deep.png";
  ASSERT_TRUE(png_image_write_to_file(&image, path.c_str(), 0, samples, 0, nullptr));
  int w = 0, h = 0;
  std::vector<std::uint8_t> gray;
  ReadGrayImage(path, w, h, gray);
  ASSERT_EQ(gray.size(), 2u);
  EXPECT_EQ(gray[0], 77);
  EXPECT_EQ(gray[1], 255);
}

// A header declaring far more pixels than the file holds is refused before a buffer of that size
// is made (a 30-byte PGM or a 100-byte PNG declaring 16000 x 16000 pixels took 256 MB or 1 GB).
TEST(RosMap, AnImageDeclaringMorePixelsThanItsFileHoldsIsRefusedUpFront) {
  testing::TempDir dir;
  std::ofstream(dir / "p5.pgm", std::ios::binary) << "P5\n16000 16000\n255\n"
                                                  << std::string(99, '\0');
  std::ofstream(dir / "p2.pgm") << "P2\n16000 16000\n255\n0 0 0\n";
  const std::vector<std::uint8_t> one(16000, 0);
  WriteGrayPng(dir / "wide.png", 16000, 1, one);
  // The same IDAT under a header declaring 16000 rows.
  std::string png;
  {
    std::ifstream in(dir / "wide.png", std::ios::binary);
    png.assign(std::istreambuf_iterator<char>(in), {});
  }
  png[20] = 0;  // IHDR height, big-endian at bytes 20..23: 16000 = 0x3e80
  png[21] = 0;
  png[22] = 0x3e;
  png[23] = static_cast<char>(0x80);
  std::ofstream(dir / "tall.png", std::ios::binary) << png;
  for (const char* name : {"p5.pgm", "p2.pgm", "tall.png"}) {
    int w = 0, h = 0;
    std::vector<std::uint8_t> gray;
    try {
      ReadGrayImage(dir / name, w, h, gray);
      ADD_FAILURE() << name << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    EXPECT_LT(gray.capacity(), 1000u) << name;
  }
}

TEST(RosMap, AnEmptyImageOrMapNameIsRefused) {
  const std::vector<std::uint8_t> gray(4, 254);
  for (const char* yaml : {"image: ''\nresolution: 0.05\norigin: [0, 0, 0]\n",
                           "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nname: ' '\n"}) {
    EXPECT_THROW(ParseRosMap(yaml, "m.yaml", 2, 2, gray), InputError) << yaml;
  }
  EXPECT_NE(ErrorOf("name: ''\nwalls:\n  - points: [[0, 0], [4, 0]]\n").find("m.yaml:1: name"),
            std::string::npos);
}

TEST(MapLoader, SolidsSmallerThanAMillimetreAreRefusedWithTheirField) {
  const std::string wall = "walls:\n  - points: [[0, 0], [4, 0]]\n";
  EXPECT_NE(ErrorOf("wall_thickness: 1e-300\n" + wall).find("m.yaml:1: wall_thickness"),
            std::string::npos);
  EXPECT_NE(ErrorOf("walls:\n  - {points: [[0, 0], [4, 0]], thickness: 1e-12}\n").find("thickness"),
            std::string::npos);
  EXPECT_NE(ErrorOf(wall + "obstacles:\n  - [2, 2, 1e-300]\n").find("m.yaml:4: obstacles[0]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("walls:\n  - {center: [0, 0], length: 1e-6}\n").find("length"),
            std::string::npos);
  EXPECT_NO_THROW(ParseMap("wall_thickness: 0.001\n" + wall, "m.yaml"));
}

}  // namespace
}  // namespace wallfollow
