#pragma once
// The onboard collision monitor: the last line of defence when the link to the planner is lossy or cut, and
// nothing offboard can react to something that steps in front of the robot (Nav2's collision_monitor exists
// for the same reason). The stop zone is the disc of the robot swept along the motion it would make if it
// started braking now: a reaction time at the current velocities (the age of a scan), then braking at the
// limits. While the robot tracks a trajectory, the zone follows the trajectory instead, for the stopping
// distance: where the robot is going, not the arc it would brake on, so that a doorway the plan threads with
// a few centimetres to spare does not stop it. A scan point in the zone, which the motion brings closer, is
// an intrusion: the robot brakes, whatever the planner sends. Points beside a corridor the robot drives along
// are not approached, so they do not stop it.
#include <string>
#include <vector>

#include "dtrrt/core/dynamics.hpp"
#include "dtrrt/core/types.hpp"

namespace dtrrt::controller {

struct CollisionMonitorParams {
  core::RobotLimits limits;
  double margin = 0.05;        ///< m added to the robot radius
  double reactionTime = 0.12;  ///< s at the current velocities before braking starts (scan age + a cycle)
  double step = 0.02;          ///< s between the sampled poses of the swept motion
};

/// Another robot as it reports itself on the fleet topic (a V2V broadcast): pose, velocities and size.
struct Mover {
  core::State state;
  double radius = 0.25;
};

struct Intrusion {
  bool intruded = false;
  double distance = 0.0;    ///< m from the robot centre to the intruding point
  double zoneLength = 0.0;  ///< m the robot would travel before rest
};

class CollisionMonitor {
 public:
  explicit CollisionMonitor(CollisionMonitorParams params) : params_(params) {}

  /// The poses of the stop zone, the first is `robot`: along `intended` (the trajectory ahead, sampled
  /// densely) for the stopping distance from the robot's speed, or, when it is empty, along the braking
  /// motion.
  std::vector<core::State> stopZone(const core::State& robot,
                                    const std::vector<core::State>& intended = {}) const;
  /// Checks obstacle points (world frame) against the stop zone.
  Intrusion check(const core::State& robot, const std::vector<core::Point2>& points,
                  const std::vector<core::State>& intended = {}) const;
  /// Checks other robots, each predicted at its reported velocities, against the robot's own motion (along
  /// `intended`, sampled every `step` s from now, or its braking motion): an intrusion when the two discs
  /// (plus the margin) would touch within the robot's stopping time plus a reaction time and half a second
  /// (at least 1.5 s), and the robots are closing. A laser point is where another robot is; this is where it
  /// is going, which for two robots closing at twice the top speed is the difference between stopping and
  /// contact.
  Intrusion checkMovers(const core::State& robot, const std::vector<Mover>& movers,
                        const std::vector<core::State>& intended = {}) const;
  /// Seconds of trajectory that `intended` must cover to hold the stopping distance at any speed.
  double horizon() const {
    return params_.reactionTime + params_.limits.maxV / params_.limits.maxAccel + 0.5;
  }

 private:
  CollisionMonitorParams params_;
};

/// World-frame points of a laser scan taken at `pose` (finite ranges within [rangeMin, rangeMax) only).
std::vector<core::Point2> scanPoints(const core::State& pose, double angleMin, double angleIncrement,
                                     const std::vector<float>& ranges, double rangeMin, double rangeMax);

}  // namespace dtrrt::controller
