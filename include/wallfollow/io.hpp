#pragma once

#include <string>

namespace wallfollow {

// Writes `content` to `path` through a temporary file in the same directory and a rename, so
// readers never see a partial file. Throws InputError if the directory is not writable.
void WriteFileAtomic(const std::string& path, const std::string& content);

// Reads a whole file. Throws InputError if it cannot be opened.
std::string ReadFile(const std::string& path);

// Formats a double so that it parses back to the same bits.
std::string FormatDouble(double v);

}  // namespace wallfollow
