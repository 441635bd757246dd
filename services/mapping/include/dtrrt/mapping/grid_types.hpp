// Value types shared by the mapping logic, beside the core's OccupancyGrid and Pose2. They mirror the
// layout of nav_msgs/OccupancyGrid and map_msgs/OccupancyGridUpdate (row-major, row 0 at the origin, cell
// values -1 unknown / 0..100 occupancy) so that the node's adapter copies data without reordering, but they
// carry no DDS or IDL dependency.
#pragma once

#include <cstdint>
#include <vector>

namespace dtrrt::mapping {

inline constexpr std::int8_t kUnknown = -1;
inline constexpr std::int8_t kFree = 0;
inline constexpr std::int8_t kOccupied = 100;

// A rectangle of cells, as in map_msgs/OccupancyGridUpdate (x, y are the lower-left cell).
struct CellBox {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;

  long area() const { return static_cast<long>(width) * height; }
  bool operator==(const CellBox&) const = default;
};

// The cell values inside one box, row-major from its lower-left cell: an OccupancyGridUpdate payload.
struct GridPatch {
  CellBox box;
  std::vector<std::int8_t> data;
};

}  // namespace dtrrt::mapping
