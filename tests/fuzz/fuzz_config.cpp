// Fuzz target: configuration YAML, then each line as a --set value, then cross-field validation.
#include <cstdint>
#include <sstream>
#include <string>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wallfollow;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Config c;
  try {
    ParseConfigYaml(c, text, "fuzz.yaml");
    ValidateConfig(c);
    (void)ConfigToYaml(c);
  } catch (const InputError&) {
  }
  std::istringstream lines(text);
  std::string line;
  Config s;
  while (std::getline(lines, line)) {
    try {
      ApplySetting(s, line);
      ValidateConfig(s);
    } catch (const InputError&) {
    }
  }
  return 0;
}
