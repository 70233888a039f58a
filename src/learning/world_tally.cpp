#include <cmath>
#include <cstdio>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/world_tally.hpp>

namespace wallfollow {

std::vector<WorldTally> TallyWorlds(const TrainingWorlds& worlds,
                                    const std::vector<EpisodeRecord>& episodes) {
  std::vector<WorldTally> out;
  const int maps = static_cast<int>(worlds.maps.size());
  for (int k = 0; k < maps; ++k) {
    WorldTally t;
    t.name = worlds.maps.map(static_cast<size_t>(k)).name;
    t.first_world = k;
    t.end_world = k + 1;
    out.push_back(t);
  }
  if (worlds.generated.size() > 0) {
    WorldTally t;
    t.name = "generated courses";
    t.generated = true;
    t.first_world = maps;
    t.end_world = maps + static_cast<int>(worlds.generated.size());
    out.push_back(t);
  }
  const size_t half = episodes.size() / 2;
  for (size_t e = 0; e < episodes.size(); ++e) {
    const EpisodeRecord& r = episodes[e];
    for (WorldTally& t : out) {
      if (!t.Covers(r.world)) continue;
      const bool collided = r.outcome == Outcome::kCollision;
      ++t.episodes;
      t.collisions += collided ? 1 : 0;
      t.mean_return += r.episode_return;
      if (e >= half) {
        ++t.late_episodes;
        t.late_collisions += collided ? 1 : 0;
      }
    }
  }
  for (WorldTally& t : out) {
    if (t.episodes > 0) t.mean_return /= t.episodes;
  }
  return out;
}

void ScoreMapTasks(std::vector<WorldTally>& tallies, const TrainingWorlds& worlds,
                   const EnvConfig& config, const QTable& q) {
  // One pass over every map's tasks, on the indices training built; results come map by map.
  const auto results = EvaluateSuite(worlds.maps, config, GreedyController(q, config.actions));
  size_t next = 0;
  for (WorldTally& t : tallies) {
    if (t.generated) continue;
    t.tasks_total =
        static_cast<int>(worlds.maps.map(static_cast<size_t>(t.first_world)).tasks.size());
    t.tasks_passed = 0;
    for (int k = 0; k < t.tasks_total && next < results.size(); ++k) {
      t.tasks_passed += results[next++].success ? 1 : 0;
    }
  }
}

std::vector<std::string> DescribeWorlds(const std::vector<WorldTally>& tallies) {
  std::vector<std::string> lines;
  const auto percent = [](int n, int of) {
    return of > 0 ? static_cast<int>(std::lround(100.0 * n / of)) : 0;
  };
  for (const WorldTally& t : tallies) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%s: %d episodes, %d%% collided (%d%% in the second half), mean return %.0f",
                  t.name.c_str(), t.episodes, percent(t.collisions, t.episodes),
                  percent(t.late_collisions, t.late_episodes), t.mean_return);
    std::string s = line;
    if (t.tasks_total > 0) {
      s += "; the kept table passes " + std::to_string(t.tasks_passed) + "/" +
           std::to_string(t.tasks_total) + " of its tasks";
    }
    lines.push_back(s);
  }
  return lines;
}

}  // namespace wallfollow
