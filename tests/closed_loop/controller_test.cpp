// The onboard controller against a simulated base (sim::BaseModel), without DDS: what it does when the base,
// the odometry, the scan, the localization or the planner fail it.
#include "controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "base_model.hpp"

namespace {

using namespace dtrrt;

core::RobotLimits limits() {
  return core::RobotLimits{};  // the paper's robot: 1 m/s, 0.6 m/s^2
}

/// A straight trajectory from (x0, y0) along +x at 1 m/s (after accelerating), stamped at `start`.
controller::TimedTrajectory straight(double start, double x0, double y0, double duration = 20.0) {
  controller::TimedTrajectory t;
  t.start = start;
  t.id = 1;
  core::State s{x0, y0, 0.0, 0.0, 0.0};
  for (double k = 0.0; k <= duration + 1e-9; k += 0.1) {
    t.trajectory.points.push_back({k, s.x, s.y, 0.0, s.v, 0.0});
    s = core::stepDynamics(s, {1.0, 0.0}, limits(), 0.1);
  }
  return t;
}

/// Controller and base on one simulated clock: odometry every 20 ms, map -> odom from the truth.
struct Rig {
  explicit Rig(controller::ControllerParams p = params(), sim::BaseParams b = base())
      : controller(p), robot(b, {2.0, 3.0, 0.0, 0.0, 0.0}) {
    feed();
  }
  static controller::ControllerParams params() {
    controller::ControllerParams p;
    p.onboard.limits = limits();
    p.collisionMonitor = false;
    return p;
  }
  static sim::BaseParams base() {
    sim::BaseParams b;
    b.limits = limits();
    return b;
  }
  void feed() {
    if (odometry) controller.onOdometry({now, robot.odometry()});
    if (localization)
      controller.onMapToOdom(core::mapToOdom(core::poseOf(robot.truth()), core::poseOf(robot.odometry())),
                             now);
  }
  /// Runs `seconds` of 20 ms control cycles (the base steps at 10 ms). The planner sends `plan` again every
  /// 100 ms while it is set, as the planner node does.
  void run(double seconds) {
    for (const double end = now + seconds; now < end - 1e-9;) {
      feed();
      if (plan && ++cycles % 5 == 0) {
        // Stamped when sent, as the planner does: the same timeline, points relative to the new stamp.
        controller::TimedTrajectory sent = *plan;
        for (auto& p : sent.trajectory.points) p.t -= now - plan->start;
        sent.start = now;
        if (auto ok = controller.onTrajectory(sent, "map", now); !ok) lastRefusal = ok.error();
      }
      const core::Velocity cmd = controller.step(now, 0.02);
      commands.push_back(cmd);
      if (baseListens) (void)robot.command(cmd, now, now);
      for (int k = 0; k < 2; ++k) {
        robot.step(now, 0.01);
        now += 0.01;
      }
    }
  }
  controller::Controller controller;
  sim::BaseModel robot;
  double now = 100.0;
  bool odometry = true, localization = true, baseListens = true;
  std::optional<controller::TimedTrajectory> plan;
  std::string lastRefusal;
  long cycles = 0;
  std::vector<core::Velocity> commands;
};

/// The commands ramp within the limits (20 ms cycles).
void expectRamped(const std::vector<core::Velocity>& cmds) {
  for (std::size_t k = 1; k < cmds.size(); ++k) {
    EXPECT_LE(std::abs(cmds[k].v - cmds[k - 1].v), limits().maxAccel * 0.02 + 1e-9) << "command " << k;
  }
}

TEST(Controller, TracksOnDriftingOdometryThroughMapToOdom) {
  Rig rig;
  rig.plan = straight(rig.now, 2.0, 3.0);
  ASSERT_TRUE(rig.controller.onTrajectory(*rig.plan, "map", rig.now).ok());
  rig.run(8.0);
  EXPECT_EQ(rig.controller.mode(), controller::ControlMode::Tracking)
      << rig.controller.reason() << "; refused: " << rig.lastRefusal;
  EXPECT_GT(rig.robot.truth().x, 8.0);
  EXPECT_LT(std::abs(rig.robot.truth().y - 3.0), 0.05);
  EXPECT_GT(rig.robot.odometryError(), 0.005) << "the base's odometry should drift";
  EXPECT_LT(std::abs(rig.controller.trackingError().crossTrack), 0.05);
  expectRamped(rig.commands);
}

TEST(Controller, WithoutMapToOdomItDoesNotMoveAndSaysWhy) {
  Rig rig;
  controller::Controller fresh(Rig::params());
  fresh.onOdometry({rig.now, rig.robot.odometry()});
  const auto refused = fresh.onTrajectory(straight(rig.now, 2.0, 3.0), "map", rig.now);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("map -> odom"), std::string::npos) << refused.error();
  const core::Velocity cmd = fresh.step(rig.now, 0.02);
  EXPECT_EQ(cmd.v, 0.0);
  EXPECT_NE(fresh.reason().find("no map -> odom transform yet"), std::string::npos) << fresh.reason();
}

