#include <algorithm>
#include <cmath>
#include <cstdio>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/text.hpp>
#include <wallfollow/world_tally.hpp>

namespace wallfollow {

std::vector<WorldTally> TallyWorlds(const TrainingWorlds& worlds,
                                    const std::vector<EpisodeRecord>& episodes) {
  std::vector<WorldTally> out;
  const int maps = static_cast<int>(worlds.maps.size());
  for (int k = 0; k < maps; ++k) {
    WorldTally t;
    const Map& map = worlds.maps.map(static_cast<size_t>(k));
    t.name = map.name;
    t.has_starts = !map.starts.empty();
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

std::vector<std::string> HintFailedTasks(const std::vector<WorldTally>& tallies,
                                         const std::vector<std::string>& map_paths,
                                         const std::string& qtable, const std::string& eval_dir,
                                         bool validated_on_maps) {
  std::vector<std::string> out;
  size_t map_index = 0;
  for (const WorldTally& t : tallies) {
    if (t.generated) continue;
    const size_t k = map_index++;
    if (t.tasks_passed >= t.tasks_total || k >= map_paths.size()) continue;
    std::string s = t.name + ": the kept table fails " +
                    std::to_string(t.tasks_total - t.tasks_passed) + " of its " +
                    std::to_string(t.tasks_total) + " tasks; wallfollow-eval --qtable " + qtable +
                    " --map " + map_paths[k] + " --out " + eval_dir + " draws its runs";
    // Choosing the table on the map's tasks is the README's next step; once taken, more seeds.
    s += validated_on_maps ? "; another --seed may pass more"
                           : "; --validate-on-map also chooses the table on them";
    out.push_back(s);
  }
  return out;
}

std::vector<std::string> WarnCollidingWorlds(const std::vector<WorldTally>& tallies) {
  std::vector<std::string> out;
  const auto late_fraction = [](const WorldTally& t) {
    return static_cast<double>(t.late_collisions) / t.late_episodes;
  };
  // Beside the generated courses, which tell what this recipe manages where starts are good; the
  // report's recipe alone collides in nearly every episode everywhere.
  const WorldTally* generated = nullptr;
  for (const WorldTally& t : tallies) {
    if (t.generated && t.late_episodes >= kCollidingEpisodes) generated = &t;
  }
  if (generated == nullptr) return out;
  for (const WorldTally& t : tallies) {
    if (t.generated || t.late_episodes < kCollidingEpisodes) continue;
    if (late_fraction(t) < kCollidingFraction ||
        late_fraction(t) - late_fraction(*generated) < kCollidingMargin) {
      continue;
    }
    // A map with starts has them already: whether they can be driven at all is what the PD
    // controller's column of wallfollow-eval says.
    const char* advice =
        t.has_starts ? "check the map's resolution and its starts (wallfollow-map --out draws "
                       "them; the pd column of wallfollow-eval says whether its tasks can be "
                       "driven)"
                     : "check the map's resolution and its spawn region (wallfollow-map), or give "
                       "it starts:";
    char line[640];
    std::snprintf(line, sizeof line,
                  "%s: %d of its %d episodes in the second half of training collided (the "
                  "generated courses: %.0f%%): the table learned little there; %s",
                  t.name.c_str(), t.late_collisions, t.late_episodes,
                  100.0 * late_fraction(*generated), advice);
    out.emplace_back(line);
  }
  return out;
}

SpawnRegion MeasureSpawnRegion(const WallIndex& index, const EnvConfig& config) {
  const Map& m = index.map();
  const double w = m.upper.x - m.lower.x, h = m.upper.y - m.lower.y;
  SpawnRegion r;
  // Beyond the index's exact margin only a distance to every wall would say (slow on big maps).
  if (!(w > 0 && h > 0) || config.spawn_clearance > index.clearance_margin()) return r;
  const double step = std::sqrt(w * h / kSpawnSamples);
  const auto cols = static_cast<int>(std::ceil(w / step)),
             rows = static_cast<int>(std::ceil(h / step));
  int spawn = 0, free = 0;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const Vec2 p{m.lower.x + (i + 0.5) * step, m.lower.y + (j + 0.5) * step};
      if (!InArea(m, p) || index.ClearanceBelow(p, config.collision_distance)) continue;
      // Exact: the clearances asked for are within the index's margin.
      const double c = index.Clearance(p);
      if (c <= config.collision_distance) continue;
      ++free;
      spawn += !index.ClearanceBelow(p, config.spawn_clearance) && c >= config.spawn_clearance;
    }
  }
  r.spawn_area = spawn * step * step;
  r.free_area = free * step * step;
  return r;
}

std::vector<std::string> WarnTinySpawnRegions(const Suite& maps, const EnvConfig& config) {
  std::vector<std::string> out;
  for (size_t k = 0; k < maps.size(); ++k) {
    const Map& m = maps.map(k);
    const bool random = config.spawn == SpawnMode::kRandom ||
                        (config.spawn == SpawnMode::kStarts && m.starts.empty());
    if (!random) continue;
    const SpawnRegion r = MeasureSpawnRegion(maps.index(k), config);
    if (r.free_area <= 0) continue;  // not measured
    if (r.spawn_area >= kTinySpawnArea && r.spawn_area >= kTinySpawnFraction * r.free_area)
      continue;
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s: episodes spawn at random %s m or more from every wall, in %.2f m^2 of its "
                  "%.1f m^2 of free space (%.0f%%): they all begin in a few spots; give the map "
                  "starts: (wallfollow-map --suggest N prints some) or lower env.spawn_clearance",
                  m.name.c_str(), FormatRounded(config.spawn_clearance).c_str(), r.spawn_area,
                  r.free_area, r.free_area > 0 ? 100.0 * r.spawn_area / r.free_area : 0.0);
    out.emplace_back(line);
  }
  return out;
}

}  // namespace wallfollow
