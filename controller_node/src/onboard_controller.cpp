#include "onboard_controller.hpp"

#include <algorithm>
#include <cmath>

namespace dtrrt::controller {
namespace {

constexpr double kRestV = 0.01;      // m/s
constexpr double kRestOmega = 0.01;  // rad/s
constexpr double kRampSlack = 0.05;  // m/s (rad/s) of a base's lag and noise around the command

bool finitePoint(const core::TrajectoryPoint& p) {
  return std::isfinite(p.t) && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta) &&
         std::isfinite(p.v) && std::isfinite(p.omega);
}

Expected<void> checkTrajectory(const core::Trajectory& traj, const core::RobotLimits& limits) {
  if (traj.points.empty()) return Error{"trajectory has no points"};
  constexpr double kSlack = 1e-6;
  for (std::size_t k = 0; k < traj.points.size(); ++k) {
    const core::TrajectoryPoint& p = traj.points[k];
    if (!finitePoint(p)) return Error{"trajectory point " + std::to_string(k) + " is not finite"};
    if (p.v < -kSlack || p.v > limits.maxV + kSlack) {
      return Error{"trajectory point " + std::to_string(k) + " has v=" + std::to_string(p.v) +
                   " outside [0, v_max]"};
    }
    if (std::abs(p.omega) > limits.maxOmega + kSlack) {
      return Error{"trajectory point " + std::to_string(k) + " has |omega| above omega_max"};
    }
    if (k > 0 && !(p.t > traj.points[k - 1].t)) {
      return Error{"trajectory times are not increasing at point " + std::to_string(k)};
    }
  }
  return {};
}

}  // namespace

const char* toString(ControlMode mode) {
  switch (mode) {
    case ControlMode::Idle:
      return "idle";
    case ControlMode::Tracking:
      return "tracking";
    case ControlMode::Braking:
      return "braking";
    case ControlMode::Stopped:
      return "stopped";
  }
  return "?";
}

Expected<void> OnboardController::accept(TimedTrajectory trajectory, const core::State& robot, double now) {
  if (!std::isfinite(trajectory.start)) return Error{"trajectory start time is not finite"};
  if (auto err = checkTrajectory(trajectory.trajectory, params_.limits); !err) return err;
  skew_.observe(now, trajectory.start);
  if (skew_.skewed()) {
    // The trajectory in force was timed on the same wrong clock: stop following it too.
    const std::string why = skew_.reason();
    if (active_) plannerLost(why);
    reason_ = why;
    return Error{why};
  }
  const auto& pts = trajectory.trajectory.points;
  if (trajectory.start + pts.back().t < now) return Error{"trajectory ended before it arrived"};
  TimedTrajectory previous = std::move(current_);
  const bool wasActive = active_;
  current_ = std::move(trajectory);
  active_ = true;
  const core::TrajectoryPoint ref = referenceAt(now);
  if (std::hypot(ref.x - robot.x, ref.y - robot.y) > params_.maxPositionJump) {
    current_ = std::move(previous);
    active_ = wasActive;
    return Error{"trajectory is more than " + std::to_string(params_.maxPositionJump) + " m from the robot"};
  }
  lastReceived_ = now;
  return {};
}

void OnboardController::plannerLost(const std::string& reason) {
  active_ = false;
  brake(reason);
}

void OnboardController::brake(const std::string& reason) {
  if (mode_ == ControlMode::Tracking || mode_ == ControlMode::Idle) mode_ = ControlMode::Braking;
  reason_ = reason;
}

core::TrajectoryPoint OnboardController::referenceAt(double now) const {
  const auto& pts = current_.trajectory.points;
  const double t = now - current_.start;
  if (t <= pts.front().t) return pts.front();
  if (t >= pts.back().t) return pts.back();
  const auto it = std::upper_bound(pts.begin(), pts.end(), t,
                                   [](double value, const core::TrajectoryPoint& p) { return value < p.t; });
  const core::TrajectoryPoint& b = *it;
  const core::TrajectoryPoint& a = *(it - 1);
  const double f = (t - a.t) / (b.t - a.t);
  core::TrajectoryPoint r;
  r.t = t;
  r.x = a.x + f * (b.x - a.x);
  r.y = a.y + f * (b.y - a.y);
  r.theta = core::wrapAngle(a.theta + f * core::wrapAngle(b.theta - a.theta));
  r.v = a.v + f * (b.v - a.v);
  r.omega = a.omega + f * (b.omega - a.omega);
  return r;
}

std::vector<core::State> OnboardController::intendedPath(double now, double horizon, double step) const {
  if (!protective_.empty() || mode_ != ControlMode::Tracking) return {};
  return pathIfReleased(now, horizon, step);
}

std::vector<core::State> OnboardController::pathIfReleased(double now, double horizon, double step) const {
  std::vector<core::State> out;
  if (!active_) return out;
  const double end = current_.start + current_.trajectory.points.back().t;
  for (double t = now; t <= std::min(now + horizon, end) + 1e-9; t += step) {
    const core::TrajectoryPoint p = referenceAt(t);
    out.push_back({p.x, p.y, p.theta, p.v, p.omega});
  }
  return out;
}

core::Velocity OnboardController::update(const core::State& robot, double now, double dt) {
  if (active_ && lastReceived_ >= 0.0 && now - lastReceived_ > params_.stalePeriod) {
    active_ = false;
    brake("trajectory is stale");
  }
  if (active_ && now > current_.start + current_.trajectory.points.back().t) {
    active_ = false;
    brake("trajectory ended");
  }
  core::Velocity desired{0.0, 0.0};
  // At rest: commanding nothing, and the base says it stands still (odometry is never exactly zero
  // everywhere, but it is below these).
  const bool atRest = command_.v == 0.0 && command_.omega == 0.0 && std::abs(robot.v) < kRestV &&
                      std::abs(robot.omega) < kRestOmega;
  if (!protective_.empty()) {
    mode_ = atRest ? ControlMode::Stopped : ControlMode::Braking;
    reason_ = protective_;
  } else if (active_) {
    mode_ = ControlMode::Tracking;
    reason_ = "tracking";
    desired = core::trackReference(robot, referenceAt(now), params_.gains);
  } else if (mode_ != ControlMode::Idle) {
    mode_ = atRest ? ControlMode::Stopped : ControlMode::Braking;
  }
  // The ramp starts at the last command: the base follows it with a lag, and its odometry is biased and
  // noisy. A controller that has commanded nothing yet (started under a moving robot) starts at the robot's
  // own speed, so that braking ramps down from it within the limits instead of stepping to zero.
  const bool fresh = !commanded_ && (std::abs(robot.v) > kRampSlack || std::abs(robot.omega) > kRampSlack);
  core::State from = robot;
  if (!fresh) {
    from.v = command_.v;
    from.omega = command_.omega;
  }
  command_ = core::limitVelocity(from, desired, params_.limits, dt);
  commanded_ = true;
  return command_;
}

}  // namespace dtrrt::controller
