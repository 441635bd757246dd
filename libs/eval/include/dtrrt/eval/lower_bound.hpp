#pragma once
// The travel-time lower bound of DESIGN §4: an any-angle shortest path for the robot disc on the planner's
// own distance field, divided by v_max, plus the time to reach v_max from rest.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "dtrrt/core/distance_field.hpp"
#include "dtrrt/core/types.hpp"

namespace dtrrt::eval {

enum class LowerBoundStatus {
  Ok,
  StartBlocked,     ///< the robot disc at the start is not free (or the start is outside the map)
  GoalUnreachable,  ///< no free path enters the goal disc
  InvalidInput,     ///< empty field, NaN, non-positive speed/acceleration, negative radius
};
const char* toString(LowerBoundStatus status);

struct LowerBound {
  LowerBoundStatus status = LowerBoundStatus::InvalidInput;
  double length =
      std::numeric_limits<double>::infinity();  ///< m, start to the first point inside the goal disc
  double time = std::numeric_limits<double>::infinity();  ///< s, minTravelTime(length)
  std::vector<core::Point2> path;                         ///< start ... end point (inside/on the goal disc)
  std::size_t expanded = 0;                               ///< search nodes expanded (cost figure)
  std::string message;
};

/// What is computed, exactly:
/// - The free set is the planner's: the union of the grid cells whose conservative clearance
///   (DistanceField::clearance) exceeds `robotRadius`. The planner can put the robot centre nowhere else, so
///   every trajectory it returns lies in this set.
/// - Lazy Theta* (8-connected, no corner cutting) over the centres of free cells, with the start at its exact
///   position. Line of sight walks every cell a segment crosses (exact grid traversal; at an exact corner
///   crossing both side cells must be free).
/// - The goal is the disc: from every expanded vertex v the search also tries the straight segment toward the
///   goal centre, ending on the goal circle (length |v - c| - R, when that segment is free), and a vertex
///   already inside the disc ends there. The search stops when no open node can beat the best such ending
///   (admissible heuristic max(0, |v - c| - R)).
/// Because path vertices are cell centres, `length` can exceed the exact continuous optimum in the free set
/// by up to about half a cell per corner the path turns around (1-2 cm on 2.5 cm maps); it never goes below
/// it.
LowerBound lowerBound(const core::DistanceField& field, core::Point2 start, const core::Goal& goal,
                      double robotRadius, double maxV, double maxAccel);

/// Minimum time to drive `length` metres from rest with |a| <= maxAccel and v <= maxV, ending at any speed:
/// length / maxV + maxV / (2 maxAccel) when length >= maxV^2 / (2 maxAccel) (the DESIGN formula), else
/// sqrt(2 length / maxAccel) (the formula would overestimate the bound for such short paths).
double minTravelTime(double length, double maxV, double maxAccel);

/// True when the straight segment a-b stays in the free set described above (every crossed cell free).
bool segmentFree(const core::DistanceField& field, core::Point2 a, core::Point2 b, double robotRadius);

double pathLength(const std::vector<core::Point2>& path);

}  // namespace dtrrt::eval
