#include "dtrrt/mapping/ray_trace.hpp"

#include <cmath>
#include <limits>

namespace dtrrt::mapping {

CellPoint worldToCell(const core::OccupancyGrid& grid, double x, double y) {
  // The origin may carry a yaw (map_server allows it); undo it before scaling.
  const double dx = x - grid.origin.x;
  const double dy = y - grid.origin.y;
  const double c = std::cos(grid.origin.theta);
  const double s = std::sin(grid.origin.theta);
  return {(c * dx + s * dy) / grid.resolution, (-s * dx + c * dy) / grid.resolution};
}

namespace {

struct Axis {
  int cell = 0;
  int step = 0;
  double t_max = 0.0;    // ray parameter at which the next cell boundary on this axis is crossed
  double t_delta = 0.0;  // ray parameter between two boundaries on this axis
};

Axis makeAxis(double start, double delta) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Axis a;
  a.cell = static_cast<int>(std::floor(start));
  if (delta > 0.0) {
    a.step = 1;
    a.t_delta = 1.0 / delta;
    a.t_max = (a.cell + 1 - start) / delta;
  } else if (delta < 0.0) {
    a.step = -1;
    a.t_delta = -1.0 / delta;
    a.t_max = (start - a.cell) / -delta;
  } else {
    a.t_delta = kInf;
    a.t_max = kInf;
  }
  return a;
}

}  // namespace

void traceRay(const core::OccupancyGrid& grid, CellPoint from, CellPoint to,
              const std::function<void(int cx, int cy)>& visit) {
  Axis ax = makeAxis(from.u, to.u - from.u);
  Axis ay = makeAxis(from.v, to.v - from.v);
  const int end_x = static_cast<int>(std::floor(to.u));
  const int end_y = static_cast<int>(std::floor(to.v));
  // A bound on the number of cells crossed guards against any floating-point surprise looping forever.
  const long max_steps = std::abs(end_x - ax.cell) + std::abs(end_y - ay.cell) + 2;
  for (long i = 0; i < max_steps; ++i) {
    if (!grid.inBounds(ax.cell, ay.cell)) {
      return;
    }
    visit(ax.cell, ay.cell);
    if (ax.cell == end_x && ay.cell == end_y) {
      return;
    }
    if (ax.t_max < ay.t_max) {
      if (ax.t_max > 1.0) {
        return;
      }
      ax.cell += ax.step;
      ax.t_max += ax.t_delta;
    } else {
      if (ay.t_max > 1.0) {
        return;
      }
      ay.cell += ay.step;
      ay.t_max += ay.t_delta;
    }
  }
}

}  // namespace dtrrt::mapping
