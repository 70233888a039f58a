// wallfollow-gen: writes generated courses as ordinary map files, one task each.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <wallfollow/course_gen.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/scenes.hpp>
#include <wallfollow/suite.hpp>

#include "cli.hpp"

namespace wf = wallfollow;

namespace {

constexpr const char* kUsage =
    R"(Usage: wallfollow-gen --out DIR [--suite gen:N[:SEED]] [--family NAME]
Writes generated wall-following courses as map files: wallfollow YAML, or a ROS map_server YAML
and PGM for the slam_grid and building families. Each has one start and one task (a building
course up to eight) whose goal only following the right wall reaches; every course is checked
solvable by the classical PD wall follower.

Options:
  --out DIR            folder for the files (created)
  --suite gen:N[:SEED] N courses with seeds SEED, SEED+1, ... and families in turn [gen:9:900000];
                       bld:N[:SEED] N building courses
  --family NAME        only this family (inside_corner, outside_corner, wall_end, dead_end, pillar,
                       zigzag, curve, doorway, slam_grid, pillar_wall, nook, clutter, or building:
                       SLAM-like building pieces with up to eight tasks each), N courses of it
  --building M         instead, one SLAM-like building of M x M meters (10 to 500) at 5 cm (the bench's
                       slam60 scene is --building 60): building.yaml and building.pgm, no task
  --resolution R       the building's meters per cell (0.01 to 0.2, at most 10000 cells a
                       side) [0.05]
  --rotate DEG         the building drawn turned by DEG degrees (-90 to 90), walls as staircases [0]
  --help, --version
The same spec given to wallfollow-eval --suite or train.suite generates the same courses.
)";

int FamilyIndex(const std::string& name) {
  for (int k = 0; k < wf::kNumCourseFamilies; ++k) {
    if (name == wf::kCourseFamilies[k]) return k;
  }
  if (name == wf::kBuildingFamily) return wf::kBuildingFamilyIndex;
  throw wf::InputError("--family",
                       "one of inside_corner, outside_corner, wall_end, dead_end, "
                       "pillar, zigzag, curve, doorway, slam_grid, pillar_wall, nook, clutter, "
                       "building; got '" +
                           name + "'");
}

// A number in [lo, hi] given to `flag`.
double InRange(const char* flag, const std::string& text, double lo, double hi) {
  const double v = wf::cli::ParseNumbers(flag, text, 1, "a number")[0];
  if (v < lo || v > hi) {
    throw wf::InputError(flag, "expected a number in [" + wf::FormatDouble(lo) + ", " +
                                   wf::FormatDouble(hi) + "], got '" + text + "'");
  }
  return v;
}

// A SLAM-like building as a map_server map (the seed of the bench's slam60 scene).
int WriteBuilding(const std::string& dir, double meters, double resolution, double degrees) {
  // A side of more cells took minutes and gigabytes (500 m at 0.01 m, 50,000 cells, ended in an
  // internal error; 200 m at 0.01 m ran past a minute into 1.2 GB and wrote 400 MB that
  // wallfollow-map refuses); 10,000 cells (500 m at 0.05 m) take about 25 s and 300 MB.
  constexpr double kMaxBuildingCells = 10000;
  if (std::lround(meters / resolution) > kMaxBuildingCells) {
    throw wf::InputError(
        "--resolution",
        "at most " + wf::FormatDouble(kMaxBuildingCells) + " cells a side, so at least " +
            wf::FormatDouble(meters / kMaxBuildingCells) + " m for a " + wf::FormatDouble(meters) +
            " m building, got '" + wf::FormatDouble(resolution) + "'");
  }
  const int cells = static_cast<int>(std::lround(meters / resolution));
  wf::CreateFolder(dir);
  wf::WriteSlamBuilding(dir, "building", cells, 60, resolution, degrees * std::numbers::pi / 180);
  std::printf("wrote %s/building.yaml and building.pgm (%d x %d cells, %g m x %g m)\n", dir.c_str(),
              cells, cells, cells * resolution, cells * resolution);
  return 0;
}

int Run(int argc, char** argv) {
  std::string out_dir, spec = "gen:9:900000";
  int family = -1;
  double building = 0, resolution = 0.05, degrees = 0;
  bool suite_given = false, family_given = false;
  std::string shape_flag;  // --resolution or --rotate, which only a building takes
  using V = const std::string&;
  const std::vector<wf::cli::Flag> flags = {
      {"out", true, [&](V v) { out_dir = v; }},
      {"suite", true,
       [&](V v) {
         spec = v;
         suite_given = true;
       }},
      {"family", true,
       [&](V v) {
         family = FamilyIndex(v);
         family_given = true;
       }},
      {"building", true,
       [&](V v) {
         building = static_cast<double>(wf::cli::ParseInteger("--building", v, 10, 500));
       }},
      {"resolution", true,
       [&](V v) {
         resolution = InRange("--resolution", v, 0.01, 0.2);
         shape_flag = "--resolution";
       }},
      {"rotate", true,
       [&](V v) {
         degrees = InRange("--rotate", v, -90, 90);
         shape_flag = "--rotate";
       }},
  };
  const auto positional = wf::cli::ParseFlags(argc, argv, "wallfollow-gen", kUsage, flags);
  if (!positional) return 0;
  if (!positional->empty()) {
    throw wf::InputError(positional->front(), "unexpected argument (see --help)");
  }
  // Flags of the other mode would be ignored.
  if (building > 0 && (suite_given || family_given)) {
    throw wf::InputError(suite_given ? "--suite" : "--family",
                         "not with --building (one building, no courses)");
  }
  if (building == 0 && !shape_flag.empty()) {
    throw wf::InputError(shape_flag, "goes with --building M");
  }
  if (out_dir.empty()) throw wf::InputError("--out", "a folder for the generated maps (required)");
  if (building > 0) return WriteBuilding(out_dir, building, resolution, degrees);
  const auto gen = wf::ParseGenSpec(spec, "--suite");
  if (!gen) throw wf::InputError("--suite", "gen:N[:SEED] or bld:N[:SEED], got '" + spec + "'");
  if (gen->scale != 1.0) {
    throw wf::InputError(
        "--suite", "no SCALE: the files are written at the report's scale, got '" + spec + "'");
  }
  wf::CreateFolder(out_dir);
  int unsolved = 0;
  for (int k = 0; k < gen->count; ++k) {
    const int f = family >= 0        ? family
                  : gen->family >= 0 ? gen->family
                                     : k % wf::kNumCourseFamilies;
    const wf::GeneratedCourse c =
        wf::GenerateCourse(f, gen->first_seed + static_cast<std::uint64_t>(k));
    const std::string path = wf::WriteCourse(c, out_dir);
    if (!c.solved) ++unsolved;
    std::printf("%s  (%s, %d draft%s%s)\n", path.c_str(), c.family.c_str(), c.attempts,
                c.attempts == 1 ? "" : "s", c.solved ? "" : ", NOT solved by the PD controller");
  }
  std::printf("wrote %d courses to %s/\n", gen->count, out_dir.c_str());
  return unsolved > 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) { return wf::cli::Main("wallfollow-gen", Run, argc, argv); }
