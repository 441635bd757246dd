// The travel-time lower bound: exact answers on small grids, and properties on random grids.
#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "dtrrt/core/distance_field.hpp"
#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/eval/lower_bound.hpp"

using namespace dtrrt;
using core::Point2;

namespace {

std::vector<std::string> emptyRoom(int w, int h) {
  std::vector<std::string> rows(h, std::string(w, '.'));
  return rows;
}

// Clearance = centre distance - res*sqrt(2), so with res 0.1 and radius 0.01 exactly the cells within
// Chebyshev distance 1 of an obstacle cell are blocked for the robot.
constexpr double kRes = 0.1;
constexpr double kSmallRobot = 0.01;

}  // namespace

TEST(LowerBound, StraightLineEndsOnTheGoalCircle) {
  const core::DistanceField field(core::gridFromAscii(emptyRoom(30, 12), kRes));
  const auto lb = eval::lowerBound(field, {0.25, 0.6}, {2.75, 0.6, 0.3}, kSmallRobot, 1.0, 0.6);
  ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok) << lb.message;
  EXPECT_NEAR(lb.length, 2.2, 1e-9);
  EXPECT_NEAR(lb.time, 2.2 / 1.0 + 1.0 / (2 * 0.6), 1e-9);
  ASSERT_EQ(lb.path.size(), 2U);
  EXPECT_NEAR(lb.path.back().x, 2.45, 1e-9);
  EXPECT_NEAR(eval::pathLength(lb.path), lb.length, 1e-9);
}

TEST(LowerBound, BendsAroundTheInflatedCornersOfAWall) {
  auto rows = emptyRoom(40, 20);
  for (int j = 0; j < 12; ++j) rows[19 - j][19] = rows[19 - j][20] = '#';  // wall x in [1.9, 2.1), y < 1.2
  const core::DistanceField field(core::gridFromAscii(rows, kRes));
  // Blocked for the robot: x in [1.8, 2.2), y < 1.3; the path wraps the corners (1.8, 1.3) and (2.2, 1.3).
  const auto lb = eval::lowerBound(field, {0.5, 0.3}, {3.5, 0.3, 0.2}, kSmallRobot, 1.0, 0.6);
  ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok) << lb.message;
  const double expected = 2.0 * std::hypot(1.3, 1.0) + 0.4 - 0.2;
  EXPECT_NEAR(lb.length, expected, 1e-9);
  ASSERT_EQ(lb.path.size(), 4U);
  EXPECT_NEAR(lb.path[1].x, 1.8, 1e-9);
  EXPECT_NEAR(lb.path[1].y, 1.3, 1e-9);
  EXPECT_NEAR(lb.path[2].x, 2.2, 1e-9);
  EXPECT_GT(lb.length, 3.0 - 0.2);  // longer than the blocked straight line
}

TEST(LowerBound, StartInsideTheGoalDiscCostsNothing) {
  const core::DistanceField field(core::gridFromAscii(emptyRoom(10, 10), kRes));
  const auto lb = eval::lowerBound(field, {0.5, 0.5}, {0.6, 0.5, 0.3}, kSmallRobot, 1.0, 0.6);
  ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok);
  EXPECT_EQ(lb.length, 0.0);
  EXPECT_EQ(lb.time, 0.0);
}

