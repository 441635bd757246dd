// DT-RRT on tiny ASCII maps: valid trees, determinism, reconnection, deletion after a map change, branching.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>
#include <tuple>

#include "dtrrt/core/dtrrt.hpp"
#include "tree_check.hpp"

using namespace dtrrt::core;

namespace {

// 8 m x 4 m room with a wall and a 1.2 m gap ('#' = 0.1 m cells).
const std::vector<std::string> kRoom = {
    "################################################################################",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#..............................................................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "#.......................................##.....................................#",
    "################################################################################",
};

struct Fixture {
  RobotLimits limits;
  PlannerParams params;
  OccupancyGrid grid = gridFromAscii(kRoom, 0.1);
  PlanRequest request{{1.0, 1.0, 0.0, 0.0, 0.0}, {7.0, 1.0, 0.4}};

  std::unique_ptr<DtRrtPlanner> make(std::uint64_t seed) const {
    auto p = std::make_unique<DtRrtPlanner>(limits, params, seed);
    EXPECT_TRUE(p->setMap(grid).ok());
    EXPECT_EQ(p->setProblem(request), PlanStatus::Accepted);
    return p;
  }
  std::string check(const DtRrtPlanner& p) const {
    dtrrt::test::TreeCheckOptions o;
    o.extendRadius = params.extendRadius;
    return dtrrt::test::checkTree(p.treeView(), grid, limits, params.controlCycle, o);
  }
};

using Key = std::tuple<double, double, double, double, double>;
Key keyOf(const State& s) {
  return {s.x, s.y, s.theta, s.v, s.omega};
}

}  // namespace

TEST(DtRrt, SolvesTinyMapWithValidTrees) {
  Fixture f;
  auto p = f.make(1);
  const PlanResult r = p->solve(nullptr, {3000, false});
  ASSERT_EQ(r.status, PlanStatus::Solved) << toString(r.status);
  EXPECT_EQ(r.seed, 1U);
  EXPECT_TRUE(f.request.goal.contains(r.trajectory.points.back().x, r.trajectory.points.back().y));
  EXPECT_NEAR(r.travelTime, r.trajectory.duration(), 1e-9);
  EXPECT_EQ(dtrrt::test::checkTrajectory(r.trajectory, f.grid, f.limits, f.params.controlCycle), "");
  EXPECT_EQ(f.check(*p), "");
  EXPECT_GT(p->reconnections(), 0U);
  const TreeView v = p->treeView();
  EXPECT_EQ(v.workspace.size(), r.workspaceNodes);
  EXPECT_EQ(v.states.size(), r.stateNodes);
}

TEST(DtRrt, SameSeedSameResultAndAnytimeKeepsTrees) {
  Fixture f;
  auto a = f.make(42);
  auto b = f.make(42);
  const PlanResult ra = a->solve(nullptr, {1500, false});
  // The same budget split over three calls gives the same trees (solve keeps them between calls).
  b->solve(nullptr, {500, false});
  b->solve(nullptr, {500, false});
  const PlanResult rb = b->solve(nullptr, {500, false});
  ASSERT_EQ(ra.trajectory.points.size(), rb.trajectory.points.size());
  for (std::size_t k = 0; k < ra.trajectory.points.size(); ++k) {
    EXPECT_EQ(ra.trajectory.points[k].x, rb.trajectory.points[k].x);
    EXPECT_EQ(ra.trajectory.points[k].theta, rb.trajectory.points[k].theta);
  }
  EXPECT_EQ(ra.stateNodes, rb.stateNodes);
  EXPECT_EQ(rb.totalIterations, 1500U);
  auto c = f.make(43);
  EXPECT_NE(c->solve(nullptr, {1500, false}).stateNodes, 0U);
}

TEST(DtRrt, StopPredicateAndFirstSolution) {
  Fixture f;
  auto p = f.make(3);
  int calls = 0;
  const PlanResult r = p->solve([&] { return ++calls > 10; });
  EXPECT_EQ(r.iterations, 10U);
  const PlanResult first = p->solve(nullptr, {100000, true});
  EXPECT_EQ(first.status, PlanStatus::Solved);
  EXPECT_LT(first.iterations, 100000U);
}

TEST(DtRrt, CostOfTheBestTrajectoryNeverRises) {
  Fixture f;
  auto p = f.make(5);
  double last = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 20; ++k) {
    const PlanResult r = p->solve(nullptr, {200, false});
    if (r.status == PlanStatus::Solved) {
      EXPECT_LE(r.travelTime, last + 1e-9);
      last = r.travelTime;
    }
  }
  EXPECT_LT(last, 1e9);
}

