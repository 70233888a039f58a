// The standard normal by Marsaglia and Tsang's ziggurat ("The Ziggurat Method for Generating
// Random Variables", 2000), for the LiDAR's range noise: one 64-bit draw for 99 % of the values,
// about a sixth of Rng::Normal()'s polar Box-Muller work.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <wallfollow/rng.hpp>

namespace wallfollow {

// The 128 layers of equal area.
struct ZigguratLayers {
  std::array<std::uint32_t, 128> k;  // a draw |j| < k[i] lies inside layer i's rectangle
  std::array<double, 128> w;         // the value of draw j in layer i: j * w[i]
  std::array<double, 128> f;         // exp(-x^2 / 2) at layer i's outer edge
};
// The layers, computed once.
const ZigguratLayers& Ziggurat();

// One standard normal value from `rng` (another stream than Rng::Normal()'s). The layer comes
// from the draw's low 7 bits and the value from its high 32, so the two are independent; values
// are multiples of 2^-31 of their layer's width, which no range noise resolves.
inline double ZigguratNormal(Rng& rng, const ZigguratLayers& z) {
  constexpr double kR = 3.442619855899;  // the base layer's edge: beyond it, the tail
  for (;;) {
    const std::uint64_t bits = rng.Next();
    const auto j = static_cast<std::int32_t>(static_cast<std::uint32_t>(bits >> 32));
    const auto i = static_cast<std::size_t>(bits & 127u);
    const std::uint32_t size =
        j < 0 ? 0u - static_cast<std::uint32_t>(j) : static_cast<std::uint32_t>(j);
    const double x = j * z.w[i];
    if (size < z.k[i]) return x;
    if (i == 0) {
      // The tail beyond kR, by Marsaglia's exponential method (1 - Uniform() is never 0).
      double t = 0, y = 0;
      do {
        t = -std::log(1.0 - rng.Uniform()) / kR;
        y = -std::log(1.0 - rng.Uniform());
      } while (y + y < t * t);
      return j > 0 ? kR + t : -kR - t;
    }
    // The wedge outside the rectangle: accepted under the density.
    if (z.f[i] + rng.Uniform() * (z.f[i - 1] - z.f[i]) < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace wallfollow
