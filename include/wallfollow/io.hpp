#pragma once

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

// Reads a whole regular file of at most 1 GiB. Throws InputError naming the resolved path and the
// reason otherwise (missing, a folder, a device or pipe, too large, unreadable).
std::string ReadFile(const std::string& path);

// Creates `path` and its parents if missing. Throws InputError naming it otherwise.
void CreateFolder(const std::string& path);

// Formats a double as the shortest text that parses back to the same bits ("0.2", "1e+300").
std::string FormatDouble(double v);

}  // namespace wallfollow
