// The four edge types: reach their targets, respect the limits (independent replay), stop safely, and the
// swept check agrees with an exact check at a finer step.
#include <gtest/gtest.h>

#include <random>

#include "dtrrt/core/edge.hpp"
#include "tree_check.hpp"

using namespace dtrrt::core;
using dtrrt::test::checkStep;

namespace {

OccupancyGrid emptyRoom(int n = 200) {
  std::vector<std::string> rows(n, std::string(n, '.'));
  for (int k = 0; k < n; ++k) rows[0][k] = rows[n - 1][k] = rows[k][0] = rows[k][n - 1] = '#';
  return gridFromAscii(rows, 0.05);  // 10 m x 10 m
}

void expectAdmissible(const State& from, const std::vector<State>& edge, const RobotLimits& l, double dt) {
  State prev = from;
  for (std::size_t k = 0; k < edge.size(); ++k) {
    const std::string err = checkStep(prev, edge[k], l, dt);
    ASSERT_TRUE(err.empty()) << "step " << k << ": " << err;
    prev = edge[k];
  }
}

}  // namespace

TEST(Edges, AllFourTypesReachTheirTarget) {
  const RobotLimits l;
  const PlannerParams p;
  const OccupancyGrid grid = emptyRoom();
  const DistanceField field(grid);
  const CollisionChecker checker(&field, l, p.controlCycle);
  const EdgeGenerator gen(l, p);
  const State stop{3.0, 5.0, 0.0, 0.0, 0.0};
  const State move{3.0, 5.0, 0.0, 0.8, 0.0};
  std::vector<State> out;
  for (const State& from : {stop, move}) {
    for (NodeType end : {NodeType::Stop, NodeType::Move}) {
      for (Point2 target : {Point2{4.5, 5.0}, Point2{4.6, 5.4}, Point2{4.8, 4.4}}) {
        const EdgeOutcome r = gen.generate(from, target, end, &checker, out);
        ASSERT_EQ(r, EdgeOutcome::Reached)
            << static_cast<int>(edgeType(from, end)) << " to " << target.x << "," << target.y;
        expectAdmissible(from, out, l, p.controlCycle);
        EXPECT_LE(std::hypot(out.back().x - target.x, out.back().y - target.y), p.extendRadius);
        if (end == NodeType::Stop) {
          EXPECT_TRUE(isStopped(out.back()));
        } else {
          EXPECT_GT(out.back().v, 0.0);
        }
        EXPECT_TRUE(dtrrt::test::canStopExact(grid, out.back(), l, p.controlCycle));
      }
    }
  }
  EXPECT_EQ(edgeType(stop, NodeType::Stop), EdgeType::StopStop);
  EXPECT_EQ(edgeType(stop, NodeType::Move), EdgeType::StopMove);
  EXPECT_EQ(edgeType(move, NodeType::Move), EdgeType::MoveMove);
  EXPECT_EQ(edgeType(move, NodeType::Stop), EdgeType::MoveStop);
}

TEST(Edges, StopStartTurnsOnTheSpotFirst) {
  const RobotLimits l;
  const PlannerParams p;
  const EdgeGenerator gen(l, p);
  std::vector<State> out;
  const State from{0.0, 0.0, 0.0, 0.0, 0.0};
  ASSERT_EQ(gen.generate(from, {-1.5, 0.0}, NodeType::Stop, nullptr, out), EdgeOutcome::Reached);
  // The first states rotate in place.
  ASSERT_GT(out.size(), 5U);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(out[k].v, 0.0);
    EXPECT_NE(out[k].omega, 0.0);
  }
}

TEST(Edges, BlockedEdgesAreRejected) {
  const RobotLimits l;
  const PlannerParams p;
  std::vector<std::string> rows(40, std::string(40, '.'));
  for (int r = 0; r < 40; ++r) rows[r][20] = '#';  // wall at x = 1.0 .. 1.05
  const OccupancyGrid grid = gridFromAscii(rows, 0.05);
  const DistanceField field(grid);
  const CollisionChecker checker(&field, l, p.controlCycle);
  const EdgeGenerator gen(l, p);
  std::vector<State> out;
  EXPECT_EQ(gen.generate({0.5, 1.0, 0.0, 0.0, 0.0}, {1.6, 1.0}, NodeType::Move, &checker, out),
            EdgeOutcome::Collision);
  // Moving fast toward the wall: the edge may end before it but cannot stop in time.
  EXPECT_NE(gen.generate({0.3, 1.0, 0.0, 1.0, 0.0}, {0.6, 1.0}, NodeType::Move, &checker, out),
            EdgeOutcome::Reached);
}

TEST(Collision, SweptCheckIsNeverOptimisticAgainstAnExactFineCheck) {
  // Random clutter and random edges: whenever the planner's swept check says free, the exact check at 1 cm
  // agrees.
  std::mt19937 rng(11);
  const RobotLimits l;
  const PlannerParams p;
  std::vector<std::string> rows(80, std::string(80, '.'));
  for (int k = 0; k < 60; ++k) {
    const int r = 5 + rng() % 70, c = 5 + rng() % 70;
    for (int a = 0; a < 3; ++a) rows[r][c + a] = '#';
  }
  const OccupancyGrid grid = gridFromAscii(rows, 0.05);  // 4 m x 4 m
  const DistanceField field(grid);
  const CollisionChecker checker(&field, l, p.controlCycle);
  const EdgeGenerator gen(l, p);
  std::uniform_real_distribution<double> u(0.4, 3.6);
  int freeEdges = 0;
  std::vector<State> out;
  for (int k = 0; k < 3000; ++k) {
    const State from{u(rng), u(rng), u(rng) * 2.0, (rng() % 2) * 0.5, 0.0};
    if (!field.discFree(from.x, from.y, l.radius)) continue;
    const NodeType end = rng() % 2 ? NodeType::Stop : NodeType::Move;
    gen.generate(from, {u(rng), u(rng)}, end, nullptr, out);
    if (out.empty()) continue;
    if (checker.sweptFree(from, out.data(), out.size())) {
      ++freeEdges;
      ASSERT_FALSE(dtrrt::test::sweptCollidesExact(grid, from, out, l.radius, 0.005)) << "edge " << k;
      if (checker.canStopSafely(out.back())) {
        ASSERT_TRUE(dtrrt::test::canStopExact(grid, out.back(), l, p.controlCycle)) << "edge " << k;
      }
    }
  }
  EXPECT_GT(freeEdges, 100);
}
