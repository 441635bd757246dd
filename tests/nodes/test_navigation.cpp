// The navigator's decisions for one goal, as Nav2's bt_navigator makes them: targets in order, through the
// intermediate poses without stopping, success at rest at the last, and each way a goal aborts, with why.
#include <gtest/gtest.h>

#include "navigation.hpp"

namespace dtrrt::navigator {
namespace {

constexpr std::uint8_t kPathFound = 2, kNoPath = 5;

PlannerView about(const Step& sent, std::uint8_t status, double best = 3.0) {
  PlannerView p;
  p.heard = true;
  p.goal_stamp = sent.target_stamp;
  p.status = status;
  p.best_cost_s = best;
  return p;
}

RobotView robotAt(double x, double y, double v, double omega = 0.0) {
  return {true, {x, y, 0.0}, v, omega};
}

TEST(Navigation, AGoalSucceedsOnlyAtRestInsideTheGoalRegion) {
  Navigation n({});
  const Step first = n.start({{5.0, 0.0, 0.0}}, 10.0);
  ASSERT_TRUE(first.send.has_value());
  EXPECT_DOUBLE_EQ(first.send->x, 5.0);
  Step s = n.step(11.0, about(first, kPathFound), robotAt(1.0, 0.0, 0.8));
  EXPECT_FALSE(s.end.has_value());
  EXPECT_NEAR(s.distance_remaining, 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.time_remaining_s, 3.0) << "the planner's travel time of its best trajectory";
  EXPECT_FALSE(n.step(15.0, about(first, kPathFound), robotAt(4.7, 0.0, 0.4)).end) << "still moving";
  EXPECT_FALSE(n.step(16.0, about(first, kPathFound), robotAt(4.8, 0.0, 0.01)).end) << "not yet for 0.5 s";
  EXPECT_FALSE(n.step(16.3, about(first, kPathFound), robotAt(4.8, 0.0, 0.0, 0.4)).end)
      << "turning on the spot";
  EXPECT_FALSE(n.step(16.5, about(first, kPathFound), robotAt(4.8, 0.0, 0.0)).end);
  s = n.step(17.1, about(first, kPathFound), robotAt(4.8, 0.0, 0.0));
  ASSERT_TRUE(s.end.has_value());
  EXPECT_EQ(s.end->first, GoalState::kSucceeded);
  EXPECT_FALSE(n.active());
}

TEST(Navigation, WaypointsAreDrivenThroughInOrderStoppingOnlyAtTheLast) {
  Navigation n({});
  const Step first = n.start({{2.0, 0.0, 0.0}, {4.0, 0.0, 0.0}, {4.0, 3.0, 0.0}}, 0.0);
  EXPECT_EQ(first.poses_remaining, 2);
  Step s = n.step(1.0, about(first, kPathFound), robotAt(1.0, 0.0, 1.0));
  EXPECT_NEAR(s.distance_remaining, 1.0 + 2.0 + 3.0, 1e-9);
  s = n.step(2.0, about(first, kPathFound), robotAt(1.7, 0.0, 1.0));
  ASSERT_TRUE(s.send.has_value()) << "within the radius of the first pose, moving: the next target";
  EXPECT_DOUBLE_EQ(s.send->x, 4.0);
  EXPECT_EQ(s.poses_remaining, 1);
  EXPECT_FALSE(s.end.has_value());
  const Step second = s;
  s = n.step(4.0, about(second, kPathFound), robotAt(3.8, 0.1, 1.0));
  ASSERT_TRUE(s.send.has_value());
  EXPECT_DOUBLE_EQ(s.send->y, 3.0);
  const Step third = s;
  EXPECT_FALSE(n.step(6.0, about(third, kPathFound), robotAt(4.0, 2.8, 0.5)).end);
  EXPECT_FALSE(n.step(7.0, about(third, kPathFound), robotAt(4.0, 2.9, 0.0)).end);
  s = n.step(7.6, about(third, kPathFound), robotAt(4.0, 2.9, 0.0));
  ASSERT_TRUE(s.end.has_value());
  EXPECT_EQ(s.end->first, GoalState::kSucceeded);
}

TEST(Navigation, ATargetThePlannerRefusesAbortsWithItsReasonAndIndex) {
  Navigation n({});
  n.start({{2.0, 0.0, 0.0}}, 0.0);
  const Step t = n.start({{1.0, 0.0, 0.0}, {9.0, 9.0, 0.0}}, 1.0);
  Step s = n.step(2.0, about(t, kPathFound), robotAt(0.8, 0.0, 0.9));
  ASSERT_TRUE(s.send.has_value());
  PlannerView refused = about(t, kPathFound);
  refused.refused_goal_stamp = s.target_stamp;
  refused.refused_goal_reason = "goal lies inside an obstacle";
  s = n.step(2.5, refused, robotAt(1.0, 0.0, 0.9));
  ASSERT_TRUE(s.end.has_value());
  EXPECT_EQ(s.end->first, GoalState::kAborted);
  EXPECT_EQ(s.end->second.error_msg, "pose 1 of 2: the planner refused it: goal lies inside an obstacle");
}

TEST(Navigation, NoPathForTooLongAborts) {
  NavigationParams p;
  p.no_path_timeout_s = 5.0;
  Navigation n(p);
  const Step t = n.start({{9.0, 9.0, 0.0}}, 0.0);
  PlannerView none = about(t, kNoPath, -1.0);
  none.reason = "walled off";
  EXPECT_FALSE(n.step(1.0, none, robotAt(0, 0, 0)).end);
  EXPECT_FALSE(n.step(5.5, none, robotAt(0, 0, 0)).end);
  const Step s = n.step(6.5, none, robotAt(0, 0, 0));
  ASSERT_TRUE(s.end.has_value());
  EXPECT_EQ(s.end->first, GoalState::kAborted);
  EXPECT_EQ(s.end->second.error_msg, "no path for 5 s: walled off");
}

TEST(Navigation, AStatusAboutAnEarlierTargetDoesNotCount) {
  NavigationParams p;
  p.no_path_timeout_s = 1.0;
  Navigation n(p);
  const Step old = n.start({{9.0, 9.0, 0.0}}, 0.0);
  const Step now = n.start({{3.0, 0.0, 0.0}}, 5.0);
  PlannerView stale = about(old, kNoPath);
  EXPECT_FALSE(n.step(6.0, stale, robotAt(0, 0, 0)).end);
  EXPECT_FALSE(n.step(9.0, stale, robotAt(0, 0, 0)).end);
  EXPECT_FALSE(now.end.has_value());
}

TEST(Navigation, TheTimeoutAbortsWithTimeoutsCode) {
  NavigationParams p;
  p.timeout_s = 30.0;
  Navigation n(p);
  const Step t = n.start({{9.0, 0.0, 0.0}}, 0.0);
  const Step s = n.step(31.0, about(t, kPathFound), robotAt(2.0, 0.0, 1.0));
  ASSERT_TRUE(s.end.has_value());
  EXPECT_EQ(s.end->second.error_code, kErrorTimeout);
}

TEST(Navigation, ACancelSendsTheRobotToRestWhereBrakingBringsItThenEndsCanceled) {
  Navigation n({});  // brake_decel 0.5: from 1 m/s, 1 m ahead
  const Step t = n.start({{9.0, 0.0, 0.0}}, 0.0);
  const Step c = n.cancel(2.0, robotAt(2.0, 0.5, 1.0));
  ASSERT_TRUE(c.send.has_value());
  EXPECT_DOUBLE_EQ(c.send->x, 3.0) << "not behind the robot, which would turn it back";
  EXPECT_DOUBLE_EQ(c.send->y, 0.5);
  EXPECT_FALSE(n.step(2.5, about(c, kPathFound), robotAt(2.4, 0.5, 0.5)).end) << "still moving";
  EXPECT_FALSE(n.step(3.5, about(c, kPathFound), robotAt(2.6, 0.5, 0.0)).end);
  const Step s = n.step(4.1, about(c, kPathFound), robotAt(2.6, 0.5, 0.0));
  ASSERT_TRUE(s.end.has_value());
  EXPECT_EQ(s.end->first, GoalState::kCanceled);
  (void)t;
}

TEST(Navigation, AnUnusableGoalEndsAtOnceWithWhy) {
  Navigation n({});
  const Step s = n.start({{1.0, 1.0, 0.0}}, 0.0, "the goal's orientation is a zero quaternion");
  ASSERT_TRUE(s.end.has_value());
  EXPECT_FALSE(s.send.has_value());
  EXPECT_EQ(s.end->second.error_msg, "the goal's orientation is a zero quaternion");
  EXPECT_TRUE(n.start({}, 0.0).end.has_value());
}

}  // namespace
}  // namespace dtrrt::navigator