// Refinement re-solves the best trajectory's route with shortcut edges. Its nodes are ordinary nodes (the
// independent tree check replays, collision-checks and stop-checks every edge), and with the same iterations
// soon after the first solution (one pass is a few dozen iterations) it ends sooner than the planner without
// it, on most seeds and at the median.
TEST(DtRrt, RefinementAddsValidNodesAndShortensTheTrajectory) {
  Fixture f;
  f.request.start.theta = 1.5;  // a first solution with a turn to refine
  std::vector<double> with, without;
  std::uint64_t passes = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    for (const int window : {12, 0}) {
      f.params.refineWindow = window;
      auto p = f.make(seed);
      ASSERT_EQ(p->solve(nullptr, {20000, true}).status, PlanStatus::Solved);
      const PlanResult r = p->solve(nullptr, {40, false});
      ASSERT_EQ(r.status, PlanStatus::Solved);
      EXPECT_EQ(f.check(*p), "") << "seed " << seed << " window " << window;
      EXPECT_EQ(dtrrt::test::checkTrajectory(r.trajectory, f.grid, f.limits, f.params.controlCycle), "");
      (window > 0 ? with : without).push_back(r.travelTime);
      if (window > 0) passes += p->refinements();
    }
  }
  EXPECT_GE(passes, 6U);
  std::size_t better = 0;
  for (std::size_t k = 0; k < with.size(); ++k) better += with[k] < without[k] - 1e-9 ? 1 : 0;
  EXPECT_GE(better, 7U);
  std::sort(with.begin(), with.end());
  std::sort(without.begin(), without.end());
  EXPECT_LT(with[with.size() / 2], without[without.size() / 2]);
}

// Reconnection replaces a workspace node's state by a cheaper one; the old state's children keep their end
// states and costs (their edges are extended backwards), so no node gets dearer and no child disappears.
TEST(DtRrt, ReconnectionNeverRaisesCostAndKeepsChildren) {
  Fixture f;
  auto p = f.make(9);
  std::uint64_t reconnections = 0;
  for (int it = 0; it < 1500; ++it) {
    const auto wBefore = p->workspaceNodes();
    const auto xBefore = p->stateNodes();
    p->solve(nullptr, {1, false});
    const auto& w = p->workspaceNodes();
    const auto& x = p->stateNodes();
    ASSERT_GE(x.size(), xBefore.size());  // no deletion without a map change, so indices are stable
    for (std::size_t k = 0; k < wBefore.size(); ++k) {
      ASSERT_TRUE(w[k].alive);
      ASSERT_LE(x[w[k].state].cost, xBefore[wBefore[k].state].cost + 1e-12) << "workspace node " << k;
    }
    for (std::size_t k = 0; k < xBefore.size(); ++k) {
      if (!xBefore[k].alive) continue;
      if (x[k].alive) {
        ASSERT_EQ(keyOf(x[k].x), keyOf(xBefore[k].x));
        ASSERT_EQ(x[k].cost, xBefore[k].cost);
        continue;
      }
      // Retired: only by reconnection, so its workspace node now has a cheaper state node.
      ++reconnections;
      const int wk = xBefore[k].wnode;
      ASSERT_NE(w[wk].state, static_cast<int>(k));
      ASSERT_LT(x[w[wk].state].cost, xBefore[k].cost) << "state " << k << " vanished without reconnection";
      for (const int c :
           xBefore[k].children) {   // children live on unchanged (or were reconnected themselves)
        if (!x[c].alive) continue;  // checked as retired above/below
        ASSERT_EQ(keyOf(x[c].x), keyOf(xBefore[c].x))
            << "child " << c << " of reconnected " << k << " changed";
        ASSERT_EQ(x[c].cost, xBefore[c].cost);
      }
    }
  }
  EXPECT_GT(reconnections, 0U);
  EXPECT_EQ(f.check(*p), "");
}

