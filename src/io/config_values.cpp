#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <wallfollow/config.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/text.hpp>

#include "config_schema.hpp"

// Values in their text form: --set KEY=VALUE, a YAML scalar, --list-keys.
namespace wallfollow {
namespace schema {
namespace {

void CheckRange(double v, Range range, const std::string& where, const std::string& key) {
  const char* expected = nullptr;
  if (range == Range::kPositive && !(v > 0)) expected = "a positive value";
  if (range == Range::kNonNegative && !(v >= 0)) expected = "a non-negative value";
  if (range == Range::kProbability && !(v >= 0 && v <= 1)) expected = "a value in [0, 1]";
  if (expected != nullptr) {
    throw InputError(where, key + ": expected " + expected + ", got " + FormatDouble(v));
  }
}

// Writes one parsed value through its typed reference.
struct Setter {
  Config& config;
  const std::string& key;
  const std::string& value;
  const std::string& where;

  void operator()(const Ref<double>& r) const {
    const double v = ParseFinite(value, where, key);
    CheckRange(v, r.range, where, key);
    r.get(config) = v;
  }
  void operator()(const Ref<int>& r) const {
    const std::optional<std::int64_t> v = ParseInteger(value, -1000000000, 1000000000);
    if (!v) {
      // An integer beyond the range was "expected an integer" (of 9223372036854775807).
      const std::string t = Trim(value);
      const bool integer = ParseDecimal(t) && t.find_first_of(".eE") == std::string::npos;
      throw InputError(where, key + ": expected an integer" +
                                  (integer ? " from -1000000000 to 1000000000" : "") + ", got '" +
                                  value + "'");
    }
    CheckRange(static_cast<double>(*v), r.range, where, key);
    r.get(config) = static_cast<int>(*v);
  }
  void operator()(const Ref<std::uint64_t>& r) const {
    const std::optional<std::uint64_t> v = ParseUnsigned(value);
    if (!v) {
      throw InputError(where, key + ": expected a non-negative integer, got '" + value + "'");
    }
    r.get(config) = *v;
  }
  void operator()(const Ref<Triple>& r) const {
    std::string list = value;
    if (!list.empty() && list.front() == '[' && list.back() == ']') {
      list = list.substr(1, list.size() - 2);
    }
    std::vector<double> v;
    for (const std::string& item : Split(list, ',', EmptyItems::kKeep))
      v.push_back(ParseFinite(Trim(item), where, key));
    if (v.size() != 3) {
      throw InputError(where,
                       key + ": expected three comma-separated numbers, got '" + value + "'");
    }
    r.get(config) = {v[0], v[1], v[2]};
  }
  void operator()(const Ref<std::string>& r) const { r.get(config) = value; }
  void operator()(const Choice& c) const {
    try {
      c.set(config, value);
    } catch (const InputError& e) {
      throw InputError(where, key + ": expected " + c.expected + ", got '" + value + "'");
    }
  }
};

// The text form of one value.
struct Getter {
  Config& config;
  std::string operator()(const Ref<double>& r) const { return FormatDouble(r.get(config)); }
  std::string operator()(const Ref<int>& r) const { return std::to_string(r.get(config)); }
  std::string operator()(const Ref<std::uint64_t>& r) const {
    return std::to_string(r.get(config));
  }
  std::string operator()(const Ref<Triple>& r) const {
    const Triple& t = r.get(config);
    return "[" + FormatDouble(t[0]) + ", " + FormatDouble(t[1]) + ", " + FormatDouble(t[2]) + "]";
  }
  std::string operator()(const Ref<std::string>& r) const {
    return r.get(config).empty() ? "\"\"" : r.get(config);
  }
  std::string operator()(const Choice& c) const { return c.get(config); }
};

}  // namespace

std::string FieldText(const Config& config, const Row& row) {
  Config copy = config;
  return std::visit(Getter{copy}, row.target);
}

void SetField(Config& config, const Row& row, const std::string& value, const std::string& where) {
  const std::string key = row.key;
  std::visit(Setter{config, key, value, where}, row.target);
}

}  // namespace schema

namespace {

// ", did you mean 'train.alpha'?" for a key within a few edits of a known one, else "".
std::string ClosestKeyHint(const std::string& key) {
  const schema::Row* best = nullptr;
  size_t best_d = 4;  // more edits than this is not a typo
  for (const schema::Row& r : schema::Rows()) {
    const size_t d = EditDistance(key, r.key);
    if (d < best_d) {
      best_d = d;
      best = &r;
    }
  }
  return best == nullptr ? "" : std::string(", did you mean '") + best->key + "'?";
}

}  // namespace

std::vector<ConfigField> ConfigFields() {
  Config c;
  std::vector<ConfigField> out;
  for (const schema::Row& r : schema::Rows()) {
    out.push_back({r.key, r.units, schema::FieldText(c, r)});
  }
  return out;
}

void SetConfigValue(Config& config, const std::string& key, const std::string& raw,
                    const std::string& where) {
  const schema::Row* row = schema::FindRow(key);
  if (row == nullptr) {
    throw InputError(where, "unknown key '" + key + "'" + ClosestKeyHint(key) +
                                " (wallfollow-train --list-keys lists them)");
  }
  schema::SetField(config, *row, Trim(raw), where);
}

std::string GetConfigValue(const Config& config, const std::string& key) {
  const schema::Row* row = schema::FindRow(key);
  if (row == nullptr) throw InputError(key, "a configuration key");
  return schema::FieldText(config, *row);
}

void ApplySetting(Config& config, const std::string& assignment, const std::string& where) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(where, "expected key=value, got '" + assignment + "'");
  }
  SetConfigValue(config, Trim(assignment.substr(0, eq)), assignment.substr(eq + 1), where);
}

}  // namespace wallfollow
