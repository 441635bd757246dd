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
  // A pose estimate 3 m to the side of where the plan has the robot, during the next branching.
  bool relocalised = false;
  rig.runUntil(
      [&] {
        rig.pose = dtrrt::planner::PoseEstimate{{rig.state.x, rig.state.y + 3.0, rig.state.theta}, rig.now};
        relocalised = rig.lastStatus.find("localization puts the robot") != std::string::npos;
        return relocalised;
      },
      3.0);
  rig.pose.reset();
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

}  // namespace
