// Small getopt_long helpers shared by the command-line programs (private to apps/).
#pragma once

#include <getopt.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow::cli {

constexpr int kExitFailure = 1;     // an output that could not be written, or a bug
constexpr int kExitInputError = 2;  // bad input

inline long long ParseInteger(const char* flag, const std::string& text, long long lo,
                              long long hi) {
  const std::optional<std::int64_t> v = wallfollow::ParseInteger(text, lo, hi);
  if (!v) {
    throw InputError(flag, "expected an integer in [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "], got '" + text + "'");
  }
  return *v;
}

// A seed: any 64-bit unsigned integer, as train.seed and the Python bindings take.
inline std::uint64_t ParseSeed(const char* flag, const std::string& text) {
  const std::optional<std::uint64_t> v = wallfollow::ParseUnsigned(text);
  if (!v) {
    throw InputError(flag, "expected an integer in [0, 18446744073709551615], got '" + text + "'");
  }
  return *v;
}

inline std::vector<double> ParseNumbers(const char* flag, const std::string& text, size_t n,
                                        const char* shape) {
  std::vector<double> out;
  std::istringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::optional<double> v = ParseDecimal(item);
    if (!v) throw InputError(flag, std::string("expected ") + shape + ", got '" + text + "'");
    out.push_back(*v);
  }
  if (out.size() != n)
    throw InputError(flag, std::string("expected ") + shape + ", got '" + text + "'");
  return out;
}

// The option that getopt_long rejected, for the error line.
inline std::string RejectedOption(char** argv, int opt_index) {
  return opt_index > 0 ? argv[opt_index - 1] : "?";
}

// " (did you mean --seed?)" for an option close to one of `names` (within two edits, or a prefix
// of one), else "".
inline std::string DidYouMean(const std::string& option, const std::vector<std::string>& names) {
  std::string name = option.rfind("--", 0) == 0 ? option.substr(2) : option;
  name = name.substr(0, name.find('='));
  // An ambiguous abbreviation (--se): every option it begins.
  std::string starts;
  int count = 0;
  for (const std::string& n : names) {
    if (!name.empty() && n.rfind(name, 0) == 0) {
      starts += (count++ == 0 ? "--" : " or --") + n;
    }
  }
  if (count > 1) return " (options are not abbreviated: did you mean " + starts + "?)";
  std::string best;
  size_t best_distance = 3;
  for (const std::string& n : names) {
    const size_t d = n.rfind(name, 0) == 0 && !name.empty() ? 1 : EditDistance(name, n);
    if (d < best_distance) {
      best = n;
      best_distance = d;
    }
  }
  return best.empty() ? "" : " (did you mean --" + best + "?)";
}

// Handles what every program's option loop shares: --help (opt 'h') and --version (opt 'V')
// print and return; anything else getopt_long rejected throws an InputError naming the option,
// with the nearest of `names` if one is close.
inline void CommonOption(int opt, const char* program, const char* usage, char** argv,
                         const std::vector<std::string>& names = {}) {
  if (opt == 'h') {
    std::fputs(usage, stdout);
  } else if (opt == 'V') {
    std::printf("%s %s\n", program, WALLFOLLOW_VERSION);
  } else {
    const std::string rejected = RejectedOption(argv, optind);
    const std::string name = rejected.substr(0, rejected.find('='));
    // A known option getopt_long still rejected: a value missing at the end, or one given to a
    // flag that takes none; "did you mean --out?" for "--out" would not help.
    if (name.size() > 2 && std::find(names.begin(), names.end(), name.substr(2)) != names.end()) {
      throw InputError(name, name.size() < rejected.size()
                                 ? "takes no value, got '" + rejected + "'"
                                 : "expected a value after it (see --help)");
    }
    throw InputError(rejected,
                     "unknown option or missing value (see --help)" + DidYouMean(rejected, names));
  }
}