TEST(DtRrt, MapChangeDeletesExactlyCollidingNodesAndDescendants) {
  Fixture f;
  auto p = f.make(17);
  p->solve(nullptr, {2000, false});
  ASSERT_EQ(f.check(*p), "");
  const TreeView before = p->treeView();
  // New obstacle: a 1 m x 1 m box in the middle of the left room.
  OccupancyGrid changed = f.grid;
  std::vector<std::int8_t> block(10 * 10, kOccupied);
  ASSERT_TRUE(changed.applyPatch(15, 15, 10, 10, block).ok());
  const DistanceField field(changed);
  const CollisionChecker checker(&field, f.limits, f.params.controlCycle);
  // Expected survivors, computed from the view: a node dies if its edge collides or it cannot stop, or an
  // ancestor dies.
  std::vector<int> dead(before.states.size(), -1);
  std::function<bool(int)> dies = [&](int k) -> bool {
    if (dead[k] >= 0) return dead[k] == 1;
    const auto& n = before.states[k];
    bool d = false;
    if (k != before.root) {
      d = dies(n.parent) || !checker.sweptFree(before.states[n.parent].x, n.edge.data(), n.edge.size()) ||
          !checker.canStopSafely(n.x);
    }
    dead[k] = d ? 1 : 0;
    return d;
  };
  std::multiset<Key> expected;
  int expectedDead = 0;
  for (std::size_t k = 0; k < before.states.size(); ++k) {
    if (dies(static_cast<int>(k))) {
      ++expectedDead;
    } else {
      expected.insert(keyOf(before.states[k].x));
    }
  }
  ASSERT_GT(expectedDead, 0);
  // The patch repairs at once: the colliding nodes go, and (no goal node surviving) the nodes nearest the
  // goal try an edge to it, which may add up to 16 goal nodes.
  ASSERT_TRUE(p->applyMapPatch(15, 15, 10, 10, block).ok());
  EXPECT_EQ(p->deleteCollidingNodes(), 0U);
  const TreeView after = p->treeView();
  std::multiset<Key> actual;
  for (const auto& n : after.states) actual.insert(keyOf(n.x));
  std::multiset<Key> extra;
  std::set_difference(actual.begin(), actual.end(), expected.begin(), expected.end(),
                      std::inserter(extra, extra.begin()));
  EXPECT_EQ(actual.size(), expected.size() + extra.size()) << "a node that should survive is gone";
  EXPECT_LE(extra.size(), 16U);
  for (const Key& k : extra) {
    EXPECT_LE(std::hypot(std::get<0>(k) - f.request.goal.x, std::get<1>(k) - f.request.goal.y),
              f.params.extendRadius + f.request.goal.radius)
        << "a node added by the repair is not a goal connection";
  }
  EXPECT_EQ(after.workspace.size(), after.states.size());
  EXPECT_EQ(dtrrt::test::checkTree(after, changed, f.limits, f.params.controlCycle), "");
  // Planning goes on around the new obstacle.
  const PlanResult r = p->solve(nullptr, {3000, false});
  EXPECT_EQ(r.status, PlanStatus::Solved);
  EXPECT_EQ(dtrrt::test::checkTrajectory(r.trajectory, changed, f.limits, f.params.controlCycle), "");
}

TEST(DtRrt, BranchingKeepsExactlyWhatStemsFromTheNewRoot) {
  Fixture f;
  auto p = f.make(23);
  p->solve(nullptr, {2000, false});
  const TreeView before = p->treeView();
  // The root child on the way to the best node, and everything below it.
  const PlanResult best = p->bestSolution();
  ASSERT_EQ(best.status, PlanStatus::Solved);
  int target = p->bestGoalNode();
  const auto& raw = p->stateNodes();
  int child = target;
  while (raw[child].parent != p->rootIndex()) child = raw[child].parent;
  std::multiset<Key> branch;  // end states of the branch's nodes
  std::vector<int> stack{child};
  while (!stack.empty()) {
    const int x = stack.back();
    stack.pop_back();
    branch.insert(keyOf(raw[x].x));
    for (int c : raw[x].children) stack.push_back(c);
  }
  std::set<Key> childEdge;
  for (const State& s : raw[child].edge) childEdge.insert(keyOf(s));
  const std::size_t branchNodes = branch.size();
  const State current = raw[p->rootIndex()].x;
  const TargetUpdate u = p->updateTargetTrajectory(current);
  ASSERT_EQ(u.status, PlanStatus::Solved);
  EXPECT_TRUE(u.reachesGoal);
  EXPECT_GT(u.committedUntil, 0.0);
  EXPECT_LE(u.committedUntil, raw.empty() ? 0.0 : 1e9);
  EXPECT_EQ(dtrrt::test::checkTrajectory(u.trajectory, f.grid, f.limits, f.params.controlCycle), "");
  const TreeView after = p->treeView();
  std::multiset<Key> keptFromBranch;
  for (const auto& n : after.states) {
    const Key k = keyOf(n.x);
    const bool inBranch = branch.count(k) > 0;
    EXPECT_TRUE(inBranch || childEdge.count(k) > 0) << "a node that does not stem from the new root survived";
    if (inBranch) keptFromBranch.insert(k);
  }
  EXPECT_EQ(keptFromBranch.size(), branchNodes) << "a node of the branch was dropped";
  EXPECT_EQ(keptFromBranch, branch);
  EXPECT_EQ(f.check(*p), "");
  // The new root is where the committed part ends.
  const State& root = after.states[after.root].x;
  EXPECT_DOUBLE_EQ(root.x,
                   u.trajectory.points[static_cast<std::size_t>(std::lround(u.committedUntil / 0.1))].x);
  EXPECT_LT(after.states.size(), before.states.size());
  // Planning continues from the new root.
  EXPECT_EQ(p->solve(nullptr, {500, false}).status, PlanStatus::Solved);
  EXPECT_EQ(f.check(*p), "");
}

