#pragma once

#include "dtrrt/expected.hpp"
// The core's occupancy grid, laid out like nav_msgs/OccupancyGrid so that the planner node converts 1:1.
#include <cstdint>
#include <string>
#include <vector>

#include "dtrrt/core/types.hpp"

namespace dtrrt::core {

/// Cell values of the ROS convention.
inline constexpr std::int8_t kUnknown = -1;
inline constexpr std::int8_t kFree = 0;
inline constexpr std::int8_t kOccupied = 100;

/// Row-major cells, row 0 at the BOTTOM (smallest y), cell (i, j) covers
/// [origin.x + i*res, origin.x + (i+1)*res) x [origin.y + j*res, ...). Values: -1 unknown, 0..100 occupancy.
/// A rotated origin (origin.theta != 0) is kept but not supported by the planner (it rejects it).
struct OccupancyGrid {
  int width = 0;
  int height = 0;
  double resolution = 0.05;  ///< m per cell
  Pose2 origin;              ///< pose of the corner of cell (0, 0)
  std::vector<std::int8_t> cells;

  bool valid() const;  ///< sizes consistent, resolution > 0 and finite
  bool inBounds(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  std::int8_t at(int i, int j) const { return cells[static_cast<std::size_t>(j) * width + i]; }
  std::int8_t& at(int i, int j) { return cells[static_cast<std::size_t>(j) * width + i]; }
  /// Cell that contains a world point (may be out of bounds). floor(), so negatives stay outside.
  void worldToCell(double x, double y, int& i, int& j) const;
  Point2 cellCenter(int i, int j) const;

  /// Overwrites the w x h block whose lower-left cell is (x0, y0) with data (row-major, row 0 bottom),
  /// like map_msgs/OccupancyGridUpdate. Returns an error message (empty on success); the grid is
  /// unchanged on error.
  Expected<void> applyPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data);
};

/// Builds a grid from ASCII rows, first string = TOP row (as drawn): '#' occupied, '.' or ' ' free,
/// '?' unknown. For tests and examples.
OccupancyGrid gridFromAscii(const std::vector<std::string>& rowsTopFirst, double resolution,
                            Pose2 origin = {});

}  // namespace dtrrt::core
