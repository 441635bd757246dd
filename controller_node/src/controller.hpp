#pragma once
// The robot's onboard controller without DDS: what it hears (trajectories, odometry, map -> odom, scans,
// other robots), how it places the robot (map -> odom composed with the odometry, REP 105), and the velocity
// command it sends every control cycle. It brakes, within the limits, for everything it cannot trust: a lost
// or late planner, stale odometry, a stale scan while the collision monitor is on, a relocalisation, and a
// base that does not follow its commands. The node (controller_node.cpp) and the in-process loop
// (closed_loop/) drive it alike.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "collision_monitor.hpp"
#include "dtrrt/core/frames.hpp"
#include "dtrrt/expected.hpp"
#include "onboard_controller.hpp"

namespace dtrrt::controller {

struct ControllerParams {
  OnboardParams onboard;
  std::string trackingFrame = "map";  // the trajectories' frame; "odom" tracks on odometry alone
  std::string odomFrame = "odom";
  double odomTimeout = 0.25;  // s: odometry older than this brakes (12 periods of a 50 Hz base)
  bool collisionMonitor = true;
  double monitorMargin = 0.05;   // m
  double scanTimeout = 0.5;      // s: with the monitor on, a scan older than this is a protective stop
  double reactionTime = 0.15;    // s of the stop zone at the current velocities (a scan's age and a cycle)
  double maxFrameJump = 0.5;     // m: a change of map -> odom this large is a relocalisation
  double maxFrameJumpRad = 0.5;  // rad
  // A base that does not follow: odometry this far from the command (m/s, rad/s), for this long (s).
  double baseMismatchV = 0.25;
  double baseMismatchOmega = 0.5;
  double baseMismatchFor = 1.0;
};

/// Odometry as the base sends it: the pose of base_link in odom, the velocities in base_link.
struct OdomSample {
  double stamp = 0.0;  // s, the robot's clock
  core::State state;
};

/// A laser scan's returns in the base frame (the laser's mounting applied), taken at `stamp`.
struct ScanSample {
  double stamp = 0.0;
  std::vector<core::Point2> points;
};

/// Where the robot is tracked, and how far from its reference.
struct TrackingError {
  double crossTrack = 0.0;  // m, left of the reference's heading positive
  double alongTrack = 0.0;  // m, ahead of the reference positive
};

class Controller {
 public:
  explicit Controller(ControllerParams params);

  /// A trajectory in `frame`, received at `now`. Refused (with the reason) when it is malformed, mistimed,
  /// far from the robot, in another frame than the tracking frame, or when the robot cannot be placed in it.
  Expected<void> onTrajectory(TimedTrajectory trajectory, const std::string& frame, double now);
  /// The planner is gone or late (liveliness, deadline): brake until a new trajectory is accepted.
  void onPlannerLost(const std::string& reason) { tracker_.plannerLost(reason); }
  void onOdometry(const OdomSample& odom);
  /// map -> odom from the localization (tf). A jump larger than maxFrameJump brakes the robot to rest.
  void onMapToOdom(const core::Pose2& mapToOdom, double stamp);
  void onScan(ScanSample scan);
  /// Other robots of a shared world, in the tracking frame.
  void setMovers(std::vector<Mover> movers) { movers_ = std::move(movers); }

  /// One control cycle: the velocity command to send.
  core::Velocity step(double now, double dt);

  ControlMode mode() const { return tracker_.mode(); }
  /// Why the robot brakes or stands still (or "tracking").
  const std::string& reason() const;
  std::uint64_t trajectoryId() const { return tracker_.trajectoryId(); }
  std::optional<double> clockOffset() const { return tracker_.clockOffset(); }
  bool clockSkewed() const { return tracker_.clockSkewed(); }
  bool protectiveStopActive() const { return tracker_.protectiveStopActive(); }
  std::uint32_t protectiveStops() const { return protectiveStops_; }
  bool baseFault() const { return !baseFault_.empty(); }
  const core::Velocity& lastCommand() const { return tracker_.lastCommand(); }
  /// The robot in the tracking frame with odometry's velocities; empty until it can be placed.
  std::optional<core::State> robot() const;
  double odomAge(double now) const { return frames_.hasOdometry() ? now - frames_.odometryStamp() : -1.0; }
  double scanAge(double now) const { return scan_ ? now - scan_->stamp : -1.0; }
  TrackingError trackingError() const { return error_; }
  /// Logged once by the caller when it changes: a new protective stop, a base fault, a relocalisation.
  const std::string& notice() const { return notice_; }
  void clearNotice() { notice_.clear(); }

 private:
  /// What keeps the robot from moving at all (no odometry, stale, not placeable), or "".
  std::string blockedReason(double now) const;
  void monitor(const core::State& robot, double now);
  void watchBase(const core::State& robot, double now, double dt);
  void note(const std::string& what) { notice_ = what; }

  ControllerParams params_;
  OnboardController tracker_;
  CollisionMonitor collisionMonitor_;
  core::FrameChain frames_;
  std::optional<ScanSample> scan_;
  std::vector<core::Point2> scanInFrame_;  // the last scan, placed at the odometry pose of its stamp
  bool scanPlaced_ = false;
  std::vector<Mover> movers_;
  double lastIntrusion_ = -1e9;
  std::uint32_t protectiveStops_ = 0;
  bool holdAfterJump_ = false;  // braking for a relocalisation: refuse trajectories until at rest
  std::string blocked_ = "no odometry yet";  // what keeps the robot from moving at all, if anything
  std::string baseFault_;
  double mismatchSince_ = -1.0;
  TrackingError error_;
  std::string notice_;
};

}  // namespace dtrrt::controller
