// Goals that arrive while the robot drives: a goal at the robot's own position, refused goals, and a start
// too close to an obstacle. The robot must never be left moving on a plan nobody extends, must end at rest
// in the goal region, and a refused goal must not cancel the one in force.
#include <gtest/gtest.h>

#include "loop_rig.hpp"

namespace {

using dtrrt::core::Goal;
using dtrrt::testing::LoopRig;
using Code = dtrrt::planner::ExecutiveStatus::Code;

std::string scenario(const std::string& name) {
  return std::string(DTRRT_SCENARIOS_DIR) + "/" + name;
}

TEST(GoalHandling, AGoalAtTheRobotWhileItMovesAtSpeedEndsAtRestInThatGoal) {
  LoopRig rig(scenario("open.scenario.yaml"), {});
  rig.exec().setGoal(rig.scenario().goal, 1, rig.now);
  ASSERT_TRUE(rig.runUntil([&] { return rig.state.v > 0.9; }, 30.0)) << rig.lastStatus;
  const Goal here{rig.state.x, rig.state.y, 0.5};
  rig.exec().setGoal(here, 2, rig.now);
  EXPECT_TRUE(rig.runUntil([&] { return rig.atRestIn(here); }, 40.0))
      << "the robot is at (" << rig.state.x << ", " << rig.state.y << ") v=" << rig.state.v << ": "
      << rig.lastStatus;
  EXPECT_EQ(rig.collisions, 0);
  EXPECT_EQ(rig.unfinishedIdlePlans, 0) << "a plan nobody extended did not end at rest";
  // Then it stays there: nothing drives it on toward the old goal.
  rig.runUntil([] { return false; }, 3.0);
  EXPECT_TRUE(rig.atRestIn(here));
  EXPECT_EQ(rig.exec().status().code, Code::GoalReached) << rig.lastStatus;
  EXPECT_EQ(rig.exec().status().planId, 2u);
}

TEST(GoalHandling, RefusedGoalsLeaveTheGoalInForce) {
  LoopRig rig(scenario("open.scenario.yaml"), {});
  const Goal goal = rig.scenario().goal;
  rig.exec().setGoal(goal, 1, rig.now);
  ASSERT_TRUE(rig.runUntil([&] { return rig.state.v > 0.5; }, 30.0)) << rig.lastStatus;
  rig.exec().refuseGoal("goal orientation quaternion has norm 0.000, not 1", 2);
  EXPECT_EQ(rig.exec().status().refusedRequest, 2u);
  rig.runUntil([] { return false; }, 0.5);
  rig.exec().setGoal(Goal{500.0, -40.0, 0.5}, 3, rig.now);  // outside the map
  rig.runUntil([] { return false; }, 0.5);
  EXPECT_EQ(rig.exec().status().refusedRequest, 3u);
  EXPECT_NE(rig.exec().status().refusedReason.find("outside"), std::string::npos)
      << rig.exec().status().refusedReason;
  EXPECT_EQ(rig.exec().status().planId, 1u) << "the goal in force changed";
  EXPECT_GT(rig.state.v, 0.3) << "the robot stopped for a refused goal";
  EXPECT_TRUE(rig.runUntil([&] { return rig.atRestIn(goal); }, 60.0)) << rig.lastStatus;
  EXPECT_EQ(rig.collisions, 0);
}

TEST(GoalHandling, ARefusedFirstGoalIsReportedAsInvalid) {
  LoopRig rig(scenario("open.scenario.yaml"), {});
  rig.exec().setGoal(Goal{500.0, -40.0, 0.5}, 1, rig.now);
  rig.runUntil([] { return false; }, 0.5);
  EXPECT_EQ(rig.exec().status().code, Code::InvalidGoal);
  EXPECT_EQ(rig.exec().status().refusedRequest, 1u);
  EXPECT_EQ(rig.state.v, 0.0);
}

// A robot that came to rest with its disc a few centimetres into an obstacle the map now holds (it braked
// for an obstacle the laser just added) is moved clear, then planned for: the start is never left "in
// collision".
TEST(GoalHandling, AStartTooCloseToAnObstacleIsMovedClearFirst) {
  // A box the planner's map does not have, 0.2 m in front of the robot's disc at the start (open: start
  // (2, 5) facing +x): the world holds it, and so does the planner's map after the patch below.
  LoopRig rig(scenario("open.scenario.yaml"), {});
  const auto& start = rig.scenario().start;
  const double res = 0.025;
  const int x0 = static_cast<int>((start.x + 0.2) / res), y0 = static_cast<int>((start.y - 0.4) / res);
  const int w = 8, h = 32;
  ASSERT_TRUE(rig.exec().applyPatch(x0, y0, w, h, std::vector<std::int8_t>(w * h, 100)).ok());
  // The robot's disc (0.25 m) reaches 0.05 m into the box.
  rig.exec().setGoal(rig.scenario().goal, 1, rig.now);
  rig.runUntil([] { return false; }, 1.0);
  EXPECT_NE(rig.exec().status().code, Code::InvalidStart) << rig.lastStatus;
  EXPECT_TRUE(rig.runUntil([&] { return rig.atRestIn(rig.scenario().goal); }, 90.0)) << rig.lastStatus;
}

}  // namespace
