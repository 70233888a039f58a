#include "ziggurat.hpp"

namespace wallfollow {
namespace {

// Marsaglia and Tsang's set-up for 128 layers of equal area kV.
ZigguratLayers MakeZiggurat() {
  constexpr double kM = 2147483648.0;  // 2^31: draws are signed 32-bit
  constexpr double kV = 9.91256303526217e-3;
  ZigguratLayers z{};
  double d = 3.442619855899, t = d;
  const double q = kV / std::exp(-0.5 * d * d);
  z.k[0] = static_cast<std::uint32_t>(d / q * kM);
  z.k[1] = 0;
  z.w[0] = q / kM;
  z.w[127] = d / kM;
  z.f[0] = 1.0;
  z.f[127] = std::exp(-0.5 * d * d);
  for (int i = 126; i >= 1; --i) {
    d = std::sqrt(-2.0 * std::log(kV / d + std::exp(-0.5 * d * d)));
    z.k[static_cast<size_t>(i) + 1] = static_cast<std::uint32_t>(d / t * kM);
    t = d;
    z.f[static_cast<size_t>(i)] = std::exp(-0.5 * d * d);
    z.w[static_cast<size_t>(i)] = d / kM;
  }
  return z;
}

}  // namespace

const ZigguratLayers& Ziggurat() {
  static const ZigguratLayers layers = MakeZiggurat();
  return layers;
}

}  // namespace wallfollow
