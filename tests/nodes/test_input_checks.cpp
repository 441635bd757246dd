// Input checks that keep bad samples away from the planner and the wheels: orientations that are not unit
// quaternions, goals in another frame, odometry or pose steps the robot cannot make, and a second writer
// of trajectories.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dtrrt/runtime/motion_gate.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "planner_adapter.hpp"
#include "writer_binding.hpp"

namespace {

using namespace dtrrt;
using runtime::MotionGate;

msgs::geometry_msgs::PoseStamped goalMsg(double qx, double qy, double qz, double qw) {
  msgs::geometry_msgs::PoseStamped g;
  g.header.frame_id = "map";
  g.pose.position.x = 3.0;
  g.pose.position.y = 4.0;
  g.pose.orientation = {qx, qy, qz, qw};
  return g;
}

TEST(GoalChecks, AZeroQuaternionIsRefusedWithItsNorm) {
  auto g = planner::goalFromMsg(goalMsg(0, 0, 0, 0), 0.5, "map");
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().find("norm 0.000"), std::string::npos) << g.error();
}

TEST(GoalChecks, AFarFromUnitQuaternionIsRefused) {
  EXPECT_FALSE(planner::goalFromMsg(goalMsg(0, 0, 0, 2.0), 0.5, "map").ok());
  EXPECT_FALSE(
      planner::goalFromMsg(goalMsg(0, 0, 0, std::numeric_limits<double>::quiet_NaN()), 0.5, "map").ok());
}

TEST(GoalChecks, ANearlyUnitQuaternionIsTakenAsNormalised) {
  const double s = std::sin(0.25), c = std::cos(0.25);
  auto g = planner::goalFromMsg(goalMsg(0, 0, 1.05 * s, 1.05 * c), 0.5, "map");
  ASSERT_TRUE(g.ok()) << g.error();
  EXPECT_DOUBLE_EQ(g->x, 3.0);
  const auto yaw = runtime::unitYaw({0, 0, 1.05 * s, 1.05 * c});
  ASSERT_TRUE(yaw.ok()) << yaw.error();
  EXPECT_NEAR(*yaw, 0.5, 1e-9);
}

TEST(GoalChecks, AGoalInAnotherFrameIsRefused) {
  auto m = goalMsg(0, 0, 0, 1);
  m.header.frame_id = "odom";
  auto g = planner::goalFromMsg(m, 0.5, "map");
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().find("odom"), std::string::npos) << g.error();
  m.header.frame_id = "";
  EXPECT_TRUE(planner::goalFromMsg(m, 0.5, "map").ok()) << "an empty frame means the planner's frame";
}

TEST(GoalChecks, OdometryWithAZeroQuaternionIsRefused) {
  msgs::nav_msgs::Odometry o;
  o.pose.pose.orientation = {0, 0, 0, 0};
  auto f = planner::feedbackFromMsg(o);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().find("norm"), std::string::npos) << f.error();
}

TEST(MotionGate, StepsWithinTheLimitsPass) {
  MotionGate gate;
  for (int k = 0; k < 100; ++k) EXPECT_TRUE(gate.check(0.02 * k, 0.0, 0.0, 0.02 * k).accepted());
}

TEST(MotionGate, AHundredMetreJumpIsRefusedWithTheReason) {
  MotionGate gate;
  ASSERT_TRUE(gate.check(1.0, 1.0, 0.0, 10.0).accepted());
  const auto r = gate.check(101.0, 1.0, 0.0, 10.02);
  EXPECT_FALSE(r.accepted());
  EXPECT_NE(r.reason.find("jump of 100.00 m"), std::string::npos) << r.reason;
  // The next sample from where the robot really is passes again.
  EXPECT_TRUE(gate.check(1.02, 1.0, 0.0, 10.04).accepted());
}

TEST(MotionGate, AnImpossibleTurnIsRefused) {
  MotionGate gate;
  ASSERT_TRUE(gate.check(1.0, 1.0, 0.0, 10.0).accepted());
  EXPECT_FALSE(gate.check(1.0, 1.0, 3.0, 10.02).accepted());
}

TEST(MotionGate, AConsistentNewPlaceIsTakenAsRelocalisationAndSaidSo) {
  MotionGate::Limits limits;
  limits.adopt_after = 5;
  MotionGate gate(limits);
  ASSERT_TRUE(gate.check(0.0, 0.0, 0.0, 0.0).accepted());
  for (int k = 1; k < 5; ++k) EXPECT_FALSE(gate.check(50.0, 0.0, 0.0, 0.02 * k).accepted()) << k;
  const auto r = gate.check(50.0, 0.0, 0.0, 0.1);
  EXPECT_EQ(r.verdict, MotionGate::Verdict::kRelocalised);
  EXPECT_NE(r.reason.find("relocalised"), std::string::npos);
  EXPECT_TRUE(gate.check(50.01, 0.0, 0.0, 0.12).accepted());
}

TEST(WriterBinding, TheRobotFollowsTheFirstWriterAndCountsTheOthers) {
  controller::WriterBinding<int> binding(1.0);
  EXPECT_TRUE(binding.admit(1, 0.0));
  EXPECT_FALSE(binding.admit(2, 0.02));
  EXPECT_TRUE(binding.admit(1, 0.1));
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(binding.admit(2, 0.1 + 0.02 * k));
  EXPECT_EQ(binding.ignored(), 11u);
  EXPECT_EQ(binding.writersHeard(0.5), 2u);
}

TEST(WriterBinding, AnotherWriterTakesOverOnlyAfterTheFollowedOneFellSilent) {
  controller::WriterBinding<int> binding(1.0);
  EXPECT_TRUE(binding.admit(1, 0.0));
  EXPECT_FALSE(binding.admit(2, 0.9));
  EXPECT_TRUE(binding.admit(2, 1.2)) << "writer 1 has been silent for longer than the stale period";
  EXPECT_TRUE(binding.switchedOver());
  EXPECT_FALSE(binding.admit(1, 1.3)) << "the old writer does not take the robot back";
  EXPECT_EQ(binding.writersHeard(10.0), 0u);
}

}  // namespace
