// Fuzz target: Q-tables as CSV and as NPY.
#include <cstdint>
#include <string>
#include <wallfollow/error.hpp>
#include <wallfollow/qtable.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wallfollow;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)ParseQTableCsv(bytes, "fuzz.csv", ActionSet{});
  } catch (const InputError&) {
  }
  try {
    (void)ParseQTableNpy(bytes, "fuzz.npy");
  } catch (const InputError&) {
  }
  return 0;
}
