#include <cmath>

#include "dtrrt/core/dtrrt.hpp"
#include "dtrrt/core/planner.hpp"
#include "dtrrt/core/rrt.hpp"

namespace dtrrt::core {

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Accepted:
      return "Accepted";
    case PlanStatus::Solved:
      return "Solved";
    case PlanStatus::Approximate:
      return "Approximate";
    case PlanStatus::NoSolution:
      return "NoSolution";
    case PlanStatus::NoMap:
      return "NoMap";
    case PlanStatus::NoProblem:
      return "NoProblem";
    case PlanStatus::StartInCollision:
      return "StartInCollision";
    case PlanStatus::GoalInCollision:
      return "GoalInCollision";
    case PlanStatus::StartOutsideMap:
      return "StartOutsideMap";
    case PlanStatus::GoalOutsideMap:
      return "GoalOutsideMap";
    case PlanStatus::InvalidInput:
      return "InvalidInput";
  }
  return "Unknown";
}

namespace {

bool insideMap(const OccupancyGrid& g, double x, double y) {
  int i = 0, j = 0;
  g.worldToCell(x, y, i, j);
  return g.inBounds(i, j);
}

}  // namespace

PlanStatus checkGoal(const Goal& goal, const DistanceField& field, const RobotLimits& limits,
                     std::string& message) {
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.radius)) {
    message = "goal holds a NaN or infinite value";
    return PlanStatus::InvalidInput;
  }
  if (goal.radius <= 0.0) {
    message = "goal radius must be > 0";
    return PlanStatus::InvalidInput;
  }
  if (field.empty()) {
    message = "no map";
    return PlanStatus::NoMap;
  }
  if (!insideMap(field.grid(), goal.x, goal.y)) {
    message = "goal lies outside the map";
    return PlanStatus::GoalOutsideMap;
  }
  Point2 p;
  if (!findGoalTarget(goal, field, limits, p)) {
    message = "no point of the goal region is free for the robot disc";
    return PlanStatus::GoalInCollision;
  }
  return PlanStatus::Accepted;
}

PlanStatus checkRequest(const PlanRequest& r, const DistanceField& field, const RobotLimits& limits,
                        std::string& message) {
  const State& s = r.start;
  for (double v : {s.x, s.y, s.theta, s.v, s.omega, r.goal.x, r.goal.y, r.goal.radius}) {
    if (!std::isfinite(v)) {
      message = "start or goal holds a NaN or infinite value";
      return PlanStatus::InvalidInput;
    }
  }
  if (r.goal.radius <= 0.0) {
    message = "goal radius must be > 0";
    return PlanStatus::InvalidInput;
  }
  if (s.v < 0.0 || s.v > limits.maxV + 1e-9 || std::abs(s.omega) > limits.maxOmega + 1e-9) {
    message = "start velocities are outside the robot limits";
    return PlanStatus::InvalidInput;
  }
  if (field.empty()) {
    message = "no map";
    return PlanStatus::NoMap;
  }
  if (!insideMap(field.grid(), s.x, s.y)) {
    message = "start lies outside the map";
    return PlanStatus::StartOutsideMap;
  }
  if (!insideMap(field.grid(), r.goal.x, r.goal.y)) {
    message = "goal lies outside the map";
    return PlanStatus::GoalOutsideMap;
  }
  if (!field.discFree(s.x, s.y, limits.radius)) {
    message = "the robot disc at the start collides (or is too close to an obstacle)";
    return PlanStatus::StartInCollision;
  }
  Point2 p;
  if (!findGoalTarget(r.goal, field, limits, p)) {
    message = "no point of the goal region is free for the robot disc";
    return PlanStatus::GoalInCollision;
  }
  return PlanStatus::Accepted;
}

bool findGoalTarget(const Goal& goal, const DistanceField& field, const RobotLimits& limits, Point2& target) {
  if (field.discFree(goal.x, goal.y, limits.radius)) {
    target = {goal.x, goal.y};
    return true;
  }
  // Best-clearance point of the goal disc, on a grid at the map resolution.
  const double res = field.grid().resolution;
  double best = limits.radius;
  bool found = false;
  for (double dy = -goal.radius; dy <= goal.radius; dy += res) {
    for (double dx = -goal.radius; dx <= goal.radius; dx += res) {
      if (dx * dx + dy * dy > goal.radius * goal.radius) continue;
      const double c = field.clearance(goal.x + dx, goal.y + dy);
      if (c > best) {
        best = c;
        target = {goal.x + dx, goal.y + dy};
        found = true;
      }
    }
  }
  return found;
}

std::unique_ptr<Planner> makePlanner(PlannerKind kind, const RobotLimits& limits, const PlannerParams& params,
                                     std::uint64_t seed) {
  if (kind == PlannerKind::Rrt) return std::make_unique<RrtPlanner>(limits, params, seed);
  return std::make_unique<DtRrtPlanner>(limits, params, seed);
}

/// Builds the timed trajectory of a chain of edges; t = t0 at `first`.
void appendEdge(Trajectory& out, const std::vector<State>& edge, double dt) {
  double t = out.points.empty() ? 0.0 : out.points.back().t;
  for (const State& s : edge) {
    t += dt;
    out.points.push_back({t, s.x, s.y, s.theta, s.v, s.omega});
  }
}

void truncateAtGoal(Trajectory& traj, const Goal& goal) {
  for (std::size_t k = 0; k < traj.points.size(); ++k) {
    if (goal.contains(traj.points[k].x, traj.points[k].y)) {
      traj.points.resize(k + 1);
      return;
    }
  }
}

}  // namespace dtrrt::core
