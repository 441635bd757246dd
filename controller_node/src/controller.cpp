#include "controller.hpp"

#include <fmt/format.h>

#include <cmath>

namespace dtrrt::controller {
namespace {

constexpr double kRestV = 0.01;        // m/s: odometry below this (and no command) is at rest
constexpr double kRestOmega = 0.01;    // rad/s
constexpr double kClearAfter = 0.5;    // s: a stop zone clear for this long releases a protective stop
constexpr double kCommandingV = 0.05;  // m/s (and rad/s below) of command that counts as commanding motion
constexpr double kCommandingOmega = 0.1;

bool atRest(const core::State& s, const core::Velocity& cmd) {
  return cmd.v == 0.0 && cmd.omega == 0.0 && std::abs(s.v) < kRestV && std::abs(s.omega) < kRestOmega;
}

}  // namespace

Controller::Controller(ControllerParams params)
    : params_(std::move(params)),
      tracker_(params_.onboard),
      collisionMonitor_(
          CollisionMonitorParams{params_.onboard.limits, params_.monitorMargin, params_.reactionTime}),
      frames_(params_.trackingFrame == params_.odomFrame) {}

std::optional<core::State> Controller::robot() const {
  return frames_.latest();
}

Expected<void> Controller::onTrajectory(TimedTrajectory trajectory, const std::string& frame, double now) {
  if (frame != params_.trackingFrame) {
    return Error{"trajectory in frame '" + frame + "': this controller tracks in '" + params_.trackingFrame +
                 "' (tracking_frame)"};
  }
  if (const std::string blocked = blockedReason(now); !blocked.empty())
    return Error{"not followed: " + blocked};
  if (holdAfterJump_) return Error{"not followed: braking to rest after a relocalisation"};
  const auto r = robot();
  if (!r) return Error{"not followed: the robot cannot be placed in " + params_.trackingFrame};
  if (auto accepted = tracker_.accept(std::move(trajectory), *r, now); !accepted) return accepted;
  if (!baseFault_.empty()) {
    // A new plan from rest, for a robot at rest, is the retry after a base that did not follow.
    const auto ref = tracker_.reference(now);
    if (!atRest(*r, tracker_.lastCommand()) || !ref || ref->v > kCommandingV) {
      tracker_.stop(baseFault_);
      return Error{"not followed: " + baseFault_};
    }
    baseFault_.clear();
    mismatchSince_ = -1.0;
    note("base fault cleared: following a new plan from rest");
  }
  return {};
}

void Controller::onOdometry(const OdomSample& odom) {
  frames_.addOdometry(odom.stamp, odom.state);
}

void Controller::onMapToOdom(const core::Pose2& mapToOdom, double stamp) {
  if (frames_.mapToOdom() && frames_.odometry()) {
    // How far the robot moves in the tracking frame: a rotation moves it more the further it is from odom's
    // origin.
    const core::Pose2 base = core::poseOf(*frames_.odometry());
    const core::Pose2 before = core::compose(*frames_.mapToOdom(), base),
                      after = core::compose(mapToOdom, base);
    const double d = std::hypot(after.x - before.x, after.y - before.y);
    const double a = std::abs(core::wrapAngle(after.theta - before.theta));
    if (d > params_.maxFrameJump || a > params_.maxFrameJumpRad) {
      const std::string why = fmt::format(
          "map -> odom jumped by {:.2f} m and {:.2f} rad (a relocalisation): braking to rest", d, a);
      tracker_.stop(why);
      holdAfterJump_ = true;
      note(why);
    }
  }
  frames_.setMapToOdom(mapToOdom, stamp);
  scanPlaced_ = false;
}

void Controller::onScan(ScanSample scan) {
  scan_ = std::move(scan);
  scanPlaced_ = false;
}

void Controller::monitor(const core::State& robot, double now) {
  if (!scan_) {
    // Not a stop for something seen: the robot has not moved yet, and does not until the laser is heard.
    tracker_.protectiveStop("collision monitor: no scan yet (on the scan topic)");
    lastIntrusion_ = now;
    return;
  }
  std::string stale;
  if (now - scan_->stamp > params_.scanTimeout) {
    stale = fmt::format("the scan is stale ({:.2f} s old)", now - scan_->stamp);
  }
  if (scan_ && !scanPlaced_) {
    // Where the base was when the scan was taken, then where that is in the tracking frame now.
    const auto at = frames_.at(scan_->stamp, 0.25);
    const core::Pose2 base = at ? *at : core::poseOf(robot);
    scanInFrame_.clear();
    for (const core::Point2& p : scan_->points) {
      const core::Pose2 w = core::compose(base, {p.x, p.y, 0.0});
      scanInFrame_.push_back({w.x, w.y});
    }
    scanPlaced_ = true;
  }
  Intrusion in;
  bool byLaser = false;
  if (stale.empty()) {
    in = collisionMonitor_.check(robot, scanInFrame_,
                                 tracker_.intendedPath(now, collisionMonitor_.horizon(), 0.02));
    byLaser = in.intruded;
  }
  // Another robot is checked against where this one would go if it were not stopped, so that a stop for a
  // robot on a collision course ends only when the course no longer collides, not once this one is at rest.
  if (!in.intruded) {
    in = collisionMonitor_.checkMovers(robot, movers_,
                                       tracker_.pathIfReleased(now, collisionMonitor_.horizon(), 0.02));
  }
  std::string what;
  if (!stale.empty()) {
    what = stale;
  } else if (in.intruded) {
    what = byLaser ? fmt::format("obstacle {:.2f} m away in the stop zone", in.distance)
                   : fmt::format("robot {:.2f} m away on a collision course", in.distance);
  }
  if (!what.empty()) {
    if (!tracker_.protectiveStopActive()) {
      ++protectiveStops_;
      note(
          fmt::format("collision monitor: {} ({:.2f} m at v {:.2f}): braking", what, in.zoneLength, robot.v));
    }
    lastIntrusion_ = now;
    tracker_.protectiveStop("collision monitor: " + what);
  } else if (tracker_.protectiveStopActive() && now - lastIntrusion_ > kClearAfter) {
    // Held a little after the zone clears, so that a flickering beam does not start and stop the robot.
    note("collision monitor: stop zone clear");
    tracker_.clearProtectiveStop();
  }
}

void Controller::watchBase(const core::State& robot, double now, double dt) {
  const core::Velocity& cmd = tracker_.lastCommand();
  const bool commanding = std::abs(cmd.v) > kCommandingV || std::abs(cmd.omega) > kCommandingOmega;
  const bool off = std::abs(robot.v - cmd.v) > params_.baseMismatchV ||
                   std::abs(robot.omega - cmd.omega) > params_.baseMismatchOmega;
  if (!commanding || !off || !baseFault_.empty()) {
    if (baseFault_.empty()) mismatchSince_ = -1.0;
    return;
  }
  if (mismatchSince_ < 0.0) mismatchSince_ = now - dt;
  if (now - mismatchSince_ < params_.baseMismatchFor) return;
  baseFault_ = fmt::format(
      "the base does not follow its commands: commanded v {:.2f} m/s, omega {:.2f} rad/s, odometry says v "
      "{:.2f}, omega {:.2f}, for {:.1f} s (stuck, e-stopped, or cmd_vel on a topic or type it does not "
      "read): "
      "no motion is commanded",
      cmd.v, cmd.omega, robot.v, robot.omega, now - mismatchSince_);
  tracker_.stop(baseFault_);
  note(baseFault_);
}

std::string Controller::blockedReason(double now) const {
  if (!frames_.hasOdometry()) return "no odometry yet";
  if (now - frames_.odometryStamp() > params_.odomTimeout) {
    return fmt::format("odometry is stale ({:.2f} s old, limit {:.2f} s)", now - frames_.odometryStamp(),
                       params_.odomTimeout);
  }
  if (!frames_.placeable()) {
    return "no " + params_.trackingFrame + " -> " + params_.odomFrame +
           " transform yet (tf from the localization): the robot cannot be placed in " +
           params_.trackingFrame;
  }
  return {};
}

core::Velocity Controller::step(double now, double dt) {
  const std::string blocked = blockedReason(now);
  if (!blocked.empty() && blocked_ != blocked && tracker_.trajectoryId() != 0) tracker_.stop(blocked);
  if (!blocked.empty() && blocked_.empty()) note(blocked);
  blocked_ = blocked;
  const auto placed = robot();
  core::State r = placed ? *placed : frames_.odometry().value_or(core::State{});
  if (placed && blocked_.empty()) {
    if (params_.collisionMonitor) monitor(r, now);
    watchBase(r, now, dt);
  }
  if (holdAfterJump_ && atRest(r, tracker_.lastCommand())) holdAfterJump_ = false;
  const core::Velocity cmd = tracker_.update(r, now, dt);
  error_ = {};
  if (const auto ref = tracker_.reference(now); ref && placed) {
    const double dx = r.x - ref->x, dy = r.y - ref->y;
    const double c = std::cos(ref->theta), s = std::sin(ref->theta);
    error_ = {-s * dx + c * dy, c * dx + s * dy};
  }
  return cmd;
}

const std::string& Controller::reason() const {
  return blocked_.empty() ? tracker_.reason() : blocked_;
}

}  // namespace dtrrt::controller
