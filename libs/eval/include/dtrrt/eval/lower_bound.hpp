#pragma once
// The travel-time lower bound of DESIGN §4: an any-angle shortest path for the robot disc on the planner's
// own distance field, divided by v_max, plus the time to reach v_max from rest; and a heading-aware bound
// (issue 12) that also counts the time the robot needs to turn toward the goal.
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
  InvalidInput,     ///< empty field, NaN, non-positive limits, negative radius or control cycle
};
const char* toString(LowerBoundStatus status);

struct LowerBound {
  LowerBoundStatus status = LowerBoundStatus::InvalidInput;
  double length =
      std::numeric_limits<double>::infinity();  ///< m, start to the first point inside the goal disc
  /// s, the bound: max(pathTime, headingTime), or pathTime alone when the heading was not given.
  double time = std::numeric_limits<double>::infinity();
  double pathTime = std::numeric_limits<double>::infinity();  ///< s, minTravelTime(length) (ignores turning)
  /// s, headingTravelTime() (ignores obstacles); NaN from the overload that takes no heading.
  double headingTime = std::numeric_limits<double>::quiet_NaN();
  std::vector<core::Point2> path;  ///< start ... end point (inside/on the goal disc)
  std::size_t expanded = 0;        ///< search nodes expanded (cost figure)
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
/// This overload knows no heading: time = pathTime, headingTime = NaN.
LowerBound lowerBound(const core::DistanceField& field, core::Point2 start, const core::Goal& goal,
                      double robotRadius, double maxV, double maxAccel);

/// The heading-aware bound: pathTime as above (limits.radius, maxV, maxAccel) and headingTime =
/// headingTravelTime(start, goal, limits, controlCycle); time = the larger (each bounds every trajectory, so
/// the larger does too). The robot starts at rest at `start`.
LowerBound lowerBound(const core::DistanceField& field, const core::Pose2& start, const core::Goal& goal,
                      const core::RobotLimits& limits, double controlCycle = 0.0);

/// A bound on the travel time that counts turning and ignores obstacles. The robot starts at rest with
/// heading theta0 = start.theta and obeys v in [0, v_max], |omega| <= w_max, |dv/dt| <= a_max, |domega/dt| <=
/// alpha_max. Then v(t) <= V(t) = min(v_max, a_max t) and |theta(t) - theta0| <= Phi(t) = alpha t^2 / 2 up to
/// t_w = w_max / alpha, then w_max^2 / (2 alpha) + w_max (t - t_w). For a unit direction u at angle phi_u,
/// beta_u = |wrap(phi_u - theta0)|, the progress along u has rate v cos(theta - phi_u) <= r_u(t) =
/// V(t) max(0, cos(min(pi, max(0, beta_u - Phi(t))))), and entering the goal disc (centre c, radius R) needs
/// progress D_u = (c - start) . u - R. So the travel time is at least T_u = min{T : integral_0^T r_u >= D_u}
/// (headingProgressTime), for every u; the bound is the largest T_u over 180 directions, the direction of the
/// goal centre, and a local refinement around the best of them (every direction gives a bound, so any set of
/// directions does).
/// controlCycle > 0: the bound also holds for the planner's trajectories, which core::integrate builds one
/// cycle at a time and which arrive when one of their cycle points is in the disc (each T_u is then the
/// smaller of the continuous one and the cycle one, see headingProgressTime). 0: continuous trajectories
/// only. Returns NaN on invalid input (non-finite values, non-positive limits, negative radius or cycle).
double headingTravelTime(const core::Pose2& start, const core::Goal& goal, const core::RobotLimits& limits,
                         double controlCycle = 0.0);

/// T_u of headingTravelTime for one direction: the least time in which the progress along a direction at
/// angle `beta` (rad, in [0, pi]) from the start heading can reach `distance` metres (0 when distance <= 0).
/// Continuous trajectories: the progress bound integral_0^T r_u is integrated in closed form on the pieces
/// where V and Phi are polynomials (V = a t with the parabola Phi, and V affine with Phi linear); when the
/// speed saturates before the turn rate (v_max / a_max < w_max / alpha_max), Phi's parabola on [v_max /
/// a_max, w_max / alpha_max] is replaced by chords, which lie above it (Phi is convex), so the rate can only
/// grow. The crossing is found by bisection, keeping the lower end: rounding aside, the result never exceeds
/// the exact T_u. controlCycle = dt > 0: integrate moves the robot over each cycle [t_k, t_k+1] along an arc
/// at the mean velocities, so the progress of a cycle is at most dt (V(t_k) + V(t_k+1)) / 2 max(0, cos(beta -
/// (Phi(t_k) + Phi(t_k+1)) / 2)) (clamped as above), which can exceed the continuous integral over the cycle;
/// the first cycle point where these sums reach `distance` is the cycle bound, and the result is the smaller
/// of the two.
double headingProgressTime(double beta, double distance, const core::RobotLimits& limits,
                           double controlCycle = 0.0);

/// Minimum time to drive `length` metres from rest with |a| <= maxAccel and v <= maxV, ending at any speed:
/// length / maxV + maxV / (2 maxAccel) when length >= maxV^2 / (2 maxAccel) (the DESIGN formula), else
/// sqrt(2 length / maxAccel) (the formula would overestimate the bound for such short paths).
double minTravelTime(double length, double maxV, double maxAccel);

/// True when the straight segment a-b stays in the free set described above (every crossed cell free).
bool segmentFree(const core::DistanceField& field, core::Point2 a, core::Point2 b, double robotRadius);

double pathLength(const std::vector<core::Point2>& path);

}  // namespace dtrrt::eval
