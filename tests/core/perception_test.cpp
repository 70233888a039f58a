#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>
#include <wallfollow/perception.hpp>
#include <wallfollow/rng.hpp>

namespace wallfollow {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr float kInf = std::numeric_limits<float>::infinity();

// A scan of an infinite straight line through robot-frame point (0, -d) with direction angle psi
// (so slope tan(psi)): each beam reads its exact intersection distance, or no return.
std::vector<float> LineScan(double d, double psi) {
  std::vector<float> scan(360, kInf);
  const double dx = std::cos(psi), dy = std::sin(psi);
  for (int i = 0; i < 360; ++i) {
    const double a = i * kPi / 180, cx = std::cos(a), cy = std::sin(a);
    // Solve t (cx, cy) = (0, -d) + u (dx, dy).
    const double denom = cx * dy - cy * dx;
    if (std::abs(denom) < 1e-12) continue;
    const double t = (0 * dy - (-d) * dx) / denom;
    if (t > 0.2 && t < 10) scan[i] = static_cast<float>(t);
  }
  return scan;
}

TEST(Perception, FitRecoversOrientationOfExactLines) {
  const Perception p(PerceptionConfig{}, LidarConfig{});
  for (double psi_deg : {-30.0, -10.0, 0.0, 10.0, 20.0, 35.0}) {
    const double psi = psi_deg * kPi / 180;
    const Observation o = p.Perceive(LineScan(0.75, psi));
    EXPECT_NEAR(o.phi, psi, 1e-5) << psi_deg;
    EXPECT_GE(o.fit_points, 5);
  }
}

TEST(Perception, OrientationBinsFollowTheSignConvention) {
  const Perception p(PerceptionConfig{}, LidarConfig{});
  // A wall converging ahead (positive slope in the robot frame) means heading into it.
  EXPECT_EQ(p.Perceive(LineScan(0.75, 0.5)).orientation, Orientation::kRightBiased);
  EXPECT_EQ(p.Perceive(LineScan(0.75, -0.5)).orientation, Orientation::kLeftBiased);
  EXPECT_EQ(p.Perceive(LineScan(0.75, 0.3)).orientation, Orientation::kAligned);
  EXPECT_EQ(p.Perceive(LineScan(0.75, kPi / 8 + 0.01)).orientation, Orientation::kRightBiased);
}

TEST(Perception, FewerThanFivePointsReadsAligned) {
  const Perception p(PerceptionConfig{}, LidarConfig{});
  std::vector<float> scan(360, kInf);
  for (int i = 230; i < 234; ++i) scan[i] = 1.0f;  // four near returns at about -128 degrees
  const Observation o = p.Perceive(scan);
  EXPECT_EQ(o.fit_points, 4);
  EXPECT_EQ(o.orientation, Orientation::kAligned);
}

TEST(Perception, FitIgnoresReturnsBeyondThreeMeters) {
  const Perception p(PerceptionConfig{}, LidarConfig{});
  std::vector<float> scan = LineScan(0.75, 0.0);
  for (int i = 225; i <= 315; ++i) {
    if (scan[i] >= 3.0f) scan[i] = kInf;
  }
  const int near = p.Perceive(scan).fit_points;
  scan = LineScan(0.75, 0.0);
  EXPECT_EQ(p.Perceive(scan).fit_points, near);
}

TEST(Perception, SectorMinimaAndBins) {
  const Perception p(PerceptionConfig{}, LidarConfig{});
  std::vector<float> scan(360, 5.0f);
  scan[15] = 0.4f;    // +15 degrees: in the front sector
  scan[16] = 0.1f;    // +16 degrees: outside every sector
  scan[300] = 0.7f;   // -60 degrees: front-right
  scan[255] = 0.99f;  // -105 degrees: right
  const Observation o = p.Perceive(scan);
  EXPECT_DOUBLE_EQ(o.front, static_cast<double>(0.4f));
  EXPECT_DOUBLE_EQ(o.front_right, static_cast<double>(0.7f));
  EXPECT_DOUBLE_EQ(o.right, static_cast<double>(0.99f));
  EXPECT_EQ(o.front_bin, DistanceBin::kClose);
  EXPECT_EQ(o.front_right_bin, DistanceBin::kGood);
  EXPECT_EQ(o.right_bin, DistanceBin::kGood);
  EXPECT_EQ(p.Bin(0.5), DistanceBin::kGood);
  EXPECT_EQ(p.Bin(1.0), DistanceBin::kGood);
  EXPECT_EQ(p.Bin(1.0001), DistanceBin::kFar);
  EXPECT_EQ(p.Bin(kInf), DistanceBin::kFar);
}

// A sensor_msgs/LaserScan carries angle_min and angle_increment as float32. After that rounding
// every beam must fall in the same sectors as with the double-precision layout: a single near
// return on any beam reads the same minima and the same fit.
TEST(Perception, Float32RoundedLayoutsSelectTheSameBeams) {
  struct Layout {
    int beams;
    double angle_min, angle_increment;
  };
  for (const Layout& l : {Layout{360, 0.0, kPi / 180}, Layout{360, -kPi, kPi / 180},
                          Layout{720, -kPi, kPi / 360}, Layout{1440, -kPi, kPi / 720}}) {
    LidarConfig exact, rounded;
    exact.num_beams = rounded.num_beams = l.beams;
    exact.angle_min = l.angle_min;
    exact.angle_increment = l.angle_increment;
    // volatile: GCC 12 at -O2 and above drops this double -> float -> double round trip here.
    volatile float min32 = static_cast<float>(l.angle_min);
    volatile float inc32 = static_cast<float>(l.angle_increment);
    rounded.angle_min = min32;
    rounded.angle_increment = inc32;
    ASSERT_NE(rounded.angle_increment, exact.angle_increment);
    const Perception a(PerceptionConfig{}, exact), b(PerceptionConfig{}, rounded);
    std::vector<float> scan(l.beams, kInf);
    for (int i = 0; i < l.beams; ++i) {
      scan[i] = 0.4f;
      const Observation oa = a.Perceive(scan), ob = b.Perceive(scan);
      EXPECT_EQ(oa.front, ob.front) << l.beams << " beams, beam " << i;
      EXPECT_EQ(oa.front_right, ob.front_right) << l.beams << " beams, beam " << i;
      EXPECT_EQ(oa.right, ob.right) << l.beams << " beams, beam " << i;
      EXPECT_EQ(oa.fit_points, ob.fit_points) << l.beams << " beams, beam " << i;
      scan[i] = kInf;
    }
    // The sector bounds fall on beams: the beam at -15 degrees is in the front sector.
    scan[static_cast<int>(
             std::lround((-15 * kPi / 180 - l.angle_min) / l.angle_increment + l.beams)) %
         l.beams] = 0.4f;
    EXPECT_EQ(b.Perceive(scan).front, 0.4f) << l.beams << " beams";
  }
}

// Real LaserScans of another layout than the trained one (360 beams from 0): each trained sector
// beam reads the scan beam in its direction. A layout with a beam in every trained direction
// (another start, clockwise, more beams, float32 angles, narrower than 360 degrees but covering
// the sectors) gives the trained observation bit for bit.
TEST(Perception, ScansOfAnotherLayoutReadTheTrainedDirections) {
  struct Layout {
    const char* name;
    int beams;
    double angle_min, angle_increment;
  };
  const LidarConfig trained;
  for (const Layout& l :
       {Layout{"-pi..pi", 360, -kPi, kPi / 180}, Layout{"clockwise from 0", 360, 0.0, -kPi / 180},
        Layout{"clockwise from pi", 360, kPi, -kPi / 180},
        Layout{"361 beams, -pi..pi inclusive", 361, -kPi, kPi / 180},
        Layout{"359 beams, -pi..178", 359, -kPi, kPi / 180},
        Layout{"720 beams", 720, -kPi, kPi / 360},
        Layout{"1440 beams clockwise", 1440, kPi, -kPi / 720},
        Layout{"270 degrees", 541, -0.75 * kPi, kPi / 360}}) {
    LidarConfig scan;
    scan.num_beams = l.beams;
    volatile float min32 = static_cast<float>(l.angle_min);  // as a LaserScan carries them
    volatile float inc32 = static_cast<float>(l.angle_increment);
    scan.angle_min = min32;
    scan.angle_increment = inc32;
    EXPECT_EQ(ScanLayoutProblem(PerceptionConfig{}, trained, scan), "") << l.name;
    const Perception ours(PerceptionConfig{}, trained), theirs(PerceptionConfig{}, trained, scan);
    for (double psi_deg : {-30.0, -10.0, 0.0, 12.0, 35.0}) {
      for (double d : {0.4, 0.75, 1.3}) {
        const std::vector<float> want = LineScan(d, psi_deg * kPi / 180);
        // The scan's beams read the line where they point.
        std::vector<float> got(l.beams, kInf);
        for (int i = 0; i < l.beams; ++i) {
          const double a = std::remainder(scan.angle_min + i * scan.angle_increment, 2 * kPi);
          const int k = static_cast<int>(std::lround((a < 0 ? a + 2 * kPi : a) * 180 / kPi)) % 360;
          if (std::abs(std::remainder(a * 180 / kPi - k, 360.0)) < 1e-3) got[i] = want[k];
        }
        const Observation a = ours.Perceive(want), b = theirs.Perceive(got);
        EXPECT_EQ(a.state(), b.state()) << l.name;
        EXPECT_EQ(a.front, b.front) << l.name;
        EXPECT_EQ(a.right, b.right) << l.name;
        EXPECT_EQ(a.phi, b.phi) << l.name;
        EXPECT_EQ(a.fit_points, b.fit_points) << l.name;
      }
    }
  }
}

// The trained layout's sectors are runs of consecutive beams, read eight or four at a time;
// another layout's are read beam by beam. Both give the same observation bit for bit, on
// readings of every kind (zeros of both signs with range_min 0, NaN, infinities, values at the
// bounds, noise).
TEST(Perception, ConsecutiveBeamsReadAsBeamByBeam) {
  const auto bits = [](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  for (const double range_min : {0.2, 0.0}) {
    LidarConfig trained, clockwise;
    trained.range_min = range_min;
    clockwise = trained;
    clockwise.angle_increment = -trained.angle_increment;  // beam i of ours is beam 360 - i
    const Perception ours(PerceptionConfig{}, trained),
        theirs(PerceptionConfig{}, trained, clockwise);
    Rng rng(3);
    const float specials[] = {0.0f, -0.0f, kInf, -kInf, std::numeric_limits<float>::quiet_NaN(),
                              0.2f, 0.5f,  1.0f, 3.0f,  10.0f,
                              10.5f};
    for (int trial = 0; trial < 3000; ++trial) {
      std::vector<float> scan(360), mirrored(360);
      const double base = rng.Uniform(0.1, 4.0), slope = rng.Uniform(-0.02, 0.02);
      for (int i = 0; i < 360; ++i) {
        float v = static_cast<float>(base + slope * i + 0.02 * rng.Normal());
        if (rng.Uniform() < 0.1) v = specials[rng.Below(std::size(specials))];
        scan[static_cast<size_t>(i)] = v;
      }
      for (int i = 0; i < 360; ++i)
        mirrored[static_cast<size_t>((360 - i) % 360)] = scan[static_cast<size_t>(i)];
      const Observation a = ours.Perceive(scan), b = theirs.Perceive(mirrored);
      ASSERT_EQ(bits(a.front), bits(b.front)) << trial;
      ASSERT_EQ(bits(a.front_right), bits(b.front_right)) << trial;
      ASSERT_EQ(bits(a.right), bits(b.right)) << trial;
      ASSERT_EQ(bits(a.phi), bits(b.phi)) << trial;
      ASSERT_EQ(a.fit_points, b.fit_points) << trial;
      ASSERT_EQ(a.state(), b.state()) << trial;
    }
  }
}

TEST(Perception, ReadingsAboveRangeMaxAreNoReturn) {
  LidarConfig lidar;
  lidar.range_max = 8.0;
  const Perception p(PerceptionConfig{}, lidar);
  std::vector<float> scan = LineScan(0.75, 0.0);
  const Observation clean = p.Perceive(scan);
  for (float& r : scan) {
    if (std::isinf(r)) r = 65.533f;  // an older driver's "no return"
  }
  const Observation o = p.Perceive(scan);
  EXPECT_EQ(o.state(), clean.state());
  EXPECT_EQ(o.front, clean.front);
  EXPECT_EQ(o.fit_points, clean.fit_points);
}

TEST(Perception, LayoutsThatCannotReadTheTrainedStatesAreNamed) {
  const LidarConfig trained;
  LidarConfig half;  // -90..90 degrees: no beam for the right sector's -105 degrees
  half.num_beams = 181;
  half.angle_min = -kPi / 2;
  EXPECT_EQ(ScanLayoutProblem(PerceptionConfig{}, trained, half),
            "no beam within half a step of -105 degrees: the scan does not cover the right sector "
            "(-105 to -75 degrees)");
  LidarConfig short_range;
  short_range.range_max = 2.0;
  EXPECT_EQ(ScanLayoutProblem(PerceptionConfig{}, trained, short_range),
            "range_max 2 m is below the 3 m the table's perception reads (far_above 1 m, "
            "fit_max_range 3 m)");
  LidarConfig zero;
  zero.range_max = 0.0;
  EXPECT_EQ(ScanLayoutProblem(PerceptionConfig{}, trained, zero),
            "range_max 0 m is not above range_min 0.2 m");
  EXPECT_EQ(ScanLayoutProblem(PerceptionConfig{}, trained, trained), "");
  // Every beam straight ahead (a step of one turn) was "within half a step" of any direction.
  LidarConfig turns;
  turns.angle_increment = 2 * kPi;
  EXPECT_EQ(ScanLayoutProblem(PerceptionConfig{}, trained, turns),
            "beams over 129240 degrees, more than one turn (360 beams 360 degrees apart)");
  LidarConfig closed;  // 361 beams from -180 to 180 degrees, both ends included: one turn
  closed.num_beams = 361;
  closed.angle_min = -kPi;
  EXPECT_EQ(ScanLayoutProblem(PerceptionConfig{}, trained, closed), "");
  // Perceive stays safe on the uncovered beams (-105..-91 degrees): they read as no return.
  const Perception p(PerceptionConfig{}, trained, half);
  EXPECT_EQ(p.Perceive(std::vector<float>(181, 0.5f)).right, 0.5f);
}

TEST(Spaces, StateIndexOrderIsTheFileFormat) {
  EXPECT_EQ(StateIndex(DistanceBin::kClose, DistanceBin::kClose, DistanceBin::kClose,
                       Orientation::kLeftBiased),
            0);
  EXPECT_EQ(StateIndex(DistanceBin::kClose, DistanceBin::kClose, DistanceBin::kClose,
                       Orientation::kAligned),
            1);
  EXPECT_EQ(StateIndex(DistanceBin::kClose, DistanceBin::kClose, DistanceBin::kGood,
                       Orientation::kLeftBiased),
            3);
  EXPECT_EQ(StateIndex(DistanceBin::kClose, DistanceBin::kGood, DistanceBin::kClose,
                       Orientation::kLeftBiased),
            9);
  EXPECT_EQ(StateIndex(DistanceBin::kGood, DistanceBin::kClose, DistanceBin::kClose,
                       Orientation::kLeftBiased),
            27);
  EXPECT_EQ(StateIndex(DistanceBin::kFar, DistanceBin::kFar, DistanceBin::kFar,
                       Orientation::kRightBiased),
            80);
  EXPECT_EQ(StateName(1 * 27 + 2 * 9 + 0 * 3 + 1), "Good/Far/Close/aligned");
}

TEST(Spaces, ActionIndexIsThreeTimesLinearPlusAngular) {
  const ActionSet a;
  EXPECT_DOUBLE_EQ(a.v(0), 0.2);
  EXPECT_DOUBLE_EQ(a.w(0), -kPi / 4);
  EXPECT_DOUBLE_EQ(a.v(4), 0.5);
  EXPECT_DOUBLE_EQ(a.w(4), 0.0);
  EXPECT_DOUBLE_EQ(a.v(8), 0.8);
  EXPECT_DOUBLE_EQ(a.w(8), kPi / 4);
  EXPECT_EQ(ActionName(a, 5), "v0.5_w+0.785");
}

// EmptySector decides as BeamsIn does (its sectors are those Perception reads), in O(1): compared
// on random layouts with the beams a Perception actually selects.
TEST(Perception, EmptySectorNamesASectorWithoutABeam) {
  const PerceptionConfig c;
  EXPECT_EQ(EmptySector(c, LidarConfig{}), "");
  LidarConfig narrow;
  narrow.num_beams = 10;  // 0..9 degrees: only the front sector has beams
  EXPECT_EQ(EmptySector(c, narrow), "front_right (-60 to -30 degrees)");
  LidarConfig clockwise;
  clockwise.num_beams = 720;
  clockwise.angle_min = -3.14159;
  clockwise.angle_increment = 3.14159 / 360;
  EXPECT_EQ(EmptySector(c, clockwise), "");
  Rng rng(7);
  for (int k = 0; k < 2000; ++k) {
    LidarConfig l;
    l.num_beams = 1 + static_cast<int>(rng.Uniform(0, 400));
    l.angle_min = rng.Uniform(-6.28, 6.28);
    l.angle_increment = std::exp(rng.Uniform(std::log(1e-4), std::log(6.28)));
    PerceptionConfig p;
    p.front_from = rng.Uniform(-180, 0);
    p.front_to = p.front_from + rng.Uniform(0, 5);
    const bool empty = !EmptySector(p, l).empty();
    // Brute force: a beam's angle, wrapped as the perception wraps it, in a sector.
    bool brute_empty = false;
    for (const auto& [from, to] :
         {std::pair{p.front_from, p.front_to}, std::pair{p.front_right_from, p.front_right_to},
          std::pair{p.right_from, p.right_to}, std::pair{p.fit_from, p.fit_to}}) {
      const double tol =
          std::max(0.01 * std::abs(l.angle_increment) * 180 / std::numbers::pi, 1e-4);
      bool any = false;
      for (int i = 0; i < l.num_beams && !any; ++i) {
        double a =
            std::remainder((l.angle_min + i * l.angle_increment) * 180 / std::numbers::pi, 360.0);
        if (a <= -180 + tol) a += 360;
        any = a >= from - tol && a <= to + tol;
      }
      brute_empty = brute_empty || !any;
    }
    ASSERT_EQ(empty, brute_empty) << k << " " << l.num_beams << " " << l.angle_min << " "
                                  << l.angle_increment << " " << p.front_from << " " << p.front_to;
  }
}

}  // namespace
}  // namespace wallfollow
