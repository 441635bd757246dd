#pragma once
// DT-RRT (Moon & Chung): a workspace tree TW searched with a k-d tree, and a state tree TX of timed edges.
// Algorithm I (BuildTree) runs inside solve(); Algorithm II is updateTargetTrajectory().
#include <memory>
#include <random>
#include <vector>

#include "dtrrt/core/planner.hpp"
#include "dtrrt/core/workspace_index.hpp"

namespace dtrrt::core {

/// Result of Algorithm II.
struct TargetUpdate {
  PlanStatus status = PlanStatus::NoSolution;
  /// Timed states from the state the robot is at (t = 0, the root before branching) to X_target.
  Trajectory trajectory;
  /// Time along `trajectory` of the new root: the robot executes [0, committedUntil] while the planner keeps
  /// growing from the new root; call updateTargetTrajectory again before the robot gets there.
  double committedUntil = 0.0;
  bool reachesGoal = false;
  std::size_t deletedNodes = 0;  ///< state nodes deleted because they collided (map change / translation)
};

class DtRrtPlanner final : public Planner {
 public:
  DtRrtPlanner(const RobotLimits& limits, const PlannerParams& params, std::uint64_t seed);
  ~DtRrtPlanner() override;

  const char* name() const override { return "dtrrt"; }
  std::string setMap(const OccupancyGrid& grid, DistanceFieldOptions options = {}) override;
  void setMap(std::shared_ptr<const DistanceField> field) override;
  std::string applyMapPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data) override;
  PlanStatus setProblem(const PlanRequest& request) override;
  PlanResult solve(const StopPredicate& stop, const SolveLimits& limits = {}) override;
  PlanResult bestSolution() const override;
  TreeView treeView() const override;
  std::uint64_t seed() const override { return seed_; }

  /// Changes the goal and keeps the trees (the planner node's new goal_pose).
  PlanStatus setGoal(const Goal& goal);
  /// Algorithm II: TranslateTree to `current`, FindTrajectory (with deletion of colliding nodes),
  /// BranchingTree with segmentation, GetTrajectory.
  TargetUpdate updateTargetTrajectory(const State& current);

  /// TranslateTree: rigidly moves both trees so that the root's pose becomes `current`'s pose (the
  /// localization correction); the root takes current's velocities when they are within the limits.
  void translateTree(const State& current);
  /// Deletes every state node whose edge collides on the current map (or cannot stop safely), with all its
  /// descendants, deletes their workspace nodes and reconnects the orphaned workspace nodes (paper Fig. 5).
  /// Returns how many state nodes were deleted. solve() and updateTargetTrajectory() call it after map
  /// changes.
  std::size_t deleteCollidingNodes();

  /// Read access for tests and tools.
  const CollisionChecker* checker() const { return checker_.get(); }
  const EdgeGenerator& edgeGenerator() const { return edges_; }
  const PlannerParams& params() const { return params_; }
  const RobotLimits& limits() const { return limits_; }
  /// Counters of the work done (for tests/benchmark): reconnections done, edges simulated.
  std::uint64_t reconnections() const { return reconnections_; }
  std::uint64_t edgesSimulated() const { return edgesSimulated_; }

  struct WNode {
    Point2 q;
    int parent = -1;
    int state = -1;
    NodeType type = NodeType::Move;
  };
  struct XNode {
    State x;
    int parent = -1;
    int wnode = -1;
    double cost = 0.0;
    std::vector<State> edge;  ///< states after the parent's end, ending at x
    std::vector<int> children;
  };

 private:
  // Algorithm I
  void iterate();
  Point2 randomSample();
  bool extendWorkspace(Point2 qRand, int& qNear, Point2& qNew, NodeType& type);
  int findParentState(int qNear, Point2 qNew, NodeType type);
  int addNodes(int qNear, Point2 qNew, NodeType type, int xParent);
  void reconnectTrees(int qNew, int xNew);
  void tryGoalConnection(int xNew);
  void noteGoalCandidate(int x);
  // Algorithm II
  int findTrajectory();
  int branchingTree(int target, Trajectory& committed);
  void segmentRootEdges();
  Trajectory getTrajectory(int target) const;
  // bookkeeping
  int newStateNode(int parent, const std::vector<State>& edge, double cost);
  void attachChild(int parent, int child);
  void detachChild(int parent, int child);
  void replaceStateParentKeepingTrajectories(int oldNode);
  void deleteStateSubtrees(std::vector<char>& dead);
  void reconnectOrphans(std::vector<int>& orphanW);
  bool isWorkspaceAncestor(int maybeAncestor, int node) const;
  void compact();
  void rebuildIndex();
  void prepareForPlanning();
  PlanResult makeResult(PlanStatus status) const;

  RobotLimits limits_;
  PlannerParams params_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  EdgeGenerator edges_;
  std::shared_ptr<const DistanceField> field_;
  std::unique_ptr<CollisionChecker> checker_;
  bool mapDirty_ = false;
  bool hasProblem_ = false;
  Goal goal_;
  std::vector<WNode> wnodes_;
  std::vector<XNode> xnodes_;
  std::vector<char> xAlive_;
  int root_ = -1;
  int bestGoalNode_ = -1;
  double bestGoalCost_ = 0.0;
  double sampleMinX_ = 0, sampleMinY_ = 0, sampleMaxX_ = 0, sampleMaxY_ = 0;
  std::unique_ptr<WorkspaceIndex> index_;
  std::uint64_t totalIterations_ = 0;
  std::uint64_t reconnections_ = 0;
  std::uint64_t edgesSimulated_ = 0;
  // scratch buffers reused across iterations (no allocation in the hot loop)
  std::vector<State> scratch_;
  std::vector<State> best_;
  std::vector<std::size_t> neighbours_;
  std::vector<double> neighbourDist_;
};

}  // namespace dtrrt::core
