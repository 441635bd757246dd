// What keeps the robot safe when the offboard side cannot: a planner clock that disagrees with the robot's,
// and something in the robot's way that only its own laser sees.
#include <gtest/gtest.h>

#include <cmath>

#include "clock_skew.hpp"
#include "collision_monitor.hpp"
#include "onboard_controller.hpp"

namespace {

using namespace dtrrt;

controller::TimedTrajectory straight(double start, double duration) {
  controller::TimedTrajectory t;
  t.start = start;
  for (double s = 0.0; s <= duration + 1e-9; s += 0.1)
    t.trajectory.points.push_back({s, s, 0.0, 0.0, 1.0, 0.0});
  return t;
}

TEST(ClockSkew, TheLeastOffsetOverTheWindowIsTheEstimate) {
  controller::ClockSkewMonitor m(0.1, 1.0);
  EXPECT_FALSE(m.offset().has_value());
  m.observe(10.00, 9.99);  // 10 ms latency
  m.observe(10.10, 9.80);  // a retransmit 300 ms late
  EXPECT_NEAR(*m.offset(), 0.01, 1e-9);
  EXPECT_FALSE(m.skewed());
  EXPECT_TRUE(m.reason().empty());
}

TEST(ClockSkew, ALateSampleAloneAfterAGapIsForgottenByTheNextPromptOne) {
  controller::ClockSkewMonitor m(0.1, 1.0);
  m.observe(10.0, 9.99);
  m.observe(14.0, 11.0);  // the last sample before a 3 s cut, delivered when the link came back
  EXPECT_TRUE(m.skewed());
  m.observe(14.1, 14.09);
  EXPECT_FALSE(m.skewed());
}

TEST(ClockSkew, ARobotClockAheadOrBehindIsReportedWithItsSign) {
  controller::ClockSkewMonitor ahead(0.1, 1.0);
  for (double t = 0.0; t < 2.0; t += 0.1) ahead.observe(100.0 + t + 2.0, 100.0 + t);
  EXPECT_TRUE(ahead.skewed());
  EXPECT_NEAR(*ahead.offset(), 2.0, 1e-9);
  EXPECT_NE(ahead.reason().find("2.000 s behind the robot's clock"), std::string::npos) << ahead.reason();
  controller::ClockSkewMonitor behind(0.1, 1.0);
  for (double t = 0.0; t < 2.0; t += 0.1) behind.observe(100.0 + t - 0.3, 100.0 + t);
  EXPECT_TRUE(behind.skewed());
  EXPECT_NE(behind.reason().find("ahead of the robot's clock"), std::string::npos) << behind.reason();
}

TEST(ClockSkew, TheControllerRefusesMistimedTrajectoriesAndStopsFollowingTheOneInForce) {
  controller::OnboardController c({core::RobotLimits{}, {}, 1.0, 1.0, 0.1});
  core::State robot{};
  ASSERT_TRUE(c.accept(straight(100.0, 5.0), robot, 100.01).ok());
  (void)c.update(robot, 100.02, 0.01);
  EXPECT_EQ(c.mode(), controller::ControlMode::Tracking);
  // The robot's clock steps 0.5 s ahead: every later trajectory looks 0.5 s old.
  for (int k = 1; k <= 12; ++k) {
    const double stamp = 100.0 + 0.1 * k;
    const auto r = c.accept(straight(stamp, 5.0), robot, stamp + 0.51);
    if (k >= 11) {  // once the prompt samples have left the 1 s window
      ASSERT_FALSE(r.ok());
      EXPECT_NE(r.error().find("clock skew"), std::string::npos) << r.error();
    }
  }
  EXPECT_TRUE(c.clockSkewed());
  (void)c.update(robot, 101.8, 0.01);
  EXPECT_NE(c.mode(), controller::ControlMode::Tracking);
  EXPECT_NE(c.reason().find("clock skew"), std::string::npos) << c.reason();
}

TEST(ClockSkew, AnOffsetWithinTheBoundIsFollowed) {
  controller::OnboardController c({core::RobotLimits{}, {}, 1.0, 1.0, 0.1});
  for (int k = 0; k < 30; ++k) {
    const double stamp = 100.0 + 0.1 * k;
    const auto r = c.accept(straight(stamp, 5.0), core::State{0.06, 0, 0, 1, 0}, stamp + 0.06);
    ASSERT_TRUE(r.ok()) << r.error();
  }
  EXPECT_FALSE(c.clockSkewed());
  EXPECT_NEAR(*c.clockOffset(), 0.06, 1e-9);
}

controller::CollisionMonitor monitor() {
  return controller::CollisionMonitor({core::RobotLimits{}, 0.05, 0.11});
}

TEST(CollisionMonitor, TheStopZoneIsTheBrakingMotionAndGrowsWithSpeed) {
  const core::RobotLimits lim;
  const auto slow = monitor().stopZone({0, 0, 0, 0.2, 0});
  const auto fast = monitor().stopZone({0, 0, 0, 1.0, 0});
  // Reaction at v, then v^2 / 2a.
  EXPECT_NEAR(fast.back().x, 1.0 * 0.12 + 1.0 / (2 * lim.maxAccel), 0.05);
  EXPECT_LT(slow.back().x, fast.back().x);
  EXPECT_EQ(fast.back().v, 0.0);
}

TEST(CollisionMonitor, AnObstacleInTheStopZoneIntrudesAndOneBeyondItDoesNot) {
  const core::State robot{0, 0, 0, 1.0, 0};
  const double stop = monitor().stopZone(robot).back().x;
  const double reach = core::RobotLimits{}.radius + 0.05;
  EXPECT_TRUE(monitor().check(robot, {{stop + reach - 0.02, 0.0}}).intruded);
  EXPECT_FALSE(monitor().check(robot, {{stop + reach + 0.02, 0.0}}).intruded);
  // At rest, nothing can be run into.
  EXPECT_FALSE(monitor().check({0, 0, 0, 0, 0}, {{0.2, 0.0}}).intruded);
}

TEST(CollisionMonitor, WallsBesideACorridorAreNotApproachedAndDoNotStopTheRobot) {
  std::vector<core::Point2> walls;
  for (double x = -1.0; x <= 3.0; x += 0.02) {
    walls.push_back({x, 0.27});  // 2 cm from the robot's disc: closer than the margin, but beside it
    walls.push_back({x, -0.27});
  }
  EXPECT_FALSE(monitor().check({0, 0, 0, 1.0, 0}, walls).intruded);
  // The same corridor with its end ahead does.
  walls.push_back({1.2, 0.0});
  EXPECT_TRUE(monitor().check({0, 0, 0, 1.0, 0}, walls).intruded);
  // A door jamb just inside the robot's width but off its middle half, in the margin only: not in the way.
  EXPECT_FALSE(monitor().check({0, 0, 0, 1.0, 0}, {{1.24, 0.2}}).intruded);
}

TEST(CollisionMonitor, WhileTrackingTheZoneFollowsTheTrajectoryNotTheBrakingArc) {
  // Turning left at speed, but the trajectory goes straight on past a door jamb 2 cm beside it.
  const core::State robot{0, 0, 0, 1.0, 0.5};
  std::vector<core::State> straightOn;
  for (double x = 0.02; x <= 3.0; x += 0.02) straightOn.push_back({x, 0.0, 0.0, 1.0, 0.0});
  const std::vector<core::Point2> jamb{{0.8, 0.27}, {0.8, 0.35}};
  EXPECT_TRUE(monitor().check(robot, jamb).intruded);  // the braking arc would clip it
  EXPECT_FALSE(monitor().check(robot, jamb, straightOn).intruded);
  // Something on the trajectory within the stopping distance does stop it.
  EXPECT_TRUE(monitor().check(robot, {{1.0, 0.0}}, straightOn).intruded);
  // Beyond the stopping distance along the trajectory it does not yet.
  EXPECT_FALSE(monitor().check(robot, {{2.0, 0.0}}, straightOn).intruded);
}

// A robot stopped by an obstacle while its trajectory still leads into it must stay stopped: with a stop zone
// of nil length at rest it cleared, set off, stopped again a little closer, and crept into the obstacle.
TEST(CollisionMonitor, AtRestATrajectoryIntoAnObstacleWithinTheMarginStaysStopped) {
  const double radius = core::RobotLimits{}.radius;
  std::vector<core::State> ahead;  // setting off slowly, straight on
  for (double x = 0.005; x <= 1.0; x += 0.005) ahead.push_back({x, 0.0, 0.0, 0.1, 0.0});
  const core::State atRest{0, 0, 0, 0, 0};
  EXPECT_TRUE(monitor().check(atRest, {{radius + 0.03, 0.0}}, ahead).intruded) << "3 cm ahead of the disc";
  EXPECT_FALSE(monitor().check(atRest, {{radius + 0.2, 0.0}}, ahead).intruded) << "20 cm ahead: it may go";
  // Setting off away from it, or past it beside the disc, is not stopped.
  std::vector<core::State> back;
  for (double x = -0.005; x >= -1.0; x -= 0.005) back.push_back({x, 0.0, 0.0, 0.1, 0.0});
  EXPECT_FALSE(monitor().check(atRest, {{radius + 0.03, 0.0}}, back).intruded);
  EXPECT_FALSE(monitor().check(atRest, {{0.0, radius + 0.03}}, ahead).intruded);
}

TEST(CollisionMonitor, AProtectiveStopBrakesWithinTheLimitsWhateverTheTrajectorySays) {
  const core::RobotLimits lim;
  controller::OnboardController c({lim, {}, 1.0, 1.0, 0.1});
  core::State robot{0, 0, 0, 1.0, 0};
  double now = 100.0;
  ASSERT_TRUE(c.accept(straight(now, 10.0), robot, now).ok());
  c.protectiveStop("collision monitor: obstacle 1.50 m away in the stop zone");
  const double dt = 0.01;
  int steps = 0;
  for (; steps < 1000 && robot.v > 0.0; ++steps) {
    const core::Velocity cmd = c.update(robot, now, dt);
    EXPECT_LE(cmd.v, robot.v);
    EXPECT_GE(cmd.v, robot.v - lim.maxAccel * dt - 1e-9);
    robot = core::integrate(robot, cmd, dt);
    now += dt;
  }
  EXPECT_EQ(robot.v, 0.0);
  EXPECT_NEAR(steps * dt, 1.0 / lim.maxAccel, 0.02);
  (void)c.update(robot, now, dt);
  EXPECT_EQ(c.mode(), controller::ControlMode::Stopped);
  EXPECT_NE(c.reason().find("collision monitor"), std::string::npos);
  c.clearProtectiveStop();
  ASSERT_TRUE(c.accept(straight(now, 10.0), {0, 0, 0, 0, 0}, now).ok());
  (void)c.update(robot, now, dt);
  EXPECT_EQ(c.mode(), controller::ControlMode::Tracking);
}

TEST(CollisionMonitor, ScanPointsAreInTheWorldFrame) {
  const auto pts =
      controller::scanPoints({1.0, 2.0, M_PI / 2, 0, 0}, 0.0, M_PI / 2, {1.0F, INFINITY, 0.01F}, 0.05, 8.0);
  ASSERT_EQ(pts.size(), 1U);
  EXPECT_NEAR(pts[0].x, 1.0, 1e-6);
  EXPECT_NEAR(pts[0].y, 3.0, 1e-6);
}

// Another robot of a fleet, predicted at the velocities it broadcasts: head-on or crossing at the same time
// brakes this one; a robot in a parallel lane, one driving away and one that crosses later do not.
TEST(CollisionMonitor, AnotherRobotOnACollisionCourseBrakesTheRobot) {
  const core::State robot{0, 0, 0, 1.0, 0};
  auto course = [](double x0, double y0, double theta, double v) {
    return std::vector<controller::Mover>{{{x0, y0, theta, v, 0.0}, 0.25}};
  };
  // Own straight path at 1 m/s along x, sampled every 20 ms.
  std::vector<core::State> path;
  for (double t = 0.0; t <= 3.0; t += 0.02) path.push_back({t, 0.0, 0.0, 1.0, 0.0});
  const auto m = monitor();
  // Head-on, 3 m apart, closing at 2 m/s: contact in 1.25 s, within the window.
  EXPECT_TRUE(m.checkMovers(robot, course(3.0, 0.0, core::kPi, 1.0), path).intruded);
  // Head-on but 6 m apart: contact in 2.75 s, beyond it (reaction 0.11 + braking 1.67 + 0.5 s).
  EXPECT_FALSE(m.checkMovers(robot, course(6.0, 0.0, core::kPi, 1.0), path).intruded);
  // Crossing from the side, reaching our path at x = 1.5 when we do.
  EXPECT_TRUE(m.checkMovers(robot, course(1.5, -1.5, core::kPi / 2, 1.0), path).intruded);
  // Crossing the same point 1.5 s after us: no contact.
  EXPECT_FALSE(m.checkMovers(robot, course(1.5, -3.0, core::kPi / 2, 1.0), path).intruded);
  // A parallel lane 1 m aside, and a robot ahead driving away faster than us.
  EXPECT_FALSE(m.checkMovers(robot, course(2.0, 1.0, core::kPi, 1.0), path).intruded);
  EXPECT_FALSE(m.checkMovers(robot, course(1.0, 0.0, 0.0, 1.2), path).intruded);
  // At rest with no trajectory, a robot that stands still 0.3 m away cannot be run into.
  EXPECT_FALSE(m.checkMovers({0, 0, 0, 0, 0}, course(0.8, 0.0, 0.0, 0.0)).intruded);
}

}  // namespace
