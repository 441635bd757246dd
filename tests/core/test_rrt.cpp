// The conventional RRT baseline: same edges and result types, valid trees, repeatable.
#include <gtest/gtest.h>

#include "dtrrt/core/rrt.hpp"
#include "tree_check.hpp"

using namespace dtrrt::core;

namespace {
OccupancyGrid smallRoom() {
  std::vector<std::string> rows(30, std::string(60, '.'));
  for (int k = 0; k < 60; ++k) rows[0][k] = rows[29][k] = '#';
  for (int k = 0; k < 30; ++k) rows[k][0] = rows[k][59] = '#';
  for (int k = 14; k < 30; ++k) rows[k][30] = '#';
  return gridFromAscii(rows, 0.1);  // 6 m x 3 m, wall with a gap at the top
}
}  // namespace

TEST(Rrt, SolvesWithValidTreeAndRepeats) {
  const RobotLimits l;
  const PlannerParams p;
  const OccupancyGrid grid = smallRoom();
  const PlanRequest req{{1.0, 1.0, 0.0, 0.0, 0.0}, {5.0, 1.0, 0.4}};
  RrtPlanner a(l, p, 7), b(l, p, 7);
  ASSERT_TRUE(a.setMap(grid).ok());
  ASSERT_TRUE(b.setMap(grid).ok());
  ASSERT_EQ(a.setProblem(req), PlanStatus::Accepted);
  ASSERT_EQ(b.setProblem(req), PlanStatus::Accepted);
  const PlanResult ra = a.solve(nullptr, {20000, true});
  const PlanResult rb = b.solve(nullptr, {20000, true});
  ASSERT_EQ(ra.status, PlanStatus::Solved);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(ra.travelTime, rb.travelTime);
  EXPECT_EQ(dtrrt::test::checkTrajectory(ra.trajectory, grid, l, p.controlCycle), "");
  EXPECT_EQ(dtrrt::test::checkTree(a.treeView(), grid, l, p.controlCycle), "");
  EXPECT_TRUE(a.treeView().workspace.empty());
  // Anytime: more iterations never make the best worse.
  const PlanResult more = a.solve(nullptr, {2000, false});
  EXPECT_LE(more.travelTime, ra.travelTime);
  EXPECT_EQ(more.seed, 7U);
}

TEST(Rrt, RejectsBadInput) {
  RrtPlanner p(RobotLimits{}, PlannerParams{}, 1);
  EXPECT_EQ(p.setProblem({}), PlanStatus::NoMap);
  ASSERT_TRUE(p.setMap(smallRoom()).ok());
  EXPECT_EQ(p.setProblem({{3.05, 0.8, 0, 0, 0}, {5.0, 1.0, 0.4}}), PlanStatus::StartInCollision);
  EXPECT_EQ(p.setProblem({{1.0, 1.0, std::nan(""), 0, 0}, {5.0, 1.0, 0.4}}), PlanStatus::InvalidInput);
  EXPECT_EQ(p.solve(nullptr, {5, false}).status, PlanStatus::NoProblem);
}
