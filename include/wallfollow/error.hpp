#pragma once

#include <stdexcept>
#include <string>

namespace wallfollow {

// The one exception type thrown for bad input: a map, config, Q-table or flag that cannot be used.
// what() is a single line "where: what was expected", where `where` names the file and, when known,
// the line ("maps/a.yaml:12") or the field ("--set", "qtable.csv:3").
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& where, const std::string& expectation);
  InputError(const std::string& file, int line, const std::string& expectation);

  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// A file or folder that could not be written (a full disk, no permission): an environment failure
// rather than bad input. what() is one line "path: cannot write (reason)". Programs exit 1.
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& reason);

  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

}  // namespace wallfollow
