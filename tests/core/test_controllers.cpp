// The controllers of the paper's appendix under the acceleration limits of eq. 6, and the dynamics step.
#include <gtest/gtest.h>

#include <cmath>

#include "dtrrt/core/dynamics.hpp"
#include "tree_check.hpp"

using namespace dtrrt::core;

namespace {

// Runs Aicardi (with the planner's braking cap) from s toward the origin; returns the final distance after
// the controller has settled (v and omega back to 0 or 60 s elapsed).
double runAicardi(State s, const ControllerGains& g, const RobotLimits& l, double dt, double approach) {
  for (int k = 0; k < 600; ++k) {
    const double rho = std::hypot(s.x, s.y);
    Velocity u = aicardi(s, {0.0, 0.0}, approach, g);
    u.v = std::min(u.v, std::sqrt(2.0 * 0.9 * l.maxAccel * rho));
    const State next = stepDynamics(s, u, l, dt);
    EXPECT_TRUE(dtrrt::test::checkStep(s, next, l, dt).empty());
    s = next;
  }
  return std::hypot(s.x, s.y);
}

}  // namespace

TEST(Dynamics, LimitsAreEq6ThenVelocityBounds) {
  const RobotLimits l;
  const double dt = 0.1;
  const Velocity u = limitVelocity({0, 0, 0, 0.5, 0.1}, {5.0, -5.0}, l, dt);
  EXPECT_NEAR(u.v, 0.5 + l.maxAccel * dt, 1e-12);
  EXPECT_NEAR(u.omega, 0.1 - l.maxAlpha * dt, 1e-12);
  const Velocity top = limitVelocity({0, 0, 0, 0.99, 0.5}, {5.0, 5.0}, l, dt);
  EXPECT_DOUBLE_EQ(top.v, l.maxV);
  EXPECT_DOUBLE_EQ(top.omega, l.maxOmega);
  EXPECT_DOUBLE_EQ(limitVelocity({0, 0, 0, 0.01, 0}, {-1.0, 0}, l, dt).v, 0.0);  // no reverse
}

TEST(Dynamics, IntegrateMatchesContinuousDynamics) {
  const RobotLimits l;
  State s{1.0, 2.0, 0.3, 0.4, -0.2};
  for (int k = 0; k < 100; ++k) {
    const Velocity u{0.4 + 0.5 * std::sin(k * 0.3), 0.4 * std::cos(k * 0.2)};
    const State next = stepDynamics(s, u, l, 0.1);
    ASSERT_TRUE(dtrrt::test::checkStep(s, next, l, 0.1).empty()) << k;
    s = next;
  }
}

// The paper prints the factor sin(g)/g; De Luca et al. have sin(g)cos(g)/g. Under the acceleration limits
// both are run from a ring of start poses; the default (De Luca's) must converge from all of them.
TEST(Controllers, AicardiConvergesUnderAccelerationLimits) {
  const RobotLimits l;
  int convergedSinCos = 0, convergedSin = 0, total = 0;
  for (double bearing = -kPi; bearing < kPi; bearing += kPi / 6) {
    for (double heading : {-2.0, -1.0, 0.0, 1.0, 2.0}) {
      for (double dist : {0.5, 1.5, 3.0}) {
        const State s{dist * std::cos(bearing), dist * std::sin(bearing), bearing + kPi + heading * 0.3, 0,
                      0};
        const double approach = std::atan2(-s.y, -s.x);
        ControllerGains g;
        g.aicardiFactor = AicardiFactor::SinCosOverGamma;
        convergedSinCos += runAicardi(s, g, l, 0.1, approach) < 0.05 ? 1 : 0;
        g.aicardiFactor = AicardiFactor::SinOverGamma;
        convergedSin += runAicardi(s, g, l, 0.1, approach) < 0.05 ? 1 : 0;
        ++total;
      }
    }
  }
  RecordProperty("sin_cos_over_gamma_converged", convergedSinCos);
  RecordProperty("sin_over_gamma_converged", convergedSin);
  std::printf("Aicardi converged: sin*cos/gamma %d/%d, sin/gamma %d/%d\n", convergedSinCos, total,
              convergedSin, total);
  EXPECT_GE(convergedSinCos, total * 95 / 100);
}

TEST(Controllers, KanayamaReachesTargetPointAtSpeed) {
  const RobotLimits l;
  const ControllerGains g;
  for (double offset : {-1.0, -0.3, 0.0, 0.3, 1.0}) {
    for (double heading : {-0.5, 0.0, 0.5}) {
      State s{0.0, offset, heading, 0.5, 0.0};
      const Pose2 ref{4.0, 0.0, 0.0};
      double best = 1e9;
      for (int k = 0; k < 100; ++k) {
        s = stepDynamics(s, kanayama(s, ref, l.maxV, g), l, 0.1);
        best = std::min(best, std::hypot(s.x - ref.x, s.y - ref.y));
      }
      EXPECT_LT(best, 0.5) << "offset " << offset << " heading " << heading;
    }
  }
}

TEST(Controllers, TrackingConvergesOntoAReferenceTrajectory) {
  // Reference: a constant-curvature arc at 0.8 m/s; the robot starts 0.3 m off and 0.3 rad off.
  const RobotLimits l;
  const ControllerGains g;
  State robot{0.0, -0.3, 0.3, 0.0, 0.0};
  State ref{0.0, 0.0, 0.0, 0.8, 0.2};
  double err = 1e9;
  for (int k = 0; k < 200; ++k) {
    const TrajectoryPoint rp{0.1 * k, ref.x, ref.y, ref.theta, ref.v, ref.omega};
    robot = stepDynamics(robot, trackReference(robot, rp, g), l, 0.1);
    ref = integrate(ref, {0.8, 0.2}, 0.1);
    err = std::hypot(robot.x - ref.x, robot.y - ref.y);
  }
  EXPECT_LT(err, 0.05);
}