// Warns about yaws a person probably typed in degrees: beyond +-2 pi radians.
inline void WarnDegrees(const char* program, const std::string& where, double yaw) {
  if (std::abs(yaw) > 2 * 3.14159265358979323846) {
    std::fprintf(stderr,
                 "%s: warning: %s: yaw %g is beyond +-2 pi; yaws are radians (degrees typed? %g "
                 "degrees is %.4f rad)\n",
                 program, where.c_str(), yaw, yaw, yaw * 3.14159265358979323846 / 180);
  }
}

// The folder of the running program.
inline std::filesystem::path ProgramDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : exe.parent_path();
}

// Finds a shipped file such as "maps/largemaze.yaml": as given (relative to the working
// folder), else in the data folder beside the program: <bin>/share/wallfollow/ in a build tree,
// <bin>/../share/wallfollow/ in an installed prefix.
inline std::string ResolveMapPath(const std::string& path) {
  if (std::filesystem::exists(path) || std::filesystem::path(path).is_absolute()) return path;
  const std::filesystem::path dir = ProgramDir();
  for (const auto& base : {dir / "share" / "wallfollow", dir / ".." / "share" / "wallfollow"}) {
    const auto alt = (base / path).lexically_normal();
    if (std::filesystem::exists(alt)) return alt.string();
  }
  return path;
}

// getopt_long takes any unique prefix of a long option ("--see 5" for --seed), which a later
// option's name could make ambiguous or turn into another option: every program refuses them. Call
// right after getopt_long matched the long option `name`.
inline void RefuseAbbreviation(int argc, char** argv, const char* name) {
  // The option's own argument: the one before its value when the value was the next argument.
  const int at = optarg != nullptr && optind >= 2 && optind - 1 < argc && optarg == argv[optind - 1]
                     ? optind - 2
                     : optind - 1;
  if (at < 1 || at >= argc) return;
  const std::string given = argv[at];
  const std::string typed = given.substr(0, given.find('='));
  if (typed != std::string("--") + name) {
    throw InputError(typed,
                     std::string("options are not abbreviated: give it in full as --") + name);
  }
}

// One command-line flag: its long name, whether it takes a value, what it does with it, and
// whether it may be given more than once (--set, --map of wallfollow-train).
struct Flag {
  const char* name;
  bool takes_value;
  std::function<void(const std::string&)> apply;
  bool repeatable = false;
};

// Parses argv by `flags` with getopt_long (plus --help and --version, which print and make it
// return std::nullopt). Returns the positional arguments. Throws InputError on an unknown flag, a
// missing or empty value, or a flag with a value given twice that is not repeatable (which of
// two seeds did the user mean?).
inline std::optional<std::vector<std::string>> ParseFlags(int argc, char** argv,
                                                          const char* program, const char* usage,
                                                          const std::vector<Flag>& flags) {
  constexpr int kFirst = 1000;
  std::vector<option> options;
  for (size_t k = 0; k < flags.size(); ++k) {
    options.push_back({flags[k].name, flags[k].takes_value ? required_argument : no_argument,
                       nullptr, kFirst + static_cast<int>(k)});
  }
  options.push_back({"help", no_argument, nullptr, 'h'});
  options.push_back({"version", no_argument, nullptr, 'V'});
  options.push_back({nullptr, 0, nullptr, 0});
  opterr = 0;
  optind = 1;
  int opt;
  std::vector<std::string> names = {"help", "version"};
  for (const Flag& f : flags) names.emplace_back(f.name);
  std::vector<std::string> given;
  int index = -1;
  while ((opt = getopt_long(argc, argv, "", options.data(), &index)) != -1) {
    if (index >= 0) RefuseAbbreviation(argc, argv, options[static_cast<size_t>(index)].name);
    index = -1;
    if (opt >= kFirst) {
      const Flag& flag = flags[static_cast<size_t>(opt - kFirst)];
      const std::string value = optarg != nullptr ? optarg : "";
      const std::string name = std::string("--") + flag.name;
      // "--map --out DIR": getopt_long would take "--out" as the map.
      if (flag.takes_value && value.rfind("--", 0) == 0 && value.size() > 2) {
        throw InputError(name, "expected a value, got the option '" + value + "'");
      }
      if (flag.takes_value && Trim(value).empty()) {
        throw InputError(name, "expected a value, got an empty one ('" + value + "')");
      }
      if (flag.takes_value && !flag.repeatable) {
        if (std::find(given.begin(), given.end(), name) != given.end()) {
          throw InputError(name,
                           "given twice (once is what it takes; the second was '" + value + "')");
        }
        given.push_back(name);
      }
      flag.apply(value);
      continue;
    }
    CommonOption(opt, program, usage, argv, names);
    return std::nullopt;
  }
  std::vector<std::string> positional;
  for (int k = optind; k < argc; ++k) positional.emplace_back(argv[k]);
  return positional;
}

