// Despeckling an occupancy grid: small solid blobs and small enclosed free holes removed.
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>
#include <wallfollow/map_loader.hpp>

#include "grid_boundary.hpp"

namespace wallfollow {
namespace {

constexpr std::uint64_t kOnes = 0x0101010101010101ULL;
constexpr std::uint64_t kHighs = 0x8080808080808080ULL;

// The first index in [i, end) whose cell equals (`equal`) or differs from `value`, else `end`.
// Eight cells at a time: a whole grid row is mostly long runs.
int Scan(const std::uint8_t* row, int i, int end, std::uint8_t value, bool equal) {
  const std::uint64_t pattern = kOnes * value;
  while (i + 8 <= end) {
    const std::uint64_t x = CellWord(row + i) ^ pattern;  // a zero byte where the cell equals value
    const bool any = equal ? ((x - kOnes) & ~x & kHighs) != 0 : x != 0;
    if (any) break;
    i += 8;
  }
  while (i < end && (row[i] == value) != equal) ++i;
  return i;
}

// The connected components of `value` cells (8-connected with `diagonal`, else 4-connected), as
// runs of a row joined by a union-find: the same components as a flood fill of every cell, at a
// cost per run rather than per cell and neighbour.
class RunLabels {
 public:
  RunLabels(const OccupancyImage& grid, std::uint8_t value, bool diagonal) {
    const int w = grid.width, h = grid.height, d = diagonal ? 1 : 0;
    row_begin_.reserve(static_cast<size_t>(h) + 1);
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* row = grid.cells.data() + static_cast<std::ptrdiff_t>(y) * w;
      const int prev_begin = y > 0 ? row_begin_.back() : 0;
      const int prev_end = static_cast<int>(x0_.size());
      row_begin_.push_back(prev_end);
      int p = prev_begin;
      for (int i = Scan(row, 0, w, value, true); i < w; i = Scan(row, i, w, value, true)) {
        const int k = Scan(row, i, w, value, false);
        const int id = static_cast<int>(x0_.size());
        x0_.push_back(i);
        x1_.push_back(k);
        parent_.push_back(id);
        size_.push_back(k - i);
        border_.push_back(y == 0 || y == h - 1 || i == 0 || k == w);
        // Runs of the row above that touch [i, k) (or its diagonal neighbours).
        while (p < prev_end && x1_[p] + d <= i) ++p;
        for (int q = p; q < prev_end && x0_[q] < k + d; ++q) Union(id, q);
        i = k;
      }
    }
    row_begin_.push_back(static_cast<int>(x0_.size()));
  }

  // Sets the cells of every component smaller than `min_cells` (and, unless `keep_border` is
  // false, not touching the grid's edge) to `to`; returns how many cells changed.
  int Remove(OccupancyImage& grid, int min_cells, bool keep_border, std::uint8_t to) {
    int changed = 0;
    const int h = static_cast<int>(row_begin_.size()) - 1;
    for (int y = 0; y < h; ++y) {
      std::uint8_t* row = grid.cells.data() + static_cast<std::ptrdiff_t>(y) * grid.width;
      for (int r = row_begin_[y]; r < row_begin_[y + 1]; ++r) {
        const int root = Find(r);
        if (size_[root] >= min_cells || (keep_border && border_[root])) continue;
        std::memset(row + x0_[r], to, static_cast<size_t>(x1_[r] - x0_[r]));
        changed += x1_[r] - x0_[r];
      }
    }
    return changed;
  }

 private:
  int Find(int a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];
      a = parent_[a];
    }
    return a;
  }

  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    border_[a] = border_[a] || border_[b];
  }

  std::vector<int> row_begin_;        // first run of each row, then the run count
  std::vector<int> x0_, x1_;          // cells [x0, x1) of each run
  std::vector<int> parent_;           // union-find over the runs
  std::vector<std::int64_t> size_;    // cells of the component, at its root
  std::vector<std::uint8_t> border_;  // whether the component touches the edge, at its root
};

}  // namespace

void Despeckle(OccupancyImage& grid, int min_cells, int* speckle_cells, int* hole_cells) {
  if (min_cells <= 1 || grid.width == 0 || grid.height == 0) return;
  *speckle_cells += RunLabels(grid, 1, true).Remove(grid, min_cells, false, 0);
  // Holes are labelled on the grid without its speckle: freed cells join the free space.
  *hole_cells += RunLabels(grid, 0, false).Remove(grid, min_cells, true, 1);
}

}  // namespace wallfollow