TEST(Controller, ATrajectoryInAnotherFrameIsRefused) {
  Rig rig;
  const auto refused = rig.controller.onTrajectory(straight(rig.now, 2.0, 3.0), "odom", rig.now);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("frame 'odom'"), std::string::npos) << refused.error();
  rig.run(1.0);
  EXPECT_LT(rig.robot.truth().x, 2.01);
}

TEST(Controller, StaleOdometryBrakesWithRampedCommands) {
  Rig rig;
  rig.plan = straight(rig.now, 2.0, 3.0);
  ASSERT_TRUE(rig.controller.onTrajectory(*rig.plan, "map", rig.now).ok());
  rig.run(3.0);
  ASSERT_GT(rig.robot.truth().v, 0.9);
  rig.odometry = false;
  rig.run(0.3);
  EXPECT_NE(rig.controller.reason().find("odometry is stale"), std::string::npos) << rig.controller.reason();
  rig.run(2.0);
  EXPECT_EQ(rig.commands.back().v, 0.0) << "still commanding motion on stale odometry";
  EXPECT_LT(rig.robot.truth().v, 1e-3);
  expectRamped(rig.commands);
}

TEST(Controller, ABaseThatDoesNotFollowIsNoLongerCommanded) {
  Rig rig;
  rig.baseListens = false;  // stuck, e-stopped, or listening on another topic
  rig.plan = straight(rig.now, 2.0, 3.0);
  ASSERT_TRUE(rig.controller.onTrajectory(*rig.plan, "map", rig.now).ok());
  rig.run(2.5);
  EXPECT_TRUE(rig.controller.baseFault());
  EXPECT_NE(rig.controller.reason().find("does not follow its commands"), std::string::npos)
      << rig.controller.reason();
  rig.run(1.0);
  EXPECT_EQ(rig.commands.back().v, 0.0);
  EXPECT_NE(rig.controller.mode(), controller::ControlMode::Tracking);
  // A new plan from rest, for the robot at rest, is followed again (the fault clears).
  rig.baseListens = true;
  rig.plan = straight(rig.now, rig.robot.truth().x, rig.robot.truth().y);
  rig.plan->id = 2;
  ASSERT_TRUE(rig.controller.onTrajectory(*rig.plan, "map", rig.now).ok());
  rig.run(3.0);
  EXPECT_FALSE(rig.controller.baseFault());
  EXPECT_GT(rig.robot.truth().x, 3.0);
}

TEST(Controller, AStaleScanIsAProtectiveStop) {
  auto p = Rig::params();
  p.collisionMonitor = true;
  Rig rig(p);
  ASSERT_TRUE(rig.controller.onTrajectory(straight(rig.now, 2.0, 3.0), "map", rig.now).ok());
  rig.controller.onScan({rig.now, {}});  // one scan, nothing in it, then none
  rig.run(0.3);
  EXPECT_EQ(rig.controller.mode(), controller::ControlMode::Tracking) << rig.controller.reason();
  rig.run(1.0);
  EXPECT_TRUE(rig.controller.protectiveStopActive());
  EXPECT_NE(rig.controller.reason().find("scan is stale"), std::string::npos) << rig.controller.reason();
  rig.run(3.0);
  EXPECT_LT(rig.robot.truth().v, 1e-3);
  expectRamped(rig.commands);
}

