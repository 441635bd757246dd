// Grid traversal of a laser ray (Amanatides & Woo), in continuous cell coordinates.
#pragma once

#include <functional>

#include "dtrrt/core/occupancy_grid.hpp"

namespace dtrrt::mapping {

// Continuous cell coordinates of a map-frame point: cell (i, j) covers [i, i+1) x [j, j+1).
struct CellPoint {
  double u = 0.0;
  double v = 0.0;
};

// Only the grid's geometry is used here, never its cells (they may be empty).
CellPoint worldToCell(const core::OccupancyGrid& grid, double x, double y);

// Calls visit(cx, cy) for every cell the segment from `from` to `to` passes through, in order, from the
// cell containing `from` to the cell containing `to`. Stops early, without visiting it, at the first cell
// outside the grid, because everything beyond is unknown to the map anyway. `from` must lie inside.
void traceRay(const core::OccupancyGrid& grid, CellPoint from, CellPoint to,
              const std::function<void(int cx, int cy)>& visit);

}  // namespace dtrrt::mapping
