#pragma once
// A differential-drive base as a real one behaves: it takes velocity commands (cmd_vel) with a watchdog
// (no command for cmd_vel_timeout and it brakes on its own, as diff_drive_controller does), applies them
// after a transport delay, through its own velocity and acceleration limiter and a first-order motor lag,
// and reports odometry from wheel encoders with per-wheel scale errors and noise, so that odometry drifts
// from the truth. Odometry starts at (0, 0, 0) in its own frame, wherever the robot stands. `ideal` removes
// every imperfection (the paper's benchmarks): the command takes effect at once, through the limiter only.
#include <cstdint>
#include <deque>
#include <random>
#include <string>

#include "dtrrt/core/dynamics.hpp"
#include "dtrrt/core/types.hpp"
#include "dtrrt/expected.hpp"

namespace dtrrt::sim {

struct BaseParams {
  core::RobotLimits limits;      // the base's own limiter (a base that is slower than this lags behind)
  double cmdTimeout = 0.5;       // s without a command before the base brakes on its own
  double delay = 0.02;           // s from a command's arrival to its effect (bus, driver)
  double lag = 0.05;             // s, first-order time constant of the wheel speed loop
  double wheelSeparation = 0.4;  // m
  double leftScaleError = 0.01;  // encoder scale error of each wheel (1 % reads 1 % long)
  double rightScaleError = -0.005;
  double encoderNoise = 0.005;  // std dev of each wheel's increment, as a fraction of it
  std::uint64_t seed = 1;
  bool ideal = false;
};

class BaseModel {
 public:
  /// `start`: the true pose in the world.
  BaseModel(BaseParams params, const core::State& start);

  /// A command that arrived at `now`, stamped `stamp` (< 0: an unstamped Twist; 0: a TwistStamped with a
  /// zero stamp, taken as its arrival). Refused when not finite, or stamped older than cmdTimeout on arrival
  /// (a TwistStamped from a clock that is behind: ros2_control drops those too).
  Expected<void> command(const core::Velocity& cmd, double now, double stamp = -1.0);
  /// Advances the robot by dt at time `now`.
  void step(double now, double dt);

  const core::State& truth() const { return truth_; }
  /// Pose in the odom frame and the measured velocities.
  const core::State& odometry() const { return odom_; }
  /// How far odometry has drifted: the truth moved into the odom frame as it was at the start, against it.
  double odometryError() const;
  bool timedOut() const { return timedOut_; }
  std::uint64_t commands() const { return commands_; }
  std::uint64_t refused() const { return refused_; }
  std::uint32_t timeouts() const { return timeouts_; }
  /// Set when a timeout starts or ends; the caller logs and clears it.
  std::string notice;

 private:
  struct Pending {
    double effectiveAt;
    double heardAt;
    core::Velocity cmd;
  };
  core::Velocity limit(const core::Velocity& target, double dt) const;

  BaseParams params_;
  core::State start_;
  core::State truth_;
  core::State odom_;
  std::deque<Pending> pending_;
  core::Velocity target_;    // the command in effect
  core::Velocity setpoint_;  // after the limiter
  double lastHeard_ = -1e9;  // arrival (or stamp) of the command in effect
  bool timedOut_ = true;     // no command yet
  bool restAfterTimeout_ = false;
  std::uint64_t commands_ = 0;
  std::uint64_t refused_ = 0;
  std::uint32_t timeouts_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace dtrrt::sim
