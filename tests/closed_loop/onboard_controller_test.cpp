// The robot's onboard controller: what it refuses, and that it brakes within the limits when it must.
#include "onboard_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dtrrt/core/occupancy_grid.hpp"
#include "world.hpp"

namespace {

using namespace dtrrt;

core::RobotLimits limits() {
  return core::RobotLimits{};
}

/// A straight trajectory along +x at full speed, one point per 0.1 s, starting at the robot.
controller::TimedTrajectory straight(double start, double duration) {
  controller::TimedTrajectory t;
  t.start = start;
  for (double s = 0.0; s <= duration + 1e-9; s += 0.1)
    t.trajectory.points.push_back({s, s, 0.0, 0.0, 1.0, 0.0});
  return t;
}

struct Robot {
  core::State state{0.0, 0.0, 0.0, 1.0, 0.0};
  double now = 100.0;
};

/// Steps until the robot is at rest; returns the time it took and checks every step keeps the limits.
double brakeToRest(controller::OnboardController& c, Robot& r) {
  const double dt = 0.01;
  const double t0 = r.now;
  for (int k = 0; k < 1000; ++k) {
    const core::Velocity cmd = c.update(r.state, r.now, dt);
    EXPECT_LE(std::abs(cmd.v - r.state.v), limits().maxAccel * dt + 1e-9);
    EXPECT_LE(std::abs(cmd.omega - r.state.omega), limits().maxAlpha * dt + 1e-9);
    r.state = core::integrate(r.state, cmd, dt);
    r.now += dt;
    if (r.state.v == 0.0 && r.state.omega == 0.0) return r.now - t0;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(OnboardController, RefusesMalformedTrajectories) {
  controller::OnboardController c({limits(), {}, 1.0, 1.0});
  const core::State robot{};
  auto nan = straight(100.0, 1.0);
  nan.trajectory.points[3].x = std::nan("");
  EXPECT_NE(c.accept(nan, robot, 100.0).error().find("not finite"), std::string::npos);
  auto backwards = straight(100.0, 1.0);
  backwards.trajectory.points[4].t = backwards.trajectory.points[3].t;
  EXPECT_NE(c.accept(backwards, robot, 100.0).error().find("increasing"), std::string::npos);
  auto fast = straight(100.0, 1.0);
  fast.trajectory.points[2].v = 1.5;
  EXPECT_NE(c.accept(fast, robot, 100.0).error().find("v_max"), std::string::npos);
  EXPECT_NE(c.accept(controller::TimedTrajectory{}, robot, 100.0).error().find("no points"),
            std::string::npos);
  EXPECT_NE(c.accept(straight(100.0, 1.0), {5.0, 5.0, 0.0, 0.0, 0.0}, 100.0).error().find("from the robot"),
            std::string::npos);
  EXPECT_NE(c.accept(straight(90.0, 1.0), robot, 100.0).error().find("ended"), std::string::npos);
  EXPECT_EQ(c.mode(), controller::ControlMode::Idle);
  EXPECT_TRUE(c.accept(straight(100.0, 1.0), robot, 100.0).ok());
}

TEST(OnboardController, BrakesToRestWithinTheLimitsWhenTheTrajectoryEnds) {
  controller::OnboardController c({limits(), {}, 5.0, 1.0});
  Robot r;
  ASSERT_TRUE(c.accept(straight(r.now, 1.0), r.state, r.now).ok());
  const double t = brakeToRest(c, r);
  c.update(r.state, r.now, 0.01);
  // One second of trajectory, then v_max / a_max of braking (1.67 s), plus a tick of slack.
  EXPECT_LE(t, 1.0 + limits().maxV / limits().maxAccel + 0.05);
  EXPECT_EQ(c.mode(), controller::ControlMode::Stopped);
  EXPECT_EQ(c.reason(), "trajectory ended");
}

TEST(OnboardController, BrakesWhenTheTrajectoryGoesStale) {
  controller::OnboardController c({limits(), {}, 0.5, 1.0});
  Robot r;
  ASSERT_TRUE(c.accept(straight(r.now, 10.0), r.state, r.now).ok());
  const double t = brakeToRest(c, r);
  EXPECT_LE(t, 0.5 + limits().maxV / limits().maxAccel + 0.05);
  EXPECT_EQ(c.reason(), "trajectory is stale");
}

TEST(OnboardController, BrakesAtOnceWhenThePlannerIsLost) {
  controller::OnboardController c({limits(), {}, 5.0, 1.0});
  Robot r;
  ASSERT_TRUE(c.accept(straight(r.now, 10.0), r.state, r.now).ok());
  c.plannerLost("planner liveliness lost");
  const double t = brakeToRest(c, r);
  EXPECT_LE(t, limits().maxV / limits().maxAccel + 0.05);
  EXPECT_EQ(c.reason(), "planner liveliness lost");
  // A new trajectory brings it back.
  EXPECT_TRUE(c.accept(straight(r.now, 2.0), {r.state.x, 0.0, 0.0, 0.0, 0.0}, r.now).ok());
  c.update(r.state, r.now, 0.01);
  EXPECT_EQ(c.mode(), controller::ControlMode::Tracking);
}

TEST(World, ClearanceIsExactToTheOccupiedSquares) {
  // One occupied cell at (5, 5) of a 0.1 m grid: it covers [0.5, 0.6) x [0.5, 0.6).
  std::vector<std::string> rows(11, std::string(11, '.'));
  rows[5][5] = '#';
  sim::World w(std::make_shared<core::DistanceField>(core::gridFromAscii(rows, 0.1)), {});
  EXPECT_NEAR(w.clearance({0.75, 0.55}, 0.0), 0.15, 1e-9);
  EXPECT_NEAR(w.clearance({0.55, 0.35}, 0.0), 0.15, 1e-9);
  EXPECT_NEAR(w.clearance({0.7, 0.7}, 0.0), std::hypot(0.1, 0.1), 1e-9);
  EXPECT_LE(w.clearance({0.55, 0.55}, 0.0), 0.0);
  EXPECT_NEAR(w.clearance({0.55, 0.03}, 0.0), 0.03, 1e-9);  // the map's edge is a wall
}

TEST(World, RaysHitShapesAndWalls) {
  core::OccupancyGrid g = core::gridFromAscii(std::vector<std::string>(20, std::string(40, '.')), 0.1);
  sim::Shape box;
  box.kind = sim::Shape::Kind::Box;
  box.halfX = box.halfY = 0.2;
  box.path = {{2.0, 1.0}};
  sim::Shape moving;
  moving.radius = 0.1;
  moving.path = {{1.0, 0.2}, {1.0, 1.8}};
  moving.speed = 0.4;
  sim::World w(std::make_shared<core::DistanceField>(g), {box, moving});
  EXPECT_NEAR(w.rayCast({0.5, 1.0}, 0.0, 10.0, 100.0), 1.3, 1e-9);  // the box's face at x = 1.8
  EXPECT_NEAR(w.rayCast({0.5, 1.5}, 0.0, 10.0, 0.0), 3.5, 0.05);    // the map's edge at x = 4.0
  // The moving circle is at (1.0, 1.0) after 2 s and back at its start after 8 s.
  EXPECT_NEAR(w.clearance({1.0, 1.0}, 2.0), -0.1, 1e-9);
  EXPECT_GT(w.clearance({1.0, 1.0}, 8.0), 0.5);
}

}  // namespace
