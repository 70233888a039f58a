#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>

namespace wallfollow {
namespace {
constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{1} << 30;  // 1 GiB
}  // namespace

namespace {

// Writes `content` into an existing non-regular file (a device such as /dev/stdout or /dev/null, a
// FIFO): there is nothing to replace atomically, and replacing it would destroy it.
void WriteInPlace(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw OutputError(path, std::strerror(errno));
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.flush();
  if (!out) throw OutputError(path, "the write failed (a full device?)");
}

}  // namespace

void WriteFileAtomic(const std::string& requested, const std::string& content) {
  std::error_code ec;
  // A symlink stays a symlink: its target is what gets replaced.
  std::string path = requested;
  if (std::filesystem::is_symlink(requested, ec)) {
    // Followed link by link: weakly_canonical gives a dangling link back unresolved, and the
    // rename would then replace the link with a file.
    std::filesystem::path p = requested;
    for (int hops = 0; std::filesystem::is_symlink(p, ec); ++hops) {
      const auto target = std::filesystem::read_symlink(p, ec);
      if (ec || hops == 40) {
        throw OutputError(requested, "a symlink that resolves (" +
                                         (ec ? ec.message() : std::string("a loop")) + ")");
      }
      p = target.is_absolute() ? target : p.parent_path() / target;
    }
    path = p.string();
  }
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status)) throw OutputError(requested, "a file, not a folder");
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    WriteInPlace(path, content);
    return;
  }
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(requested, std::strerror(errno));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw OutputError(requested, "the disk is full or the write failed");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw OutputError(requested, ec.message());
  }
}

std::string ReadFile(const std::string& path) {
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(path, ec).lexically_normal().string();
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "a file, but " + absolute + " is a folder");
  }
  // Devices, pipes and huge files are refused before reading (/dev/zero would never end).
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, "a regular file, but " + absolute + " is not one");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxInputBytes) {
    throw InputError(path, "a file of at most " + std::to_string(kMaxInputBytes >> 20) +
                               " MiB, but it has " + std::to_string(size >> 20) + " MiB");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path, "a readable file (" + absolute + ": " + std::strerror(errno) + ")");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string FormatDouble(double v) {
  // The shortest text that parses back to the same bits.
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void CreateFolder(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (!ec) return;
  // A path the user gave that cannot be a folder is bad input; a machine that cannot create it
  // (a full or read-only disk, a file in the way) is a failure.
  const int code = ec.value();
  if (code == ENAMETOOLONG || code == ELOOP || code == EACCES || code == EPERM) {
    const std::string shown = path.size() > 160
                                  ? path.substr(0, 80) + "..." + path.substr(path.size() - 80) +
                                        " (" + std::to_string(path.size()) + " characters)"
                                  : path;
    throw InputError(shown, "a folder that can be created (" + ec.message() + ")");
  }
  throw OutputError(path, "creating the folder: " + ec.message());
}

}  // namespace wallfollow
