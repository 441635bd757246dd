#include "controller_adapter.hpp"

#include <cmath>

#include "dtrrt/runtime/node_runtime.hpp"

namespace dtrrt::controller {

using runtime::toSeconds;

TimedTrajectory fromMsg(const msgs::dtrrt_msgs::Trajectory& msg) {
  TimedTrajectory out;
  out.start = toSeconds(msg.header.stamp);
  out.id = msg.id;
  out.trajectory.points.reserve(msg.points.size());
  for (const auto& p : msg.points) out.trajectory.points.push_back({p.t, p.x, p.y, p.theta, p.v, p.omega});
  return out;
}

Expected<ScanSample> scanFromMsg(const msgs::sensor_msgs::LaserScan& msg, const core::Pose2& laser) {
  using R = Expected<ScanSample>;
  if (!std::isfinite(msg.angle_min) || !std::isfinite(msg.angle_increment) || !std::isfinite(msg.range_min) ||
      !std::isfinite(msg.range_max)) {
    return R::failure("scan angles or range limits are not finite");
  }
  ScanSample s;
  s.stamp = toSeconds(msg.header.stamp);
  s.points = scanPoints({laser.x, laser.y, laser.theta, 0.0, 0.0}, msg.angle_min, msg.angle_increment,
                        msg.ranges, msg.range_min, msg.range_max);
  return s;
}

msgs::geometry_msgs::Twist toTwist(const core::Velocity& cmd) {
  msgs::geometry_msgs::Twist t;
  t.linear.x = cmd.v;
  t.angular.z = cmd.omega;
  return t;
}

msgs::geometry_msgs::TwistStamped toTwistStamped(const core::Velocity& cmd, double stamp,
                                                 const std::string& frame) {
  msgs::geometry_msgs::TwistStamped t;
  t.header.stamp = runtime::toStamp(stamp);
  t.header.frame_id = frame;
  t.twist = toTwist(cmd);
  return t;
}

std::uint8_t toMsgMode(ControlMode mode) {
  using C = msgs::dtrrt_msgs::ControllerStatus;
  switch (mode) {
    case ControlMode::Idle:
      return C::kIdle;
    case ControlMode::Tracking:
      return C::kTracking;
    case ControlMode::Braking:
      return C::kBraking;
    case ControlMode::Stopped:
      return C::kStopped;
  }
  return C::kIdle;
}

}  // namespace dtrrt::controller
