// Despeckling an occupancy grid: small solid blobs and small enclosed free holes removed.
#include <algorithm>
#include <cstdint>
#include <vector>
#include <wallfollow/map_loader.hpp>

namespace wallfollow {

void Despeckle(OccupancyImage& grid, int min_cells, int* speckle_cells, int* hole_cells) {
  const int w = grid.width, h = grid.height;
  if (min_cells <= 1 || w == 0 || h == 0) return;
  std::vector<std::uint8_t> seen(grid.cells.size(), 0);
  std::vector<std::int64_t> stack, blob;
  // Flood fills each component of `value` cells; removes it when small (and, for holes, when it
  // does not touch the border: free space that reaches the border is outside, not a hole).
  const auto sweep = [&](std::uint8_t value, bool diagonal, int* changed) {
    for (std::int64_t start = 0; start < static_cast<std::int64_t>(grid.cells.size()); ++start) {
      if (seen[start] || grid.cells[start] != value) continue;
      stack.assign(1, start);
      seen[start] = 1;
      blob.clear();
      std::int64_t size = 0;
      bool border = false;
      while (!stack.empty()) {
        const std::int64_t c = stack.back();
        stack.pop_back();
        if (++size < min_cells) blob.push_back(c);
        const int x = static_cast<int>(c % w), y = static_cast<int>(c / w);
        border = border || x == 0 || y == 0 || x == w - 1 || y == h - 1;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || (!diagonal && dx != 0 && dy != 0)) continue;
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const std::int64_t n = static_cast<std::int64_t>(ny) * w + nx;
            if (!seen[n] && grid.cells[n] == value) {
              seen[n] = 1;
              stack.push_back(n);
            }
          }
        }
      }
      if (size < min_cells && (value == 1 || !border)) {
        for (const std::int64_t c : blob) grid.cells[c] = value == 1 ? 0 : 1;
        *changed += static_cast<int>(size);
      }
    }
  };
  sweep(1, true, speckle_cells);
  // Cells just freed are not holes to fill again.
  std::fill(seen.begin(), seen.end(), 0);
  sweep(0, false, hole_cells);
}

}  // namespace wallfollow
