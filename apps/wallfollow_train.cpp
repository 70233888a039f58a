// wallfollow-train: trains a wall-following Q-table on a map and writes the run's folder.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <wallfollow/config.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/trainer.hpp>
#include <wallfollow/wall_index.hpp>

#include "cli.hpp"

namespace wf = wallfollow;

namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop.store(true); }

constexpr const char* kUsage = R"(Usage: wallfollow-train [options]
Trains a tabular Q-learning wall follower (the report's Algorithm 1) and writes to --out:
qtable.csv, qtable.npy, episodes.csv, summary.json and config.yaml.

Options:
  --map F            map file (wallfollow YAML or ROS map_server YAML) [maps/largemaze.yaml]
  --config F         YAML configuration (sections train, env, world, lidar, perception, reward, actions)
  --seed N           master seed; fixes every random draw [1]
  --max-episodes N   cap on episodes [3000]
  --spawn MODE       origin | starts | random [random]
  --init-qtable F    start from this Q-table (.csv or .npy) instead of zeros
  --out DIR          output folder [results/train]
  --set KEY=VALUE    override one configuration field (repeatable), e.g. --set train.alpha=0.3
  --quiet            no progress on stderr
  --list-keys        print every configuration key with its units
  --help, --version
Exit status: 0 trained (converged or not), 2 bad input, 130 interrupted.
)";

std::string EpisodesCsv(const wf::TrainResult& r) {
  std::string out = "episode,epsilon,return,steps,outcome,max_streak,start_x,start_y,start_yaw\n";
  for (const auto& e : r.episodes) {
    out += std::to_string(e.episode) + "," + wf::FormatDouble(e.epsilon) + "," +
           wf::FormatDouble(e.episode_return) + "," + std::to_string(e.steps) + "," +
           wf::OutcomeName(e.outcome) + "," + std::to_string(e.max_streak) + "," +
           wf::FormatDouble(e.start.x) + "," + wf::FormatDouble(e.start.y) + "," +
           wf::FormatDouble(e.start.yaw) + "\n";
  }
  return out;
}

// Prints a one-line progress report at most a few times a second, when stderr is a terminal.
class Progress : public wf::TrainHooks {
 public:
  void OnEpisode(const wf::EpisodeRecord& r, const wf::QTable&) override {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    std::fprintf(stderr, "\repisode %5d  epsilon %.3f  return %10.0f  steps %6d  %-9s", r.episode,
                 r.epsilon, r.episode_return, r.steps, wf::OutcomeName(r.outcome));
  }

 private:
  std::chrono::steady_clock::time_point last_{};
};

