#include <cstdio>
#include <wallfollow/spaces.hpp>

namespace wallfollow {
namespace {

constexpr const char* kBinNames[] = {"Close", "Good", "Far"};
constexpr const char* kOrientationNames[] = {"left_biased", "aligned", "right_biased"};

}  // namespace

std::string StateName(int state) {
  const int o = state % 3, r = state / 3 % 3, fr = state / 9 % 3, f = state / 27;
  return std::string(kBinNames[f]) + "/" + kBinNames[fr] + "/" + kBinNames[r] + "/" +
         kOrientationNames[o];
}

std::string ActionName(const ActionSet& actions, int action) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "v%.3g_w%+.3f", actions.v(action), actions.w(action));
  return buf;
}

}  // namespace wallfollow
