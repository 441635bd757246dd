// Tiny ASCII maps for the mapping tests: the first string is the top row (largest y), as in a picture.
// '#' static obstacle, '.' free, '?' unknown.
#pragma once

#include <string>
#include <vector>

#include "dtrrt/mapping/grid_types.hpp"

namespace dtrrt::mapping::testing {

struct AsciiMap {
  GridGeometry grid;
  std::vector<std::int8_t> cells;
};

inline AsciiMap parseAscii(const std::vector<std::string>& rows, double resolution = 1.0) {
  AsciiMap map;
  map.grid.height = static_cast<int>(rows.size());
  map.grid.width = static_cast<int>(rows.front().size());
  map.grid.resolution = resolution;
  map.cells.resize(static_cast<std::size_t>(map.grid.width * map.grid.height));
  for (int r = 0; r < map.grid.height; ++r) {
    const int cy = map.grid.height - 1 - r;
    for (int cx = 0; cx < map.grid.width; ++cx) {
      const char c = rows[r][cx];
      map.cells[map.grid.index(cx, cy)] = c == '#' ? kOccupied : (c == '?' ? kUnknown : kFree);
    }
  }
  return map;
}

}  // namespace dtrrt::mapping::testing
