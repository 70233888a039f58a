#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>

namespace wallfollow {
namespace {

// The registered paths: a slot is free (0), being filled (1) or holds a path (2).
std::atomic<int> pending_state[kPendingFiles];
char pending_path[kPendingFiles][kPendingPathBytes];

}  // namespace

PendingFile::PendingFile(const std::string& path) {
  if (path.size() + 1 > static_cast<size_t>(kPendingPathBytes)) return;
  for (int k = 0; k < kPendingFiles; ++k) {
    int expected = 0;
    if (!pending_state[k].compare_exchange_strong(expected, 1)) continue;
    std::memcpy(pending_path[k], path.c_str(), path.size() + 1);
    pending_state[k].store(2);
    slot_ = k;
    return;
  }
}

PendingFile::~PendingFile() {
  if (slot_ >= 0) pending_state[slot_].store(0);
}

void RemovePendingFiles() {
  for (int k = 0; k < kPendingFiles; ++k) {
    if (pending_state[k].load() == 2) ::unlink(pending_path[k]);
  }
}

namespace {

// Writes `content` into an existing non-regular file (a device such as /dev/stdout or /dev/null, a
// FIFO): there is nothing to replace atomically, and replacing it would destroy it.
void WriteInPlace(const std::string& path, const std::string& content) {
  // Non-blocking open: a FIFO nobody reads would otherwise wait for a reader for ever.
  const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw OutputError(path, errno == ENXIO ? std::string("a pipe that nobody reads")
                                           : std::string(std::strerror(errno)));
  }
  // Written blocking from here on (a slow reader of a pipe is waited for).
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = errno;
      ::close(fd);
      throw OutputError(path, std::strerror(error));
    }
    done += static_cast<size_t>(n);
  }
  ::close(fd);
}

}  // namespace

void WriteFileAtomic(const std::string& requested, const std::string& content) {
  std::error_code ec;
  // A device or pipe, also through a link the kernel resolves but a path walk cannot
  // (/dev/stdout -> /proc/self/fd/1 -> "pipe:[...]").
  const auto resolved = std::filesystem::status(requested, ec);
  if (std::filesystem::exists(resolved) && !std::filesystem::is_regular_file(resolved) &&
      !std::filesystem::is_directory(resolved)) {
    WriteInPlace(requested, content);
    return;
  }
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
  const PendingFile pending(tmp);  // removed if a signal ends the program mid-write
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(requested, std::strerror(errno));
    errno = 0;
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      // EFBIG: beyond the file-size limit (ulimit -f); ENOSPC: a full disk.
      const int error = errno;
      std::remove(tmp.c_str());
      throw OutputError(requested,
                        error != 0 ? std::strerror(error) : "the disk is full or the write failed");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw OutputError(requested, ec.message());
  }
}

namespace {
// "512 MiB (536870912 bytes)": a size just above a limit of whole MiB is seen to be above it.
std::string Bytes(std::uintmax_t bytes) {
  return std::to_string(bytes >> 20) + " MiB (" + std::to_string(bytes) + " bytes)";
}
}  // namespace

std::string ReadFile(const std::string& path, std::uintmax_t max_bytes) {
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
  if (!ec && size > max_bytes) {
    throw InputError(path, "a file of at most " + Bytes(max_bytes) + ", but it has " +
                               std::to_string(size) + " bytes");
  }
  // Non-blocking, and checked again on what was opened: a file swapped for a FIFO after the
  // checks above would block the open, or the reads, for ever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    throw InputError(path, "a readable file (" + absolute + ": " + std::strerror(errno) + ")");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path, "a regular file, but " + absolute + " is not one");
  }
  // Read to the end, but never past the cap: a file that grows while it is read (a log being
  // appended to) would otherwise be read without bound.
  std::string text;
  // Its size up front: grown by appending, the string held up to twice the file.
  text.reserve(static_cast<size_t>(std::min<std::uintmax_t>(st.st_size, max_bytes) + 1));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw InputError(path, "a readable file (" + absolute + ": " + std::strerror(error) + ")");
    }
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (text.size() > max_bytes) {
      ::close(fd);
      throw InputError(path, "a file of at most " + Bytes(max_bytes) +
                                 ", but it grew beyond that while it was read");
    }
  }
  ::close(fd);
  return text;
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

OutputError ForFinalPath(const OutputError& e, const std::string& stage, const std::string& out) {
  const std::string prefix = (std::filesystem::path(stage) / "").string();
  if (e.path().rfind(prefix, 0) != 0) return e;
  return OutputError((std::filesystem::path(out) / e.path().substr(prefix.size())).string(),
                     e.reason());
}

}  // namespace wallfollow
