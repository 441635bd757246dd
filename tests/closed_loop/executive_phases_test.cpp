// The planner node's state machine (executive.*) through its phases, with no DDS: a new goal mid-run, a map
// patch on the committed part, a localization jump, and the map replaced under the robot. In every case the
// robot never collides, never drives on a plan nobody extends, and ends at rest in the goal in force.
#include <gtest/gtest.h>

#include "loop_rig.hpp"

namespace {

using dtrrt::core::Goal;
using dtrrt::testing::LoopRig;
namespace sim = dtrrt::sim;

std::string openScenario() {
  return std::string(DTRRT_SCENARIOS_DIR) + "/open.scenario.yaml";
}

sim::Shape box(double cx, double cy, double halfX, double halfY) {
  sim::Shape s;
  s.kind = sim::Shape::Kind::Box;
  s.halfX = halfX;
  s.halfY = halfY;
  s.path = {{cx, cy}};
  s.name = "box";
  return s;
}

/// Occupied cells over [x0, x1] x [y0, y1], as mapping would send them in an OccupancyGridUpdate.
dtrrt::Expected<void> patchBox(LoopRig& rig, double x0, double y0, double x1, double y1) {
  const auto& g = rig.grid();
  const int i0 = static_cast<int>((x0 - g.origin.x) / g.resolution);
  const int j0 = static_cast<int>((y0 - g.origin.y) / g.resolution);
  const int w = static_cast<int>((x1 - x0) / g.resolution) + 1,
            h = static_cast<int>((y1 - y0) / g.resolution) + 1;
  return rig.exec().applyPatch(i0, j0, w, h, std::vector<std::int8_t>(static_cast<std::size_t>(w) * h, 100));
}

void expectCleanArrival(LoopRig& rig, const Goal& goal, double maxTime) {
  EXPECT_TRUE(rig.runUntil([&] { return rig.atRestIn(goal); }, maxTime))
      << "the robot is at (" << rig.state.x << ", " << rig.state.y << "): " << rig.lastStatus;
  EXPECT_EQ(rig.collisions, 0);
  EXPECT_EQ(rig.unfinishedIdlePlans, 0) << "a plan nobody extended did not end at rest";
}

TEST(ExecutivePhases, ANewGoalMidRunIsTakenAndReached) {
  LoopRig rig(openScenario(), {});
  rig.exec().setGoal(rig.scenario().goal, 1, rig.now);
  ASSERT_TRUE(rig.runUntil([&] { return rig.state.v > 0.9; }, 30.0)) << rig.lastStatus;
  const Goal other{8.0, 8.0, 0.5};
  rig.exec().setGoal(other, 2, rig.now);
  expectCleanArrival(rig, other, 60.0);
  EXPECT_EQ(rig.exec().status().planId, 2u);
}

TEST(ExecutivePhases, AnObstacleOnTheCommittedPartMakesTheRobotBrakeAndGoAround) {
  // Open: start (2, 5) facing +x, goal (14, 5). A box appears across the straight line once the robot
  // drives at speed, 1.4 m ahead: inside the committed part, so the executive must brake, not just replan.
  const double bx = 6.0;
  LoopRig rig(openScenario(), {box(bx, 5.0, 0.2, 0.4)});
  const Goal goal = rig.scenario().goal;
  rig.exec().setGoal(goal, 1, rig.now);
  ASSERT_TRUE(rig.runUntil([&] { return rig.state.x > bx - 1.8 && rig.state.v > 0.8; }, 30.0))
      << rig.lastStatus;
  ASSERT_TRUE(patchBox(rig, bx - 0.2, 4.6, bx + 0.2, 5.4).ok());
  rig.revealUnknown();
  bool braked = false;
  rig.runUntil(
      [&] {
        braked = braked || rig.lastStatus.find("obstacle appeared") != std::string::npos;
        return false;
      },
      2.0);
  EXPECT_TRUE(braked) << "the executive did not brake for the obstacle on its commitment: " << rig.lastStatus;
  expectCleanArrival(rig, goal, 90.0);
}

TEST(ExecutivePhases, ALocalizationJumpIsARelocalisationNotATreeTranslation) {
  LoopRig rig(openScenario(), {});
  const Goal goal = rig.scenario().goal;
  rig.exec().setGoal(goal, 1, rig.now);
  ASSERT_TRUE(rig.runUntil([&] { return rig.state.v > 0.9; }, 30.0)) << rig.lastStatus;
  // The localization moves the robot 3 m to the side: a relocalisation, not a correction of the trees.
  rig.loop().correct({0.0, 3.0, 0.0});
  bool relocalised = false;
  rig.runUntil(
      [&] {
        relocalised = rig.lastStatus.find("a relocalisation") != std::string::npos;
        return relocalised;
      },
      3.0);
  EXPECT_TRUE(relocalised) << rig.lastStatus;
  expectCleanArrival(rig, goal, 60.0);
}

TEST(ExecutivePhases, AMapReplacedUnderTheRobotIsCheckedAndPlannedAround) {
  // The new map has a wall across the room with a gap near the top (x = 9, y < 7.5): the committed part
  // and the trees are checked against it; the robot must stop or go round, never through the wall.
  LoopRig rig(openScenario(), {box(9.0, 3.0, 0.1, 4.5)});
  const Goal goal = rig.scenario().goal;
  rig.exec().setGoal(goal, 1, rig.now);
  ASSERT_TRUE(rig.runUntil([&] { return rig.state.v > 0.9; }, 30.0)) << rig.lastStatus;
  dtrrt::core::OccupancyGrid walled = rig.grid();
  for (int j = 0; j < walled.height; ++j) {
    for (int i = 0; i < walled.width; ++i) {
      const auto c = walled.cellCenter(i, j);
      if (std::abs(c.x - 9.0) <= 0.1 && c.y <= 7.5) walled.at(i, j) = 100;
    }
  }
  ASSERT_TRUE(rig.exec().setMap(walled).ok());
  rig.revealUnknown();
  expectCleanArrival(rig, goal, 90.0);
}

TEST(ExecutivePhases, ARobotStoppedWhereNothingGrowsPlansAgainFromRest) {
  // Walls close in around the end of the commitment (the root) once the robot drives at speed, leaving room
  // to brake there and nothing more, and no cycle grows the trees meanwhile (a map update's repair cycle does
  // not grow): nothing lies beyond the root, and the robot brakes to rest. Then mapping puts an obstacle
  // into the disc of the robot at rest (what the laser saw of a post it stopped by): no edge can leave that
  // root. The executive must plan again from where the robot is, moving it clear first. It used to stay in
  // its executing phase, growing from the old root for good with one node and never sending a trajectory
  // again (issue 19).
  LoopRig rig(openScenario(), {});
  const Goal goal = rig.scenario().goal;
  rig.exec().setGoal(goal, 1, rig.now);
  ASSERT_TRUE(rig.runUntil([&] { return rig.state.v > 0.9 && rig.state.x > 4.0; }, 30.0)) << rig.lastStatus;
  const double rootTime = rig.exec().committedUntil();
  const auto& plan = rig.lastTrajectory().points;
  const auto root = *std::min_element(plan.begin(), plan.end(), [rootTime](const auto& a, const auto& b) {
    return std::abs(a.t - rootTime) < std::abs(b.t - rootTime);
  });
  ASSERT_GT(root.v, 0.5) << "the root should be a moving state";
  // Room to brake from the root at the planning limits (v^2 / 2a) plus the radius and 6 cm ahead, and
  // 0.2 m either side.
  const double accel = dtrrt::planner::planningLimits(rig.limits(), {}).maxAccel;
  const double front = root.x + root.v * root.v / (2.0 * accel) + rig.limits().radius + 0.06;
  const double side = rig.limits().radius + 0.2;
  ASSERT_TRUE(patchBox(rig, front, root.y - 1.5, front + 0.3, root.y + 1.5).ok());
  ASSERT_TRUE(patchBox(rig, root.x, root.y + side, front, root.y + side + 0.3).ok());
  ASSERT_TRUE(patchBox(rig, root.x, root.y - side - 0.3, front, root.y - side).ok());
  rig.iterationsPerCycle = 0;
  ASSERT_TRUE(rig.runUntil([&] { return rig.cycleStatus.find("beyond the root") != std::string::npos; }, 5.0))
      << "something lies beyond the root: " << rig.cycleStatus;
  // It plans again from where the robot came to rest (moving it clear first, where the walls are close).
  ASSERT_TRUE(rig.runUntil(
      [&] { return rig.exec().phase() == dtrrt::planner::Phase::Planning && std::abs(rig.state.v) < 1e-3; },
      20.0))
      << "the executive did not plan again from rest: phase " << dtrrt::planner::toString(rig.exec().phase())
      << ", v " << rig.state.v << ": " << rig.lastStatus;
  // 5 cm into the robot's disc, on its left, where the side wall is.
  ASSERT_TRUE(patchBox(rig, rig.state.x - 0.05, rig.state.y + rig.limits().radius - 0.05, rig.state.x + 0.05,
                       root.y + side)
                  .ok());
  rig.iterationsPerCycle = 300;
  expectCleanArrival(rig, goal, 120.0);
}

TEST(ExecutivePhases, ABoxedInRobotLooksAroundSaysWhyAndSetsOffOnceFreed) {
  // Walls all round the robot at rest, 5 cm from its disc: it can turn on the spot and nothing else. (The
  // paper's robot turns at 30 deg/s: the look around takes 15 s.)
  LoopRig rig(openScenario(), {});
  const Goal goal = rig.scenario().goal;
  const double x = rig.state.x, y = rig.state.y, r = rig.limits().radius + 0.05 + 0.04;
  ASSERT_TRUE(patchBox(rig, x - r - 0.2, y + r, x + r + 0.2, y + r + 0.2).ok());
  ASSERT_TRUE(patchBox(rig, x - r - 0.2, y - r - 0.2, x + r + 0.2, y - r).ok());
  ASSERT_TRUE(patchBox(rig, x + r, y - r, x + r + 0.2, y + r).ok());
  ASSERT_TRUE(patchBox(rig, x - r - 0.2, y - r, x - r, y + r).ok());
  rig.exec().setGoal(goal, 1, rig.now);
  double turned = 0.0, lastTheta = rig.state.theta;
  const bool boxed = rig.runUntil(
      [&] {
        turned += std::abs(dtrrt::core::wrapAngle(rig.state.theta - lastTheta));
        lastTheta = rig.state.theta;
        return rig.exec().status().reason.find("boxed in") != std::string::npos;
      },
      40.0);
  ASSERT_TRUE(boxed) << rig.lastStatus;
  const std::string why = rig.exec().status().reason;
  EXPECT_EQ(rig.exec().status().code, dtrrt::planner::ExecutiveStatus::Code::NoPath);
  std::cout << "status: " << why << "\n";
  EXPECT_NE(why.find("clearance is 0.0"), std::string::npos) << why;  // about 5 cm
  EXPECT_NE(why.find("nearest obstacle at"), std::string::npos) << why;
  EXPECT_NE(why.find("0 reached"), std::string::npos) << why;
  EXPECT_GT(turned, 6.0) << "the robot did not turn on the spot to look around";
  EXPECT_LT(std::hypot(rig.state.x - x, rig.state.y - y), 0.02) << "the robot moved inside its box";
  // The walls go (the map update frees the cells): the robot sets off and arrives.
  const auto& g = rig.grid();
  const int i0 = static_cast<int>((x - r - 0.2 - g.origin.x) / g.resolution) - 1;
  const int j0 = static_cast<int>((y - r - 0.2 - g.origin.y) / g.resolution) - 1;
  const int n = static_cast<int>((2.0 * r + 0.4) / g.resolution) + 3;
  ASSERT_TRUE(
      rig.exec().applyPatch(i0, j0, n, n, std::vector<std::int8_t>(static_cast<std::size_t>(n) * n, 0)).ok());
  expectCleanArrival(rig, goal, 60.0);
}

}  // namespace
