// The schema of a Config: one typed row per addressable key ("train.alpha"), with its units and
// the range its value must lie in. Private to src/io (the config files read and write through it).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>
#include <wallfollow/config.hpp>

namespace wallfollow::schema {

enum class Range { kAny, kPositive, kNonNegative, kProbability };

// A typed reference into a Config: how to reach the field, and the range it must lie in.
template <class T>
struct Ref {
  T& (*get)(Config&);
  Range range = Range::kAny;
};
// A named choice (an enum): its text form is read and written through these.
struct Choice {
  std::string (*get)(const Config&);
  void (*set)(Config&, const std::string&);  // throws InputError on an unknown name
  const char* expected;                      // for the error message
};
using Triple = std::array<double, 3>;
using Target =
    std::variant<Ref<double>, Ref<int>, Ref<std::uint64_t>, Ref<Triple>, Ref<std::string>, Choice>;

struct Row {
  const char* key;
  const char* units;
  Target target;
};

// A field reached from a Config through a chain of member pointers.
template <auto First, auto... Rest>
constexpr auto& Member(auto& object) {
  if constexpr (sizeof...(Rest) == 0) {
    return object.*First;
  } else {
    return Member<Rest...>(object.*First);
  }
}
template <auto... Path>
auto& At(Config& c) {
  return Member<Path...>(c);
}

// Every field, in the order of --list-keys and config.yaml. Built once.
const std::vector<Row>& Rows();

// The row of `key`, or nullptr.
const Row* FindRow(const std::string& key);

// The text form of `row`'s value in `config`, as config.yaml writes it.
std::string FieldText(const Config& config, const Row& row);

// Parses `value` (already trimmed) into `row`'s field, checking type and range. Throws InputError
// naming `where`.
void SetField(Config& config, const Row& row, const std::string& value, const std::string& where);

}  // namespace wallfollow::schema