// `path` with its symlinks followed, also a dangling one (--log L where L is a symlink to the
// --json file not yet written): the file a write through it would create or replace.
inline std::filesystem::path WrittenPath(const std::string& path) {
  std::filesystem::path p = path;
  std::error_code ec;
  for (int hops = 0; hops < 40 && std::filesystem::is_symlink(p, ec); ++hops) {
    const auto target = std::filesystem::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  // Absolute first: weakly_canonical leaves a relative path none of whose parts exist as it is,
  // so "r.json" and "./r.json" would differ.
  const auto absolute = std::filesystem::absolute(p, ec).lexically_normal();
  const auto canonical = std::filesystem::weakly_canonical(absolute, ec);
  return ec ? absolute : canonical;
}

// Whether two paths name the same file: the same inode when both exist (a symlink, "./x" and
// "x", a hard link), else the same path once symlinks are followed.
inline bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (std::filesystem::equivalent(a, b, ec) && !ec) return true;
  return WrittenPath(a) == WrittenPath(b);
}

// A path for an error line: very long ones are shortened in the middle.
inline std::string ShortPath(const std::string& path) {
  constexpr size_t kMax = 160;
  if (path.size() <= kMax) return path;
  return path.substr(0, kMax / 2) + "..." + path.substr(path.size() - kMax / 2) + " (" +
         std::to_string(path.size()) + " characters)";
}

// Refuses, before any work, an output file that could never be written: a folder, or a path
// (a symlink's target) whose folder does not exist. Found only at the end, it cost a whole
// benchmark or evaluation.
inline void RefuseUnwritableFile(const std::string& flag, const std::string& path) {
  if (path.empty()) return;
  // "-" is standard output to most programs; a file named "-" appeared instead.
  if (path == "-") {
    throw InputError(flag, "a file name, but '-' is not standard output here (give /dev/stdout)");
  }
  const std::filesystem::path target = WrittenPath(path);
  std::error_code ec;
  if (std::filesystem::is_directory(target, ec)) {
    throw InputError(flag, "a file to write, but " + path + " is a folder");
  }
  const auto folder = target.parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder, ec)) {
    throw InputError(flag, "a file in an existing folder, but " + folder.string() +
                               " is not one (" + path + ")");
  }
  // A name longer than the folder's file system takes (ENAMETOOLONG) failed only after the work.
  const long name_max = pathconf(folder.empty() ? "." : folder.c_str(), _PC_NAME_MAX);
  const std::string name = target.filename().string();
  if (name_max > 0 && name.size() > static_cast<size_t>(name_max)) {
    throw InputError(flag, "a file name of at most " + std::to_string(name_max) + " bytes, but " +
                               ShortPath(path) + " has one of " + std::to_string(name.size()));
  }
}

// The files the maps `paths` are read from: each YAML file and a ROS map's image (an output
// onto the image, --json m.pgm, replaced the map's picture with JSON).
inline std::vector<std::string> MapFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    if (p.empty()) continue;
    files.push_back(p);
    std::string image = MapImagePath(p);
    if (!image.empty()) files.push_back(std::move(image));
  }
  return files;
}

