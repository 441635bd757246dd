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
/// - The free set is the planner's: the closed union of the grid cells whose conservative clearance
///   (DistanceField::clearance) exceeds `robotRadius`; squeezing through a point where two blocked cells
///   touch diagonally is not allowed. The planner can put the robot centre nowhere else, so every trajectory
///   it returns lies in this set, and the bound never exceeds the length of any of them.
/// - The shortest path from the exact start point to the goal disc in that set, found exactly: A* (Dijkstra
///   with the admissible heuristic max(0, |v - c| - R)) over the visibility graph whose vertices are the
///   start and the reflex corners of the free set (grid points with exactly one blocked cell around them, the
///   only places where a shortest path bends). Line of sight is exact on the grid (every cell a segment
///   crosses, or one side of a grid line it runs along, must be free).
/// - The path may end anywhere in the goal disc: from every settled vertex v the search tries the straight
///   segment toward the goal centre, stopping on the goal circle (length |v - c| - R, when that segment is
///   free), and a vertex inside the disc ends there. If obstacles cut the disc so that no such segment is
///   free, a second search also targets the centres of the free cells inside the disc (then the length can
///   exceed the optimum by up to half a cell diagonal).
/// Cost: O(V^2) line-of-sight checks in the worst case, V = number of reflex corners (a few hundred on the
/// public maps; the search takes milliseconds).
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
