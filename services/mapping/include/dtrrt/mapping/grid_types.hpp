// Value types shared by the mapping logic. They mirror the layout of nav_msgs/OccupancyGrid
// (row-major, row 0 at the origin, cell values -1 unknown / 0..100 occupancy) so that the
// node's adapter copies data without reordering, but they carry no DDS or IDL dependency.
#pragma once

#include <cstdint>
#include <vector>

namespace dtrrt::mapping {

inline constexpr std::int8_t kUnknown = -1;
inline constexpr std::int8_t kFree = 0;
inline constexpr std::int8_t kOccupied = 100;

struct GridGeometry {
  int width = 0;
  int height = 0;
  double resolution = 0.05;  // metres per cell
  double origin_x = 0.0;     // pose of cell (0, 0)'s outer corner in the map frame
  double origin_y = 0.0;
  double origin_theta = 0.0;

  bool contains(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
  int index(int cx, int cy) const { return cy * width + cx; }
};

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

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
