// Helpers shared by the tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <wallfollow/error.hpp>

namespace wallfollow::testing {

// A fresh empty directory under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "wallfollow-test-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string SourcePath(const std::string& rel) {
  return (std::filesystem::path(WALLFOLLOW_SOURCE_DIR) / rel).string();
}

// What `fn` threw as an InputError, or "" when it threw nothing.
inline std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace wallfollow::testing
