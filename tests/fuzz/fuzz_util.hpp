// Shared by the fuzz targets: scratch files for parsers that read paths. Private to tests/fuzz.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace wallfollow::fuzz {

// A per-process scratch folder (in /dev/shm when there is one), reused by every input.
inline std::filesystem::path Scratch() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base =
        std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    auto d = base / ("wallfollow-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string WriteScratch(const std::string& name, const std::string& bytes) {
  const auto path = Scratch() / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

// Splits an input at the first "\n---8<---\n" into two parts (the second may be empty).
inline std::pair<std::string, std::string> SplitInput(const std::uint8_t* data, size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const std::string mark = "\n---8<---\n";
  const size_t at = all.find(mark);
  if (at == std::string::npos) return {all, ""};
  return {all.substr(0, at), all.substr(at + mark.size())};
}

}  // namespace wallfollow::fuzz
