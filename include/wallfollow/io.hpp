#pragma once

#include <cstdint>
#include <string>
#include <wallfollow/error.hpp>

namespace wallfollow {

// Writes `content` to `path` through a temporary file in the same directory and a rename, so
// readers never see a partial file. A symlink is kept and its target replaced; an existing
// device or FIFO (/dev/stdout, /dev/null) is written in place, never replaced by a regular file.
// Throws OutputError if the file cannot be written.
void WriteFileAtomic(const std::string& path, const std::string& content);

// `e` naming the file that a file of the staging folder `stage` stands for in `out`, the folder
// the user named (a staging folder is ours: "out/.staging-12/qtable.npy: File too large" names
// a path nobody can look at); `e` itself if it names no path under `stage`.
OutputError ForFinalPath(const OutputError& e, const std::string& stage, const std::string& out);

// A file a signal handler removes before the program ends (RemovePendingFiles): the temporary
// WriteFileAtomic is writing, an output folder's lock file. Registered for the object's life; at
// most kPendingFiles at once of paths shorter than kPendingPathBytes (others are not tracked).
class PendingFile {
 public:
  explicit PendingFile(const std::string& path);
  ~PendingFile();  // unregisters it; the file stays
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;

 private:
  int slot_ = -1;
};
constexpr int kPendingFiles = 64;
constexpr int kPendingPathBytes = 4096;

// Unlinks every registered PendingFile. Async-signal-safe: for a handler that ends the program
// with _exit, so that an interrupted write leaves no temporary behind.
void RemovePendingFiles();

// The largest files read: a text file (YAML, JSON, CSV: yaml-cpp held about 60 bytes per byte, a
// 15 MB configuration of a million keys took 970 MB and 8 s, a 9 MB map of 200,000 walls 960 MB;
// the shipped maps and a run's files are below 100 kB), and a map image or a run's episodes.csv
// (a 16384 x 16384 raster of 256 MB and its header; read whole beside its decoded levels).
constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{4} << 20;      // 4 MiB
constexpr std::uintmax_t kMaxBinaryFileBytes = std::uintmax_t{512} << 20;  // 512 MiB

// Reads a whole regular file of at most `max_bytes`. Throws InputError naming the resolved path
// and the reason otherwise (missing, a folder, a device or pipe, too large, unreadable).
std::string ReadFile(const std::string& path, std::uintmax_t max_bytes = kMaxTextFileBytes);

// Creates `path` and its parents if missing. Throws InputError naming it otherwise.
void CreateFolder(const std::string& path);

// Formats a double as the shortest text that parses back to the same bits ("0.2", "1e+300").
std::string FormatDouble(double v);

}  // namespace wallfollow