TEST(LowerBound, ReportsUnreachableBlockedAndInvalidInputs) {
  auto rows = emptyRoom(30, 10);
  for (auto& r : rows) r[15] = '#';  // a full wall
  const core::DistanceField field(core::gridFromAscii(rows, kRes));
  EXPECT_EQ(eval::lowerBound(field, {0.5, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::GoalUnreachable);
  EXPECT_EQ(eval::lowerBound(field, {1.55, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::StartBlocked);
  EXPECT_EQ(eval::lowerBound(field, {-1.0, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::StartBlocked);
  EXPECT_EQ(eval::lowerBound(field, {NAN, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::InvalidInput);
  EXPECT_EQ(eval::lowerBound(field, {0.5, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 0, 0.6).status,
            eval::LowerBoundStatus::InvalidInput);
  EXPECT_EQ(eval::lowerBound(core::DistanceField{}, {0.5, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::InvalidInput);
}

TEST(LowerBound, GoalReachableOnlyThroughAGapInTheDisc) {
  // The goal centre sits inside an obstacle; only the disc's left part is free.
  auto rows = emptyRoom(40, 10);
  for (int j = 0; j < 10; ++j) {
    for (int i = 30; i < 40; ++i) rows[j][i] = '#';
  }
  const core::DistanceField field(core::gridFromAscii(rows, kRes));
  const auto lb = eval::lowerBound(field, {0.5, 0.5}, {3.1, 0.5, 0.5}, kSmallRobot, 1, 0.6);
  ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok) << lb.message;
  EXPECT_GT(lb.length, 2.0);   // the disc starts at x = 2.6; the robot can go up to x < 2.9
  EXPECT_LT(lb.length, 2.15);  // first free cell centre inside the disc: x = 2.65
}

TEST(LowerBound, SegmentFreeRefusesDiagonalSqueezesAndAllowsWallEdges) {
  auto rows = emptyRoom(14, 14);
  rows[13 - 5][5] = '#';  // blocked for the robot: cells [4, 6]^2
  rows[13 - 8][8] = '#';  // and [7, 9]^2, touching the first block at grid point (7, 7)
  const core::DistanceField field(core::gridFromAscii(rows, kRes));
  EXPECT_TRUE(eval::segmentFree(field, {0.15, 0.15}, {1.25, 0.15}, kSmallRobot));
  EXPECT_FALSE(eval::segmentFree(field, {0.75, 0.65}, {0.65, 0.75}, kSmallRobot));  // through (7, 7)
  EXPECT_TRUE(eval::segmentFree(field, {0.4, 0.4}, {0.4, 0.7}, kSmallRobot));       // along the block's edge
  EXPECT_FALSE(eval::segmentFree(field, {0.5, 0.4}, {0.5, 0.7}, kSmallRobot));      // through the block
  EXPECT_FALSE(eval::segmentFree(field, {0.15, 0.15}, {1.55, 0.15}, kSmallRobot));  // leaves the map
}

TEST(LowerBound, MinTravelTimeIsExactForShortPaths) {
  EXPECT_NEAR(eval::minTravelTime(10.0, 1.0, 0.5), 11.0, 1e-12);
  EXPECT_NEAR(eval::minTravelTime(0.25, 1.0, 0.5), 1.0, 1e-12);  // sqrt(2 * 0.25 / 0.5)
  EXPECT_EQ(eval::minTravelTime(0.0, 1.0, 0.5), 0.0);
}

namespace {

// 8-connected Dijkstra over free cell centres (no corner cutting), from the start cell to the first cell
// centre inside the goal disc: a feasible path, so never shorter than the bound.
double gridPathLength(const core::DistanceField& f, Point2 s, const core::Goal& goal, double r) {
  const auto& g = f.grid();
  auto isFree = [&](int i, int j) {
    if (!g.inBounds(i, j)) return false;
    const Point2 c = g.cellCenter(i, j);
    return f.clearance(c.x, c.y) > r;
  };
  std::vector<double> d(static_cast<std::size_t>(g.width) * g.height, INFINITY);
  using E = std::pair<double, int>;
  std::priority_queue<E, std::vector<E>, std::greater<>> q;
  int si = 0, sj = 0;
  g.worldToCell(s.x, s.y, si, sj);
  const Point2 c0 = g.cellCenter(si, sj);
  d[sj * g.width + si] = std::hypot(c0.x - s.x, c0.y - s.y);
  q.push({d[sj * g.width + si], sj * g.width + si});
  while (!q.empty()) {
    auto [du, u] = q.top();
    q.pop();
    if (du > d[u]) continue;
    const int i = u % g.width, j = u / g.width;
    if (goal.contains(g.cellCenter(i, j).x, g.cellCenter(i, j).y)) return du;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if ((di == 0 && dj == 0) || !isFree(i + di, j + dj) || !isFree(i + di, j) || !isFree(i, j + dj))
          continue;
        const int v = (j + dj) * g.width + i + di;
        const double nd = du + std::hypot(di, dj) * g.resolution;
        if (nd < d[v]) d[v] = nd, q.push({nd, v});
      }
    }
  }
  return INFINITY;
}

}  // namespace

TEST(LowerBound, RandomGridsBoundFeasiblePathsAndStayFree) {
  std::mt19937 rng(7);
  int compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    auto rows = emptyRoom(40, 30);
    std::uniform_int_distribution<int> x(0, 39), y(0, 29), size(1, 5);
    for (int k = 0; k < 12; ++k) {
      const int i0 = x(rng), j0 = y(rng), w = size(rng), h = size(rng);
      for (int j = j0; j < std::min(30, j0 + h); ++j) {
        for (int i = i0; i < std::min(40, i0 + w); ++i) rows[j][i] = '#';
      }
    }
    const core::DistanceField field(core::gridFromAscii(rows, kRes));
    const Point2 s{0.25 + 0.1 * (trial % 3), 0.35};
    const core::Goal goal{3.6, 2.6, 0.25};
    const auto lb = eval::lowerBound(field, s, goal, kSmallRobot, 1.0, 0.6);
    const double grid = gridPathLength(field, s, goal, kSmallRobot);
    if (lb.status != eval::LowerBoundStatus::Ok) {
      if (lb.status == eval::LowerBoundStatus::GoalUnreachable) {
        EXPECT_TRUE(std::isinf(grid)) << trial;
      }
      continue;
    }
    ++compared;
    EXPECT_LE(lb.length, grid + 1e-9) << trial;
    EXPECT_GE(lb.length, std::hypot(goal.x - s.x, goal.y - s.y) - goal.radius - 1e-9) << trial;
    EXPECT_NEAR(eval::pathLength(lb.path), lb.length, 1e-9) << trial;
    for (std::size_t k = 1; k < lb.path.size(); ++k) {
      EXPECT_TRUE(eval::segmentFree(field, lb.path[k - 1], lb.path[k], kSmallRobot)) << trial << " seg " << k;
    }
    EXPECT_LE(std::hypot(lb.path.back().x - goal.x, lb.path.back().y - goal.y), goal.radius + 1e-9);
  }
  EXPECT_GT(compared, 10);
}