// Refuses an output that would overwrite an input or another output (--json onto the --qtable
// destroyed the table), or that could never be written. `outputs` are (flag, path) pairs; empty
// paths are skipped.
inline void RefuseOverwritingInputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                                    const std::vector<std::string>& inputs) {
  for (const auto& [flag, out] : outputs) RefuseUnwritableFile(flag, out);
  for (size_t k = 0; k < outputs.size(); ++k) {
    const auto& [flag, out] = outputs[k];
    std::error_code ec;
    // A device (/dev/null, /dev/stdout) is written in place and may take several outputs.
    const auto status = std::filesystem::status(out, ec);
    if (out.empty() ||
        (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))) {
      continue;
    }
    for (const std::string& in : inputs) {
      if (!in.empty() && SameFile(out, in)) {
        throw InputError(flag, "a file other than the input " + in + " (it would be overwritten)");
      }
    }
    for (size_t j = 0; j < k; ++j) {
      if (!outputs[j].second.empty() && SameFile(out, outputs[j].second)) {
        throw InputError(flag, "a file other than the one " + outputs[j].first + " writes");
      }
    }
  }
}

// `text` on one line: control characters (a newline or NUL in a path or a task name the user
// gave, or in a YAML parser's message) are written as escapes, so an error stays one line.
inline std::string OneLine(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

// A filesystem error as the user sees it: the path and the reason, exit 1 when the machine failed
// (a full or read-only disk, an I/O error), exit 2 when the path given was bad (missing, no
// permission, a symlink loop, too long, not a folder).
inline int FilesystemError(const char* program, const std::filesystem::filesystem_error& e) {
  const int code = e.code().value();
  const bool runtime = code == ENOSPC || code == EDQUOT || code == EIO || code == EROFS;
  const std::string path =
      e.path1().empty() ? std::string("a path") : OneLine(ShortPath(e.path1()));
  std::fprintf(stderr, "%s: %s: %s\n", program, path.c_str(), e.code().message().c_str());
  return runtime ? kExitFailure : kExitInputError;
}

// Everything written to stdout must have reached it (> /dev/full, a closed pipe): exit 1 if not.
inline int FlushStdout(const char* program, int code) {
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    std::fprintf(stderr, "%s: stdout: the output could not be written (%s)\n", program,
                 std::strerror(errno));
    return code == 0 ? kExitFailure : code;
  }
  return code;
}

// The program's body with every exception turned into one line and its exit code.
inline int RunGuarded(const char* program, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::filesystem::filesystem_error& e) {
    return FilesystemError(program, e);
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", program, OneLine(e.what()).c_str());
    return kExitInputError;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "%s: %s\n", program, OneLine(e.what()).c_str());
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", program, OneLine(e.what()).c_str());
    return 1;
  }
}

// The program's name for the interrupt line (a signal handler may only read it).
inline char interrupted_line[128] = "interrupted\n";

// Ctrl-C and SIGTERM end a program as documented, exit 130 with one line, also where it has no
// graceful stop of its own (wallfollow-train installs one once its outputs exist). Every output
// is written by a rename, so a file is the old one or the new one.
extern "C" inline void ExitInterrupted(int) {
  RemovePendingFiles();  // the temporary being written, a held folder lock
  const ssize_t ignored = ::write(STDERR_FILENO, interrupted_line, std::strlen(interrupted_line));
  (void)ignored;
  ::_exit(130);
}

// Runs a program's body: bad input is one line on stderr and exit 2, anything else exit 1.
inline int Main(const char* program, int (*run)(int, char**), int argc, char** argv) {
  std::snprintf(interrupted_line, sizeof interrupted_line, "%s: interrupted\n", program);
  std::signal(SIGINT, ExitInterrupted);
  std::signal(SIGTERM, ExitInterrupted);
  std::signal(SIGHUP, ExitInterrupted);  // the terminal closed
  // A write beyond the file-size limit (ulimit -f) or into a closed pipe fails with EFBIG or
  // EPIPE, reported in one line, instead of killing the program mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  std::signal(SIGPIPE, SIG_IGN);
  return FlushStdout(program, [&] { return RunGuarded(program, run, argc, argv); }());
}

}  // namespace wallfollow::cli
