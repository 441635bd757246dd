#pragma once
// The trajectory tracker of the onboard controller: tracks the last received trajectory with the Kanayama
// controller, and brakes within the limits to a stop when there is nothing valid to track. It stays on the
// robot when the planner runs offboard, so it trusts nothing it receives, its clock included. Its commands
// ramp from the last command within the limits (the base follows them with a lag, so the measured velocity
// is not where the next command starts).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clock_skew.hpp"
#include "dtrrt/core/dynamics.hpp"
#include "dtrrt/core/types.hpp"
#include "dtrrt/expected.hpp"

namespace dtrrt::controller {

enum class ControlMode : std::uint8_t { Idle, Tracking, Braking, Stopped };
const char* toString(ControlMode mode);

/// A trajectory on the robot's clock: point k is due at start + points[k].t (seconds).
struct TimedTrajectory {
  core::Trajectory trajectory;
  double start = 0.0;  ///< s, on the same clock as update()'s `now`
  std::uint64_t id = 0;
};

struct OnboardParams {
  core::RobotLimits limits;
  core::ControllerGains gains;
  double stalePeriod = 1.0;      ///< s: brake when no trajectory arrived for this long
  double maxPositionJump = 1.0;  ///< m: reject a trajectory whose current point is this far from the robot
  double maxClockSkew = 0.1;     ///< s: refuse trajectories whose clock is further from the robot's
  double clockSkewWindow = 1.0;  ///< s of trajectory arrivals the skew estimate looks at
};

class OnboardController {
 public:
  explicit OnboardController(OnboardParams params)
      : params_(params), skew_(params.maxClockSkew, params.clockSkewWindow) {}

  /// Validates and adopts a trajectory received at `now`. Returns an empty string, or why it was refused
  /// (the previous trajectory stays in force then).
  Expected<void> accept(TimedTrajectory trajectory, const core::State& robot, double now);
  /// The planner is gone (liveliness lost) or late (deadline missed): brake until a new trajectory arrives.
  void plannerLost(const std::string& reason);

  /// Something is in the stop zone (see CollisionMonitor): brake to rest, whatever the trajectory says, until
  /// clearProtectiveStop(). The trajectory stays in force and is tracked again after that.
  void protectiveStop(const std::string& reason) { protective_ = reason; }
  void clearProtectiveStop() { protective_.clear(); }
  bool protectiveStopActive() const { return !protective_.empty(); }

  /// Where the trajectory being tracked takes the robot from `now`, every `step` s for `horizon` s; empty
  /// when nothing is tracked (idle, braking, a protective stop).
  std::vector<core::State> intendedPath(double now, double horizon, double step) const;
  /// The same path as if a protective stop were released now: whether releasing it would be safe.
  std::vector<core::State> pathIfReleased(double now, double horizon, double step) const;

  /// The velocities to command this cycle (within the acceleration and velocity limits of the last command).
  /// `robot`: the pose and the measured velocities.
  core::Velocity update(const core::State& robot, double now, double dt);
  /// Brake to rest and follow nothing until a new trajectory is accepted; `reason` says why.
  void stop(const std::string& reason) { plannerLost(reason); }
  const core::Velocity& lastCommand() const { return command_; }
  /// The reference of the trajectory in force at `now`, if one is tracked.
  std::optional<core::TrajectoryPoint> reference(double now) const {
    return active_ ? std::optional<core::TrajectoryPoint>(referenceAt(now)) : std::nullopt;
  }

  ControlMode mode() const { return mode_; }
  const std::string& reason() const { return reason_; }
  std::uint64_t trajectoryId() const { return active_ ? current_.id : 0; }
  /// Robot clock minus the planner's (plus the least latency), from the trajectories' stamps.
  std::optional<double> clockOffset() const { return skew_.offset(); }
  bool clockSkewed() const { return skew_.skewed(); }

 private:
  /// Reference point at time `now` (linear interpolation, heading along the shorter arc).
  core::TrajectoryPoint referenceAt(double now) const;
  void brake(const std::string& reason);

  OnboardParams params_;
  ClockSkewMonitor skew_;
  std::string protective_;
  TimedTrajectory current_;
  bool active_ = false;
  double lastReceived_ = -1.0;
  core::Velocity command_;
  bool commanded_ = false;  // a command went out: the ramp starts from the last one
  ControlMode mode_ = ControlMode::Idle;
  std::string reason_ = "no trajectory yet";
};

}  // namespace dtrrt::controller
