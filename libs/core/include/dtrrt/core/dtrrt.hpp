#pragma once

#include "dtrrt/expected.hpp"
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
  Expected<void> setMap(const OccupancyGrid& grid, DistanceFieldOptions options = {}) override;
  void setMap(std::shared_ptr<const DistanceField> field) override;
  Expected<void> applyMapPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data) override;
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
  /// Refinement passes that found a faster trajectory and added it to the tree.
  std::uint64_t refinements() const { return refinements_; }

  struct WNode {
    Point2 q;
    int parent = -1;
    int state = -1;  ///< its state node (within E_r)
    NodeType type = NodeType::Move;
    bool alive = true;
  };
  struct XNode {
    State x;  ///< end state of the edge
    int parent = -1;
    int wnode = -1;
    double cost = 0.0;        ///< time from the root (s)
    double arrival = 0.0;     ///< time at which its edge first enters the goal region (inf if it does not)
    std::vector<State> edge;  ///< states after the parent's end, ending at x
    std::vector<int> children;
    bool alive = true;
  };
  /// Raw node arrays (dead nodes have alive = false) for white-box tests.
  const std::vector<WNode>& workspaceNodes() const { return wnodes_; }
  const std::vector<XNode>& stateNodes() const { return xnodes_; }
  int rootIndex() const { return root_; }
  /// The state the trees grow from (after updateTargetTrajectory: the end of the committed part).
  State root() const { return root_ >= 0 ? xnodes_[root_].x : State{}; }
  const Goal& goal() const { return goal_; }
  int bestGoalNode() const { return bestGoalNode_; }

 private:
  // Algorithm I
  void iterate();
  Point2 randomSample();
  bool bridgeSample(Point2& m);
  bool extendWorkspace(Point2 qRand, int& qNear, Point2& qNew, NodeType& type);
  int findParentState(int qNear, Point2 qNew, NodeType type, double& bestCost);
  int addNodes(int wParent, Point2 qNew, NodeType type, int xParent, double cost);
  void reconnectTrees(int qNew, int xNew);
  void reconnectNeighbours(int q, int x, bool mayCascade);
  void reconnect(int n, int xNew, double newCost);
  void tryGoalConnection(int qNew, int xNew);
  void updateArrival(int x);
  double minTravelTime(const State& s, double d) const;
  void recomputeBest();
  // Best-trajectory refinement (dtrrt_refine.cpp)
  struct RefinePoint;
  void refineStep();
  void beginRefinePass();
  void refineRow(std::size_t i);
  void refineFrom(std::size_t i, const State& from, double t0, bool fromOld);
  void insertRefinedChain();
  int refineBaseNode(const RefinePoint& p);
  int splitStateNode(int child, std::size_t split);
  // Algorithm II
  int findTrajectory();
  int branchingTree(int target, Trajectory& committed);
  void segmentRootEdges();
  Trajectory getTrajectory(int target, int from, double t0) const;
  // bookkeeping (dtrrt_tree.cpp)
  int newStateNode(int parent, std::vector<State>&& edge, double cost, int wnode);
  int newWorkspaceNode(Point2 q, int parent, NodeType type);
  void detachChild(int parent, int child);
  void retireStateKeepingChildren(int x);
  std::size_t deleteMarked(std::vector<char>& dead);
  void reconnectOrphans(const std::vector<int>& orphans);
  void reconnectGoal();
  bool isWorkspaceAncestor(int maybeAncestor, int node) const;
  void compactIfSparse();
  void compact();
  void prepareForPlanning();
  PlanResult makeResult(PlanStatus status) const;
  bool segmentFree(Point2 a, Point2 b) const;

  RobotLimits limits_;
  PlannerParams params_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  EdgeGenerator edges_;
  std::shared_ptr<const DistanceField> field_;
  std::shared_ptr<DistanceField> ownedField_;  ///< field_ when this planner built it, so it may patch in place
  std::unique_ptr<CollisionChecker> checker_;
  bool mapDirty_ = false;
  bool hasProblem_ = false;
  Goal goal_;
  Point2 goalTarget_;  ///< free point of the goal region that goal samples aim at
  std::vector<WNode> wnodes_;
  std::vector<XNode> xnodes_;
  std::size_t aliveW_ = 0, aliveX_ = 0;
  int root_ = -1;
  int bestGoalNode_ = -1;
  double sampleMinX_ = 0, sampleMinY_ = 0, sampleMaxX_ = 0, sampleMaxY_ = 0;
  std::unique_ptr<WorkspaceIndex> index_;
  std::uint64_t totalIterations_ = 0;
  std::uint64_t reconnections_ = 0;
  std::uint64_t edgesSimulated_ = 0;
  std::uint64_t refinements_ = 0;
  // scratch buffers reused across iterations (no allocation in the hot loop)
  std::vector<State> scratch_;
  std::vector<State> best_;
  std::vector<std::size_t> neighbours_;
  std::vector<int> cascade_;
  std::vector<std::uint32_t> wStamp_;
  std::uint32_t stamp_ = 0;
  // Refinement pass over waypoints of the best trajectory, valid while treeEpoch_ is unchanged.
  struct RefinePoint {
    Point2 q;
    double heading = 0.0;  ///< the best trajectory's heading there: new edges converge onto it
    NodeType type = NodeType::Move;
    int node = -1;  ///< state node whose edge holds the point (-1: the root; the goal target: its index)
    std::size_t index = 0;
    double oldTime = 0.0;  ///< when the best trajectory passes it
    State oldState;        ///< its state there (node's edge may change while the pass runs)
    bool oldUsable =
        true;  ///< the best trajectory's state there can stop safely (so a new edge may start there)
  };
  struct RefineLabel {
    double time = 0.0;  ///< earliest time found by a new edge (the arrival for the goal)
    int pred = -1;
    bool fromOld = false;     ///< pred's state is the best trajectory's, not a new label's
    std::vector<State> edge;  ///< from pred's state
  };
  std::vector<RefinePoint> refinePoints_;  ///< waypoints; the last is the goal target
  std::vector<RefineLabel> refineLabels_;
  std::size_t refineCursor_ = 0;
  bool refineActive_ = false;
  double refinedArrival_ = -1.0;  ///< best arrival when the last pass started
  std::uint64_t refineEpoch_ = 0, treeEpoch_ = 1;
};

}  // namespace dtrrt::core
