#include <cstdio>
#include <wallfollow/spaces.hpp>

namespace wallfollow {
namespace {

constexpr const char* kBinNames[] = {"Close", "Good", "Far"};
constexpr const char* kOrientationNames[] = {"left_biased", "aligned", "right_biased"};

}  // namespace

std::string StateName(int state) {
  const StateBins b = BinsOf(state);
  return std::string(kBinNames[static_cast<int>(b.front)]) + "/" +
         kBinNames[static_cast<int>(b.front_right)] + "/" + kBinNames[static_cast<int>(b.right)] +
         "/" + kOrientationNames[static_cast<int>(b.orientation)];
}

std::string ActionName(const ActionSet& actions, int action) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "v%.3g_w%+.3f", actions.v(action), actions.w(action));
  return buf;
}

}  // namespace wallfollow
