// Small getopt_long helpers shared by the command-line programs (private to apps/).
#pragma once

#include <getopt.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>
#include <wallfollow/error.hpp>

namespace wallfollow::cli {

constexpr int kExitInputError = 2;

inline long long ParseInteger(const char* flag, const std::string& text, long long lo,
                              long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) {
    throw InputError(flag, "expected an integer in [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "], got '" + text + "'");
  }
  return v;
}

inline std::vector<double> ParseNumbers(const char* flag, const std::string& text, size_t n,
                                        const char* shape) {
  std::vector<double> out;
  std::istringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) {
      throw InputError(flag, std::string("expected ") + shape + ", got '" + text + "'");
    }
    out.push_back(v);
  }
  if (out.size() != n)
    throw InputError(flag, std::string("expected ") + shape + ", got '" + text + "'");
  return out;
}

// The option that getopt_long rejected, for the error line.
inline std::string RejectedOption(char** argv, int opt_index) {
  return opt_index > 0 ? argv[opt_index - 1] : "?";
}

// Finds a shipped map: as given, or under the source tree's maps/ when run from elsewhere.
inline std::string ResolveMapPath(const std::string& path) {
  if (std::filesystem::exists(path)) return path;
#ifdef WALLFOLLOW_SOURCE_DIR
  const std::filesystem::path alt = std::filesystem::path(WALLFOLLOW_SOURCE_DIR) / path;
  if (std::filesystem::exists(alt)) return alt.string();
#endif
  return path;
}

// Handles what every program's option loop shares: --help (opt 'h') and --version (opt 'V')
// print and return; anything else getopt_long rejected throws an InputError naming the option.
inline void CommonOption(int opt, const char* program, const char* usage, char** argv) {
  if (opt == 'h') {
    std::fputs(usage, stdout);
  } else if (opt == 'V') {
    std::printf("%s %s\n", program, WALLFOLLOW_VERSION);
  } else {
    throw InputError(RejectedOption(argv, optind), "unknown option or missing value (see --help)");
  }
}

// Runs a program's body: bad input is one line on stderr and exit 2, anything else exit 1.
inline int Main(const char* program, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace wallfollow::cli
