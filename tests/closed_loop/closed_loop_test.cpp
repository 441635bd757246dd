// The whole loop of the node set minus the transport (loop_rig.hpp): the public scenarios are reached without
// a collision, close to the lower bound, and the robot ends at rest in the goal region.
#include <gtest/gtest.h>

#include "loop_rig.hpp"

namespace {

using dtrrt::testing::LoopRig;

std::string scenario(const std::string& name) {
  return std::string(DTRRT_SCENARIOS_DIR) + "/" + name;
}

struct Outcome {
  bool reached = false;
  double travel = 0.0;  // from the first motion to the first entry into the goal region
};

Outcome reachAndRest(LoopRig& rig, double maxTime) {
  const auto& goal = rig.scenario().goal;
  Outcome out;
  const bool done = rig.runUntil(
      [&] {
        if (out.travel == 0.0 && goal.contains(rig.state.x, rig.state.y))
          out.travel = rig.now - rig.motionStart;
        return rig.atRestIn(goal);
      },
      maxTime);
  out.reached = done;
  return out;
}

void expectGoodRun(const std::string& name, double maxTime) {
  LoopRig rig(scenario(name), {});
  rig.exec().setGoal(rig.scenario().goal, 1, rig.now);
  const Outcome r = reachAndRest(rig, maxTime);
  EXPECT_TRUE(r.reached) << rig.lastStatus;
  EXPECT_EQ(rig.collisions, 0);
  EXPECT_EQ(rig.unfinishedIdlePlans, 0) << "a plan nobody extended did not end at rest";
  EXPECT_LT(rig.maxTrackingError, 0.2) << "the robot strayed from the trajectory it was given";
  EXPECT_LE(r.travel, 1.5 * rig.lowerBound)
      << "travel " << r.travel << " s, bound " << rig.lowerBound << " s";
  EXPECT_EQ(rig.exec().status().code, dtrrt::planner::ExecutiveStatus::Code::GoalReached);
}

TEST(ClosedLoop, OpenRoomReachesTheGoalNearTheLowerBound) {
  expectGoodRun("open.scenario.yaml", 120.0);
}

TEST(ClosedLoop, ObstaclesReachesTheGoal) {
  expectGoodRun("obstacles.scenario.yaml", 150.0);
}

TEST(ClosedLoop, NarrowDoorwayReachesTheGoal) {
  expectGoodRun("narrow.scenario.yaml", 150.0);
}

}  // namespace
