// Tiny ASCII maps for the mapping tests: the first string is the top row (largest y), as in a picture.
// '#' static obstacle, '.' free, '?' unknown.
#pragma once

#include <string>
#include <vector>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/mapping/grid_types.hpp"

namespace dtrrt::mapping::testing {

inline core::OccupancyGrid parseAscii(const std::vector<std::string>& rows, double resolution = 1.0) {
  core::OccupancyGrid grid;
  grid.height = static_cast<int>(rows.size());
  grid.width = static_cast<int>(rows.front().size());
  grid.resolution = resolution;
  grid.cells.resize(static_cast<std::size_t>(grid.width * grid.height));
  for (int r = 0; r < grid.height; ++r) {
    const int cy = grid.height - 1 - r;
    for (int cx = 0; cx < grid.width; ++cx) {
      const char c = rows[r][cx];
      grid.at(cx, cy) = c == '#' ? kOccupied : (c == '?' ? kUnknown : kFree);
    }
  }
  return grid;
}

}  // namespace dtrrt::mapping::testing