TEST(DtRrt, ReplanningLoopReachesTheGoal) {
  // The planner node's cycle: plan a little, update the target trajectory, "drive" the committed part
  // exactly.
  Fixture f;
  auto p = f.make(31);
  State robot = f.request.start;
  bool arrived = false;
  for (int cycle = 0; cycle < 60 && !arrived; ++cycle) {
    p->solve(nullptr, {300, false});
    const TargetUpdate u = p->updateTargetTrajectory(robot);
    ASSERT_NE(u.status, PlanStatus::InvalidInput);
    if (u.trajectory.points.size() < 2) continue;
    const auto k = static_cast<std::size_t>(std::lround(u.committedUntil / f.params.controlCycle));
    robot = toState(u.trajectory.points[std::min(k, u.trajectory.points.size() - 1)]);
    arrived = f.request.goal.contains(robot.x, robot.y) ||
              (u.reachesGoal && u.committedUntil >= u.trajectory.duration() - 1e-9);
    ASSERT_EQ(f.check(*p), "") << "cycle " << cycle;
  }
  EXPECT_TRUE(arrived);
}

TEST(DtRrt, GoalAtTheRobotIsSolvedWithoutMotion) {
  Fixture f;
  auto p = f.make(2);
  ASSERT_EQ(p->setGoal({1.1, 1.0, 0.3}), PlanStatus::Accepted);
  const TargetUpdate u = p->updateTargetTrajectory(f.request.start);
  EXPECT_EQ(u.status, PlanStatus::Solved);
  EXPECT_TRUE(u.reachesGoal);
  EXPECT_EQ(u.trajectory.points.size(), 1U);
}

TEST(DtRrt, TranslateTreeMovesEverythingRigidly) {
  Fixture f;
  auto p = f.make(4);
  p->solve(nullptr, {800, false});
  const TreeView before = p->treeView();
  State corrected = before.states[before.root].x;
  corrected.x += 0.05;
  corrected.y -= 0.03;
  p->translateTree(corrected);
  const TreeView after = p->treeView();
  ASSERT_EQ(after.states.size(), before.states.size());
  for (std::size_t k = 0; k < after.states.size(); ++k) {
    EXPECT_NEAR(after.states[k].x.x, before.states[k].x.x + 0.05, 1e-9);
    EXPECT_NEAR(after.states[k].x.y, before.states[k].x.y - 0.03, 1e-9);
  }
  p->deleteCollidingNodes();
  EXPECT_EQ(f.check(*p), "");
}

TEST(DtRrt, RejectsBadInput) {
  Fixture f;
  DtRrtPlanner p(f.limits, f.params, 1);
  EXPECT_EQ(p.setProblem(f.request), PlanStatus::NoMap);
  EXPECT_EQ(p.solve(nullptr, {10, false}).status, PlanStatus::NoMap);
  ASSERT_TRUE(p.setMap(f.grid).ok());
  EXPECT_EQ(p.solve(nullptr, {10, false}).status, PlanStatus::NoProblem);
  PlanRequest r = f.request;
  r.start.x = std::nan("");
  EXPECT_EQ(p.setProblem(r), PlanStatus::InvalidInput);
  r = f.request;
  r.start = {4.0, 1.0, 0.0, 0.0, 0.0};  // inside the wall
  EXPECT_EQ(p.setProblem(r), PlanStatus::StartInCollision);
  r = f.request;
  r.goal = {4.05, 1.5, 0.05};
  EXPECT_EQ(p.setProblem(r), PlanStatus::GoalInCollision);
  r.goal = {40.0, 1.5, 0.3};
  EXPECT_EQ(p.setProblem(r), PlanStatus::GoalOutsideMap);
  r = f.request;
  r.start.x = -3.0;
  EXPECT_EQ(p.setProblem(r), PlanStatus::StartOutsideMap);
  r = f.request;
  r.start.v = 5.0;
  EXPECT_EQ(p.setProblem(r), PlanStatus::InvalidInput);
  OccupancyGrid bad = f.grid;
  bad.cells.pop_back();
  EXPECT_FALSE(p.setMap(bad).ok());
  EXPECT_FALSE(p.applyMapPatch(-1, 0, 2, 2, {0, 0, 0, 0}).ok());
  EXPECT_EQ(p.setProblem(f.request), PlanStatus::Accepted);
  EXPECT_EQ(p.updateTargetTrajectory({std::nan(""), 0, 0, 0, 0}).status, PlanStatus::InvalidInput);
}
