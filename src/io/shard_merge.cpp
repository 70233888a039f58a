#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <wallfollow/error.hpp>
#include <wallfollow/run_store.hpp>
#include <wallfollow/text.hpp>

// Merging shards: the finished runs of several folders, checked to come from one sweep.
namespace wallfollow {
namespace {

std::string BatchName(const RunRecord& r) {
  return r.batch_episodes > 0 ? std::to_string(r.batch_episodes) : "(not recorded)";
}

// Whether another program holds `dir`'s folder lock (a sweep or resume still writing it).
bool BeingWritten(const std::string& dir) {
  const std::string lock = (std::filesystem::path(dir) / ".wallfollow.lock").string();
  const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

}  // namespace

std::vector<RunRecord> ReadShards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("--merge", "at least one shard folder");
  std::vector<RunRecord> records;
  std::vector<std::string> folders;
  for (const auto& dir : dirs) {
    if (!std::filesystem::is_directory(dir)) throw InputError(dir, "a shard folder");
    std::vector<std::string> runs;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.is_directory() && e.path().filename().string().rfind("run-", 0) == 0 &&
          std::filesystem::exists(e.path() / "run.json")) {
        runs.push_back(e.path().string());
      }
    }
    std::sort(runs.begin(), runs.end());
    // Merged while a sweep or resume still writes it, a shard would give a smaller sweep's
    // files without a word (a merge cannot know how many runs a shard will hold).
    if (BeingWritten(dir)) {
      throw InputError(dir,
                       "a shard no program is writing, but a wallfollow-train holds its lock "
                       "(.wallfollow.lock): merge once it has finished");
    }
    for (const auto& r : runs) {
      records.push_back(ReadRunRecord(r));
      folders.push_back(r);
    }
  }
  // Every run must come from the same sweep: the same configuration but for its seed and its
  // grid values.
  const std::string first = records.empty() ? "" : ComparableConfig(folders[0], records[0]);
  for (size_t k = 1; k < records.size(); ++k) {
    const std::string other = ComparableConfig(folders[k], records[0]);
    if (first != other) {
      throw InputError(folders[k],
                       "a run of the same sweep as " + folders[0] +
                           ", but its config.yaml differs: " + FirstDifference(other, first));
    }
  }
  // The same maps, and evaluated alike: a pooled pass rate over runs with and without --eval, or
  // over two maps, would be no sweep's result.
  for (size_t k = 1; k < records.size(); ++k) {
    if (RunMapSource(folders[k]) != RunMapSource(folders[0])) {
      throw InputError(folders[k], "a run of the same sweep as " + folders[0] +
                                       ", but it was trained on " + RunMapSource(folders[k]) +
                                       " against " + RunMapSource(folders[0]));
    }
    if (records[k].batch_episodes != records[0].batch_episodes) {
      throw InputError(folders[k], "a run of the same sweep as " + folders[0] +
                                       ", but it was trained with --batch-episodes " +
                                       BatchName(records[k]) + " against " + BatchName(records[0]));
    }
    if (records[k].eval.empty() != records[0].eval.empty()) {
      throw InputError(folders[k], "a run of the same sweep as " + folders[0] + ", but one has " +
                                       "evaluation results (--eval) and the other not");
    }
  }
  std::sort(records.begin(), records.end(),
            [](const auto& a, const auto& b) { return a.run < b.run; });
  for (size_t k = 1; k < records.size(); ++k) {
    if (records[k].run == records[k - 1].run) {
      throw InputError("--merge", "each run once, but run " + std::to_string(records[k].run) +
                                      " is in two shard folders");
    }
  }
  if (records.empty()) throw InputError("--merge", "shard folders holding run-*/run.json");
  return records;
}

std::string ComparableConfig(const std::string& run_dir, const RunRecord& as) {
  Config c;
  LoadConfigFile(c, (std::filesystem::path(run_dir) / "config.yaml").string());
  c.train.seed = 0;
  for (const auto& [key, value] : as.settings) SetConfigValue(c, key, value, "settings");
  return ConfigToYaml(c);
}

std::string FirstDifference(const std::string& a, const std::string& b) {
  const auto x = Split(a, '\n'), y = Split(b, '\n');
  std::string section;
  // Lines of a resolved config.yaml: "section:" and "  key: value  # units".
  const auto value = [](const std::string& line) {
    const size_t colon = line.find(':'), hash = line.find("  #");
    return Trim(
        line.substr(colon + 1, hash == std::string::npos ? std::string::npos : hash - colon - 1));
  };
  for (size_t k = 0; k < std::max(x.size(), y.size()); ++k) {
    const std::string u = k < x.size() ? x[k] : "", v = k < y.size() ? y[k] : "";
    if (!u.empty() && u[0] != ' ' && u[0] != '#') section = Trim(u.substr(0, u.find(':')));
    if (u == v) continue;
    const std::string key = Trim(u.substr(0, u.find(':')));
    return section + "." + key + " is " + value(u) + " against " + value(v);
  }
  return "";
}

}  // namespace wallfollow