int Run(int argc, char** argv) {
  std::string map_path = "maps/largemaze.yaml", config_path, out_dir = "results/train", init_path;
  std::vector<std::string> sets;
  bool quiet = false;
  wf::Config config;
  long long seed = -1, max_episodes = -1;
  std::string spawn;

  const option options[] = {{"map", required_argument, nullptr, 'm'},
                            {"config", required_argument, nullptr, 'c'},
                            {"seed", required_argument, nullptr, 's'},
                            {"max-episodes", required_argument, nullptr, 'e'},
                            {"spawn", required_argument, nullptr, 'p'},
                            {"init-qtable", required_argument, nullptr, 'i'},
                            {"out", required_argument, nullptr, 'o'},
                            {"set", required_argument, nullptr, 'S'},
                            {"quiet", no_argument, nullptr, 'q'},
                            {"list-keys", no_argument, nullptr, 'k'},
                            {"help", no_argument, nullptr, 'h'},
                            {"version", no_argument, nullptr, 'V'},
                            {nullptr, 0, nullptr, 0}};
  opterr = 0;
  int opt;
  while ((opt = getopt_long(argc, argv, "", options, nullptr)) != -1) {
    switch (opt) {
      case 'm':
        map_path = optarg;
        break;
      case 'c':
        config_path = optarg;
        break;
      case 's':
        seed = wf::cli::ParseInteger("--seed", optarg, 0, INT64_MAX);
        break;
      case 'e':
        max_episodes = wf::cli::ParseInteger("--max-episodes", optarg, 1, 100000000);
        break;
      case 'p':
        spawn = optarg;
        break;
      case 'i':
        init_path = optarg;
        break;
      case 'o':
        out_dir = optarg;
        break;
      case 'S':
        sets.emplace_back(optarg);
        break;
      case 'q':
        quiet = true;
        break;
      case 'k':
        for (const auto& f : wf::ConfigFields())
          std::printf("%-32s %s\n", f.key.c_str(), f.units.c_str());
        return 0;
      case 'h':
        std::fputs(kUsage, stdout);
        return 0;
      case 'V':
        std::printf("wallfollow-train %s\n", WALLFOLLOW_VERSION);
        return 0;
      default:
        throw wf::InputError(
            wf::cli::RejectedOption(argv, optind),
            opt == ':' ? "missing value" : "unknown option or missing value (see --help)");
    }
  }
  if (optind < argc) throw wf::InputError(argv[optind], "unexpected argument (see --help)");

  // Precedence: defaults < --config < --seed/--max-episodes/--spawn < --set.
  if (!config_path.empty()) wf::LoadConfigFile(config, config_path);
  if (seed >= 0) config.train.seed = static_cast<std::uint64_t>(seed);
  if (max_episodes > 0) config.train.max_episodes = static_cast<int>(max_episodes);
  if (!spawn.empty()) wf::SetConfigValue(config, "env.spawn", spawn, "--spawn");
  for (const auto& s : sets) wf::ApplySetting(config, s);
  wf::ValidateConfig(config);

  const wf::Map map = wf::LoadMap(wf::cli::ResolveMapPath(map_path));
  const wf::QTable initial = init_path.empty() ? wf::QTable{} : wf::LoadQTable(init_path);
  const wf::WallIndex index(map);
  wf::Env env(index, config.env);

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw wf::InputError(out_dir, "a folder that can be created (" + ec.message() + ")");

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  Progress progress;
  const bool show = !quiet && isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  const wf::TrainResult result =
      wf::Train(env, config.train, initial, show ? &progress : nullptr, &g_stop);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (show) std::fputc('\n', stderr);

  const std::filesystem::path out(out_dir);
  wf::SaveQTable(result.q, config.env.actions, (out / "qtable.csv").string());
  wf::SaveQTable(result.q, config.env.actions, (out / "qtable.npy").string());
  wf::WriteFileAtomic((out / "episodes.csv").string(), EpisodesCsv(result));
  wf::WriteFileAtomic((out / "config.yaml").string(), wf::ConfigToYaml(config));
  nlohmann::json summary = {
      {"converged", result.converged},
      {"converged_episode", result.converged_episode},
      {"episodes", result.episodes.size()},
      {"total_steps", result.total_steps},
      {"wall_time_s", wall},
      {"steps_per_s", wall > 0 ? static_cast<double>(result.total_steps) / wall : 0.0},
      {"seed", config.train.seed},
      {"map", map.source},
      {"spawn", wf::SpawnModeName(config.env.spawn)},
      {"interrupted", result.interrupted},
      {"version", WALLFOLLOW_VERSION},
  };
  wf::WriteFileAtomic((out / "summary.json").string(), summary.dump(2) + "\n");
  std::printf("%s after %zu episodes (%lld steps, %.3f s, %.0f steps/s); wrote %s/\n",
              result.converged ? "converged" : "not converged", result.episodes.size(),
              static_cast<long long>(result.total_steps), wall,
              wall > 0 ? static_cast<double>(result.total_steps) / wall : 0.0, out_dir.c_str());
  return result.interrupted ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const wf::InputError& e) {
    std::fprintf(stderr, "wallfollow-train: %s\n", e.what());
    return wf::cli::kExitInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wallfollow-train: internal error: %s\n", e.what());
    return 1;
  }
}
