// Fuzz target: policy.json as the trainer writes it and wallfollow-eval, the ROS nodes and Python
// read it. A policy that parses is applied to the default settings, and writing it back must parse
// again to the same table (the file is an exact round trip).
#include <cstdint>
#include <cstdlib>
#include <string>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/policy.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wallfollow;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Policy policy;
  try {
    policy = ParsePolicyJson(text, "fuzz.json");
  } catch (const InputError&) {
    return 0;
  }
  Config config;
  try {
    ApplyPolicy(policy, config, {});
  } catch (const InputError&) {
    return 0;
  }
  const Policy again = ParsePolicyJson(PolicyToJson(MakePolicy(policy.q, config)), "again");
  if (again.q.values != policy.q.values) std::abort();
  return 0;
}
