#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/rng.hpp>
#include <wallfollow/scenes.hpp>
#include <wallfollow/wall_index.hpp>

namespace wallfollow {
namespace {

// Clearance() is the brute-force distance wherever that is below the margin, and at least the
// margin elsewhere; ClearanceBelow() never claims a point nearer than it is, nor
// ClearanceAtLeast() one farther, and the latter often speaks; ClearanceLess() is Clearance()'s
// comparison. Points all over the
// map's bounds and beyond, inside solids, on their faces and in free space.
void ExpectClearanceExact(const Map& map, int points, std::uint64_t seed) {
  const WallIndex index(map);
  const double margin = index.clearance_margin();
  Rng rng(seed);
  const double pad = 1.5;
  int near = 0, inside = 0, far_known = 0;
  for (int k = 0; k < points; ++k) {
    const Vec2 p{rng.Uniform(map.lower.x - pad, map.upper.x + pad),
                 rng.Uniform(map.lower.y - pad, map.upper.y + pad)};
    const double exact = ClearanceBruteForce(map, p);
    const double fast = index.Clearance(p);
    if (exact < margin) {
      ASSERT_EQ(fast, exact) << p.x << ", " << p.y;
      near += 1;
      inside += exact < 0;
    } else {
      ASSERT_GE(fast, margin) << p.x << ", " << p.y;
    }
    for (const double c : {0.1, 0.3, 0.6, 0.9}) {
      if (index.ClearanceBelow(p, c)) {
        ASSERT_LT(exact, c) << p.x << ", " << p.y << " " << c;
      }
      if (index.ClearanceAtLeast(p, c)) {
        ASSERT_GE(fast, c) << p.x << ", " << p.y << " " << c;
        ASSERT_GE(exact, c) << p.x << ", " << p.y << " " << c;
        far_known += c == 0.3;
      }
      ASSERT_EQ(index.ClearanceLess(p, c), fast < c) << p.x << ", " << p.y << " " << c;
    }
  }
  // The points test something: many near a solid, some inside one.
  EXPECT_GT(near, points / 10);
  EXPECT_GT(inside, 0);
  EXPECT_GT(far_known, points / 20);
}

TEST(WallIndex, ClearanceIsExactWithinTheMarginOnAGrid) {
  // A SLAM-like grid: thousands of small boxes, as a real map imports.
  constexpr int kSize = 300;
  const Map m = ParseRosMap("image: b.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n", "b.yaml",
                            kSize, kSize, GenerateSlamImage(kSize, kSize, 0.05, 3));
  ExpectClearanceExact(m, 20000, 1);
}

TEST(WallIndex, ClearanceIsExactWithinTheMarginAmongTurnedWallsAndPosts) {
  std::string yaml = "walls:\n  - points: [[0, 0], [12, 0], [12, 9], [0, 9], [0, 0]]\n";
  Rng rng(9);
  for (int k = 0; k < 60; ++k) {
    yaml += "  - {center: [" + std::to_string(rng.Uniform(1, 11)) + ", " +
            std::to_string(rng.Uniform(1, 8)) +
            "], length: " + std::to_string(rng.Uniform(0.2, 3.0)) +
            ", angle: " + std::to_string(rng.Uniform(0, std::numbers::pi)) + "}\n";
  }
  yaml += "obstacles:\n";
  for (int k = 0; k < 15; ++k) {
    yaml += "  - [" + std::to_string(rng.Uniform(1, 11)) + ", " +
            std::to_string(rng.Uniform(1, 8)) + ", " + std::to_string(rng.Uniform(0.05, 0.4)) +
            "]\n";
  }
  ExpectClearanceExact(ParseMap(yaml, "inline"), 20000, 2);
}

}  // namespace
}  // namespace wallfollow
