#include <algorithm>
#include <cmath>
#include <wallfollow/figures.hpp>

namespace wallfollow {
namespace {

constexpr double kVisitCell = 0.1;  // meters, the finest heatmap cell

}  // namespace

VisitGrid::VisitGrid(const Map& map, int target_cells) {
  const double w = std::max(map.upper.x - map.lower.x, 1e-3);
  const double h = std::max(map.upper.y - map.lower.y, 1e-3);
  // About the robot's size, but no more than target_cells along the longer side.
  const double cell = std::max(kVisitCell, std::max(w, h) / std::max(target_cells, 1));
  inv_cell_ = 1.0 / cell;
  origin_ = map.lower;
  cols_ = std::max(1, static_cast<int>(std::ceil(w / cell)));
  rows_ = std::max(1, static_cast<int>(std::ceil(h / cell)));
  counts_.assign(static_cast<size_t>(cols_) * rows_, 0);
}

FigureRecorder::FigureRecorder(const Map& map, int snapshot_every)
    : grid_(map), every_(std::max(1, snapshot_every)) {}

QSnapshot FigureRecorder::Snapshot(int episode, const QTable& q) const {
  QSnapshot s;
  s.episode = episode;
  for (int k = 0; k < kNumStates; ++k) s.greedy[k] = visited_[k] ? q.Greedy(k) : -1;
  return s;
}

void FigureRecorder::OnEpisode(const EpisodeRecord& record, const QTable& q) {
  if (record.episode % every_ == 0) snapshots_.push_back(Snapshot(record.episode, q));
}

void FigureRecorder::Finish(int last_episode, const QTable& q, int kept_episode) {
  if (kept_episode >= 0) {
    // The kept table is not the last episode's: labelling it so would misdate it.
    snapshots_.push_back(Snapshot(kept_episode, q));
    snapshots_.back().kept = true;
  } else if (snapshots_.empty() || snapshots_.back().episode != last_episode) {
    snapshots_.push_back(Snapshot(last_episode, q));
  }
}

}  // namespace wallfollow
