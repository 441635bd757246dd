#include "dtrrt/core/occupancy_grid.hpp"

#include <cmath>
#include <cstdint>

namespace dtrrt::core {

bool OccupancyGrid::valid() const {
  return width > 0 && height > 0 && std::isfinite(resolution) && resolution > 0.0 &&
         std::isfinite(origin.x) && std::isfinite(origin.y) && std::isfinite(origin.theta) &&
         cells.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
}

void OccupancyGrid::worldToCell(double x, double y, int& i, int& j) const {
  i = static_cast<int>(std::floor((x - origin.x) / resolution));
  j = static_cast<int>(std::floor((y - origin.y) / resolution));
}

Point2 OccupancyGrid::cellCenter(int i, int j) const {
  return {origin.x + (i + 0.5) * resolution, origin.y + (j + 0.5) * resolution};
}

Expected<void> OccupancyGrid::applyPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data) {
  if (w < 0 || h < 0) return Error{"map patch has a negative size"};
  if (static_cast<std::size_t>(w) * static_cast<std::size_t>(h) != data.size()) {
    return Error{"map patch data has " + std::to_string(data.size()) + " cells, expected " +
                 std::to_string(w) + "x" + std::to_string(h)};
  }
  // In 64 bits: x0 + w overflows an int for a patch near INT_MAX (an empty one passes the size check).
  if (x0 < 0 || y0 < 0 || std::int64_t{x0} + w > width || std::int64_t{y0} + h > height) {
    return Error{"map patch [" + std::to_string(x0) + "," + std::to_string(y0) + " " + std::to_string(w) +
                 "x" + std::to_string(h) + "] lies outside the " + std::to_string(width) + "x" +
                 std::to_string(height) + " map"};
  }
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) at(x0 + c, y0 + r) = data[static_cast<std::size_t>(r) * w + c];
  }
  return {};
}

OccupancyGrid gridFromAscii(const std::vector<std::string>& rowsTopFirst, double resolution, Pose2 origin) {
  OccupancyGrid g;
  g.height = static_cast<int>(rowsTopFirst.size());
  g.width = 0;
  for (const auto& r : rowsTopFirst) g.width = std::max(g.width, static_cast<int>(r.size()));
  g.resolution = resolution;
  g.origin = origin;
  g.cells.assign(static_cast<std::size_t>(g.width) * g.height, kFree);
  for (int row = 0; row < g.height; ++row) {
    const std::string& s = rowsTopFirst[row];
    const int j = g.height - 1 - row;
    for (int i = 0; i < static_cast<int>(s.size()); ++i) {
      if (s[i] == '#') g.at(i, j) = kOccupied;
      if (s[i] == '?') g.at(i, j) = kUnknown;
    }
  }
  return g;
}

}  // namespace dtrrt::core
