#include <wallfollow/error.hpp>

namespace wallfollow {

InputError::InputError(const std::string& where, const std::string& expectation)
    : std::runtime_error(where + ": " + expectation), where_(where) {}

InputError::InputError(const std::string& file, int line, const std::string& expectation)
    : InputError(line > 0 ? file + ":" + std::to_string(line) : file, expectation) {}

OutputError::OutputError(const std::string& path, const std::string& reason)
    : std::runtime_error(path + ": cannot write (" + reason + ")"), path_(path), reason_(reason) {}

}  // namespace wallfollow
