#include "dtrrt/mapping/update_regions.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

namespace dtrrt::mapping {

CellBox unionBox(const CellBox& a, const CellBox& b) {
  const int x0 = std::min(a.x, b.x);
  const int y0 = std::min(a.y, b.y);
  const int x1 = std::max(a.x + a.width, b.x + b.width);
  const int y1 = std::max(a.y + a.height, b.y + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

namespace {

CellBox expand(const CellBox& box, int cx, int cy) {
  if (box.width == 0) {
    return {cx, cy, 1, 1};
  }
  return unionBox(box, {cx, cy, 1, 1});
}

std::vector<CellBox> tileBoxes(std::span<const int> cells, int grid_width, int tile) {
  std::map<std::pair<int, int>, CellBox> tiles;  // ordered, so the output is deterministic
  for (const int index : cells) {
    const int cx = index % grid_width;
    const int cy = index / grid_width;
    CellBox& box = tiles[{cy / tile, cx / tile}];
    box = expand(box, cx, cy);
  }
  std::vector<CellBox> boxes;
  boxes.reserve(tiles.size());
  for (const auto& [key, box] : tiles) {
    boxes.push_back(box);
  }
  return boxes;
}

// The extra cells a merge would add beyond the two boxes (overlap counted once, so it may be negative).
long mergeCost(const CellBox& a, const CellBox& b) {
  return unionBox(a, b).area() - a.area() - b.area();
}

// Finds the cheapest pair to merge; returns false when there are fewer than two boxes.
bool cheapestPair(const std::vector<CellBox>& boxes, std::size_t& best_i, std::size_t& best_j,
                  long& best_cost) {
  best_cost = std::numeric_limits<long>::max();
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (std::size_t j = i + 1; j < boxes.size(); ++j) {
      const long cost = mergeCost(boxes[i], boxes[j]);
      if (cost < best_cost) {
        best_cost = cost;
        best_i = i;
        best_j = j;
      }
    }
  }
  return boxes.size() >= 2;
}

}  // namespace

std::vector<CellBox> groupChangedCells(std::span<const int> cells, int grid_width,
                                       const RegionParams& params) {
  if (cells.empty() || grid_width <= 0) {
    return {};
  }
  const int tile = std::max(1, params.tile_cells);
  const std::size_t max_regions = static_cast<std::size_t>(std::max(1, params.max_regions));
  std::vector<CellBox> boxes = tileBoxes(cells, grid_width, tile);
  // Greedy: always merge the cheapest pair, while it is cheap or there are too many boxes. The tile count is
  // small (changed cells come from a few scans), so the quadratic search is fine.
  std::size_t i = 0;
  std::size_t j = 0;
  long cost = 0;
  while (cheapestPair(boxes, i, j, cost)) {
    if (cost > params.merge_slack_cells && boxes.size() <= max_regions) {
      break;
    }
    boxes[i] = unionBox(boxes[i], boxes[j]);
    boxes.erase(boxes.begin() + static_cast<long>(j));
  }
  return boxes;
}

}  // namespace dtrrt::mapping