TEST(Controller, ARelocalisationBrakesToRestThenANewPlanIsFollowed) {
  Rig rig;
  rig.plan = straight(rig.now, 2.0, 3.0);
  ASSERT_TRUE(rig.controller.onTrajectory(*rig.plan, "map", rig.now).ok());
  rig.run(3.0);
  ASSERT_GT(rig.robot.truth().v, 0.9);
  // The localization puts the robot 0.8 m to the side: map -> odom jumps.
  rig.localization = false;
  auto t = core::mapToOdom(core::poseOf(rig.robot.truth()), core::poseOf(rig.robot.odometry()));
  t.y += 0.8;
  rig.controller.onMapToOdom(t, rig.now);
  EXPECT_NE(rig.controller.reason().find("a relocalisation"), std::string::npos) << rig.controller.reason();
  rig.plan.reset();  // the planner sees the jump too, and braking is what it sends
  for (int k = 0; k < 200 && rig.robot.truth().v > 0.0; ++k) {
    rig.controller.onMapToOdom(t, rig.now);
    rig.run(0.02);
  }
  EXPECT_LT(rig.robot.truth().v, 1e-3);
  rig.run(0.5);
  const auto placed = rig.controller.robot();
  ASSERT_TRUE(placed);
  auto replanned = straight(rig.now, placed->x, placed->y);
  replanned.id = 2;
  EXPECT_TRUE(rig.controller.onTrajectory(replanned, "map", rig.now).ok());
}

TEST(BaseModel, AWatchdogBrakesTheBaseWhenCommandsStop) {
  sim::BaseModel base(Rig::base(), {0.0, 0.0, 0.0, 0.0, 0.0});
  double now = 10.0;
  for (int k = 0; k < 300; ++k, now += 0.01) {
    if (k % 2 == 0) ASSERT_TRUE(base.command({1.0, 0.0}, now).ok());
    base.step(now, 0.01);
  }
  ASSERT_GT(base.truth().v, 0.9);
  int steps = 0;
  for (; steps < 1000 && base.truth().v > 0.0; ++steps, now += 0.01) base.step(now, 0.01);
  EXPECT_TRUE(base.timedOut());
  EXPECT_EQ(base.timeouts(), 1u);
  // At rest within the timeout plus braking at the limits, plus the motor settling (six time constants).
  EXPECT_LE(steps * 0.01, 0.5 + 1.0 / 0.6 + 6 * 0.05);
}

TEST(BaseModel, AStampedCommandOlderThanTheTimeoutIsDropped) {
  sim::BaseModel base(Rig::base(), {});
  const auto old = base.command({0.5, 0.0}, 10.0, 9.2);
  ASSERT_FALSE(old.ok());
  EXPECT_NE(old.error().find("clock"), std::string::npos) << old.error();
  EXPECT_TRUE(base.command({0.5, 0.0}, 10.0, 0.0).ok()) << "a zero stamp is its arrival";
  EXPECT_FALSE(base.command({std::nan(""), 0.0}, 10.0).ok());
  EXPECT_EQ(base.refused(), 2u);
}

TEST(BaseModel, TheIdealBaseFollowsAtOnceWithExactOdometry) {
  auto p = Rig::base();
  p.ideal = true;
  sim::BaseModel base(p, {1.0, 2.0, 0.5, 0.0, 0.0});
  double now = 0.0;
  for (int k = 0; k < 500; ++k, now += 0.01) {
    (void)base.command({0.8, 0.2}, now);
    base.step(now, 0.01);
  }
  EXPECT_LT(base.odometryError(), 1e-9);
  EXPECT_NEAR(base.truth().v, 0.8, 1e-9);
}

}  // namespace
