#pragma once

#include "dtrrt/expected.hpp"
// Exact Euclidean distance field over the occupancy grid (Felzenszwalb-Huttenlocher), for O(1) disc checks.
#include <memory>
#include <vector>

#include "dtrrt/core/occupancy_grid.hpp"

namespace dtrrt::core {

struct DistanceFieldOptions {
  /// Unknown cells (-1) count as obstacles by default: the planner never plans through space it has not seen.
  bool unknownIsOccupied = true;
  /// Cells with value >= this are obstacles.
  int occupiedThreshold = 50;
};

/// clearance(x, y) is a lower bound on the distance from (x, y) to the nearest obstacle cell (its square, not
/// its centre): the exact centre-to-centre EDT minus res*sqrt(2) (half a diagonal for the query point inside
/// its cell, half a diagonal for the obstacle square). Outside the map it is 0: the map border is a wall.
/// A robot disc of radius r at (x, y) is therefore collision-free whenever clearance(x, y) > r.
/// clearance is 1-Lipschitz in the query point up to that margin, which the swept check uses to skip samples.
class DistanceField {
 public:
  DistanceField() = default;
  explicit DistanceField(const OccupancyGrid& grid, DistanceFieldOptions options = {});

  /// Recomputes everything (a 640x400 grid takes a few milliseconds).
  void rebuild(const OccupancyGrid& grid);
  /// Applies a patch to the owned grid and updates the field only where the patch can change it: the cells
  /// whose old distance reaches the changed cells. They are recomputed from the obstacles of a window around
  /// them that is widened until it provably holds each one's nearest obstacle, so the result equals a full
  /// rebuild cell for cell. Returns an error message (empty on success); the field is unchanged on error.
  Expected<void> applyPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data);
  /// Cells recomputed by the last applyPatch (0 when no cell changed between free and obstacle).
  std::size_t lastPatchCells() const { return lastPatchCells_; }

  double clearance(double x, double y) const {
    const double fx = (x - ox_) * invRes_;
    const double fy = (y - oy_) * invRes_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return 0.0;  // also rejects NaN
    return clear_[static_cast<std::size_t>(static_cast<int>(fy)) * width_ + static_cast<int>(fx)];
  }
  bool discFree(double x, double y, double radius) const { return clearance(x, y) > radius; }
  /// Exact distance (m) from the centre of cell (i, j) to the nearest obstacle cell centre (inf if none).
  double cellDistance(int i, int j) const;
  bool isObstacle(int i, int j) const;

  const OccupancyGrid& grid() const { return grid_; }
  const DistanceFieldOptions& options() const { return options_; }
  bool empty() const { return width_ == 0; }

 private:
  OccupancyGrid grid_;
  DistanceFieldOptions options_;
  int width_ = 0;
  int height_ = 0;
  double ox_ = 0.0, oy_ = 0.0, invRes_ = 1.0;
  std::vector<float> dist_;   ///< centre-to-centre distance in metres
  std::vector<float> clear_;  ///< conservative clearance in metres
  std::size_t lastPatchCells_ = 0;

  struct Box {
    int x0, y0, x1, y1;  ///< cells [x0, x1) x [y0, y1)
  };
  /// Distances and clearances of the cells of `out` (inside `window`) from the obstacles inside `window`
  /// only. Returns false if a cell's nearest obstacle could lie outside the window.
  bool transformWindow(const Box& window, const Box& out);
  Box affectedBox(const Box& changed) const;
};

/// Patches `field` and points it at the result. In place when `owned` is that same field and no one else
/// holds it (copying a 16 M-cell field costs far more than the update); otherwise `owned` becomes a patched
/// copy, so a field shared with others never changes under them. On error `field` is unchanged.
Expected<void> patchField(std::shared_ptr<const DistanceField>& field, std::shared_ptr<DistanceField>& owned,
                          int x0, int y0, int w, int h, const std::vector<std::int8_t>& data);

/// Squared 1-D distance transform of Felzenszwalb & Huttenlocher (exposed for tests).
void distanceTransform1d(const double* f, int n, double* d, int* v, double* z);

}  // namespace dtrrt::core
