#pragma once

#include "dtrrt/expected.hpp"
// The conventional kinodynamic RRT the paper compares against (DESIGN §2): one state tree, nearest node by a
// state-space metric, extension only from that node with the same four edge types, rejection on failure.
#include <memory>
#include <random>
#include <vector>

#include "dtrrt/core/planner.hpp"

namespace dtrrt::core {

class RrtPlanner final : public Planner {
 public:
  RrtPlanner(const RobotLimits& limits, const PlannerParams& params, std::uint64_t seed);
  ~RrtPlanner() override;

  const char* name() const override { return "rrt"; }
  Expected<void> setMap(const OccupancyGrid& grid, DistanceFieldOptions options = {}) override;
  void setMap(std::shared_ptr<const DistanceField> field) override;
  Expected<void> applyMapPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data) override;
  PlanStatus setProblem(const PlanRequest& request) override;
  PlanResult solve(const StopPredicate& stop, const SolveLimits& limits = {}) override;
  PlanResult bestSolution() const override;
  TreeView treeView() const override;
  std::uint64_t seed() const override { return seed_; }

  /// Weight (m per rad) of the heading term of the metric: d^2 = dx^2 + dy^2 + (w * |h_node - h_sample|)^2,
  /// with headings as unit vectors so that a k-d tree can search it.
  static constexpr double kHeadingWeight = 0.5;

  struct Node {
    State x;
    int parent = -1;
    double cost = 0.0;
    std::vector<State> edge;
  };

 private:
  void iterate();
  void addNode(int parent, NodeType type);
  PlanResult makeResult(PlanStatus status) const;

  struct Index;
  RobotLimits limits_;
  PlannerParams params_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  EdgeGenerator edges_;
  std::shared_ptr<const DistanceField> field_;
  std::shared_ptr<DistanceField> ownedField_;  ///< field_ when this planner built it, so it may patch in place
  std::unique_ptr<CollisionChecker> checker_;
  bool hasProblem_ = false;
  Goal goal_;
  std::vector<Node> nodes_;
  std::unique_ptr<Index> index_;
  int bestGoalNode_ = -1;
  int nearestToGoal_ = -1;
  std::uint64_t totalIterations_ = 0;
  std::vector<State> scratch_;
};

}  // namespace dtrrt::core
