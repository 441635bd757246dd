#pragma once
// Plain value types shared by the whole core: poses, robot states, limits, goals and timed trajectories.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace dtrrt::core {

constexpr double kPi = std::numbers::pi;
inline double degToRad(double deg) {
  return deg * kPi / 180.0;
}
/// Wraps an angle into (-pi, pi]. Cheap for angles that are already near that range (the usual case).
inline double wrapAngle(double a) {
  if (!(std::abs(a) < 8.0 * kPi)) {
    if (!std::isfinite(a)) return a;
    a = std::remainder(a, 2.0 * kPi);
  }
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// Full robot state x = (x, y, theta, v, omega) of the paper's eq. 1.
struct State {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  double v = 0.0;
  double omega = 0.0;
};

/// Robot limits (SI units, radians). Every limit is a parameter; the defaults are the paper's robot.
struct RobotLimits {
  std::string name = "paper_sim";
  double radius = 0.25;                  ///< m
  double maxV = 1.0;                     ///< m/s, v in [0, maxV]
  double maxOmega = 30.0 * kPi / 180.0;  ///< rad/s
  double maxAccel = 0.6;                 ///< m/s^2
  double maxAlpha = 30.0 * kPi / 180.0;  ///< rad/s^2
};

/// Goal region: any heading and velocity inside the disc counts as arrival.
struct Goal {
  double x = 0.0;
  double y = 0.0;
  double radius = 0.5;
  bool contains(double px, double py) const {
    return (px - x) * (px - x) + (py - y) * (py - y) <= radius * radius;
  }
};

struct TrajectoryPoint {
  double t = 0.0;  ///< s, from the start of the trajectory
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  double v = 0.0;
  double omega = 0.0;
};

/// Timed states, one per control cycle. Velocities of point k are those reached at time t_k
/// (the accelerations between points are the controls, constant over one cycle).
struct Trajectory {
  std::vector<TrajectoryPoint> points;
  bool empty() const { return points.empty(); }
  double duration() const { return points.empty() ? 0.0 : points.back().t - points.front().t; }
};

inline State toState(const TrajectoryPoint& p) {
  return {p.x, p.y, p.theta, p.v, p.omega};
}

}  // namespace dtrrt::core
