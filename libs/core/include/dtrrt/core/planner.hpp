#pragma once

#include "dtrrt/expected.hpp"
// What both planners (DT-RRT and the RRT baseline) share: requests, results, statuses, the tree view.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "dtrrt/core/distance_field.hpp"
#include "dtrrt/core/edge.hpp"
#include "dtrrt/core/params.hpp"
#include "dtrrt/core/types.hpp"

namespace dtrrt::core {

enum class PlanStatus {
  Accepted,     ///< the request (problem, goal) is usable; nothing is planned yet
  Solved,       ///< the trajectory ends inside the goal region
  Approximate,  ///< no trajectory reaches the goal yet; the one returned ends nearest to it
  NoSolution,   ///< nothing to return (only the root exists)
  NoMap,        ///< setMap was never called
  NoProblem,    ///< setProblem was never called
  StartInCollision,
  GoalInCollision,
  StartOutsideMap,
  GoalOutsideMap,
  InvalidInput,  ///< NaN/inf or negative radius, bad map patch, v outside limits ...
};
const char* toString(PlanStatus status);

struct PlanRequest {
  State start;  ///< x, y, theta; v and omega must be within the limits (0 = at rest)
  Goal goal;
};

struct SolveLimits {
  std::uint64_t maxIterations = std::numeric_limits<std::uint64_t>::max();  ///< for this call
  bool stopAtFirstSolution = false;
};

struct PlanResult {
  PlanStatus status = PlanStatus::NoProblem;
  Trajectory trajectory;                                        ///< root -> best node (t = 0 at the root)
  double travelTime = std::numeric_limits<double>::infinity();  ///< trajectory duration when Solved
  double distanceToGoal = std::numeric_limits<double>::infinity();
  std::uint64_t seed = 0;
  std::uint64_t iterations = 0;       ///< in this solve call
  std::uint64_t totalIterations = 0;  ///< since setProblem
  std::size_t workspaceNodes = 0;
  std::size_t stateNodes = 0;
  std::string message;  ///< why, for the statuses that are failures
};

using StopPredicate = std::function<bool()>;

/// Read-only copy of the trees for viewers and tests. Indices are positions in these vectors; -1 = none.
struct TreeView {
  struct WorkspaceNode {
    Point2 q;
    int parent = -1;
    NodeType type = NodeType::Move;
    int stateNode = -1;
  };
  struct StateNode {
    State x;  ///< end state of the edge
    int parent = -1;
    double cost = 0.0;  ///< time from the root (s)
    int workspaceNode = -1;
    std::vector<State> edge;  ///< states after the parent's end state, ending at x (empty for the root)
  };
  std::vector<WorkspaceNode> workspace;  ///< empty for the RRT baseline
  std::vector<StateNode> states;
  int root = -1;  ///< index in `states` (and workspace root is states[root].workspaceNode)
};

/// The seam the benchmark and the nodes use. Not thread-safe: one thread drives a planner.
class Planner {
 public:
  virtual ~Planner() = default;
  virtual const char* name() const = 0;

  /// Replaces the map (the distance field is rebuilt; trees are re-checked at the next solve/update).
  virtual Expected<void> setMap(const OccupancyGrid& grid, DistanceFieldOptions options = {}) = 0;
  /// Shares an already built field (the benchmark reuses one per scenario).
  virtual void setMap(std::shared_ptr<const DistanceField> field) = 0;
  /// map_msgs/OccupancyGridUpdate. Error text on bad input (nothing changes then).
  virtual Expected<void> applyMapPatch(int x0, int y0, int w, int h,
                                       const std::vector<std::int8_t>& data) = 0;

  /// Resets the trees to a single root at request.start.
  virtual PlanStatus setProblem(const PlanRequest& request) = 0;
  /// Anytime planning: iterates until stop() or the limits, keeps the trees, returns the best so far.
  virtual PlanResult solve(const StopPredicate& stop, const SolveLimits& limits = {}) = 0;
  /// The best trajectory now, without planning.
  virtual PlanResult bestSolution() const = 0;
  virtual TreeView treeView() const = 0;
  virtual std::uint64_t seed() const = 0;
};

enum class PlannerKind { DtRrt, Rrt };
std::unique_ptr<Planner> makePlanner(PlannerKind kind, const RobotLimits& limits, const PlannerParams& params,
                                     std::uint64_t seed);

/// Checks a request against a field; Accepted means "fine".
/// The goal's part of checkRequest alone: finite, radius > 0, inside the map, a free point for the disc. A
/// goal can be refused before the robot is placed.
PlanStatus checkGoal(const Goal& goal, const DistanceField& field, const RobotLimits& limits,
                     std::string& message);
PlanStatus checkRequest(const PlanRequest& request, const DistanceField& field, const RobotLimits& limits,
                        std::string& message);
/// A point of the goal disc where the robot disc is free (the centre when possible). False if none.
bool findGoalTarget(const Goal& goal, const DistanceField& field, const RobotLimits& limits, Point2& target);
/// Appends edge states to a trajectory, one control cycle apart, continuing its time.
void appendEdge(Trajectory& out, const std::vector<State>& edge, double dt);
/// Cuts a trajectory just after its first point inside the goal region (travel time = arrival time).
void truncateAtGoal(Trajectory& traj, const Goal& goal);

}  // namespace dtrrt::core
