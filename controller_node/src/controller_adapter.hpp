#pragma once
// The controller's one conversion point between wire types and core types.
#include <string>

#include "controller.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::controller {

TimedTrajectory fromMsg(const msgs::dtrrt_msgs::Trajectory& msg);

/// A scan's finite returns within [range_min, range_max), in the base frame: `laser` is the laser's pose
/// on the base (tf_static base -> laser). Refuses a scan whose angles or range limits are not finite.
Expected<ScanSample> scanFromMsg(const msgs::sensor_msgs::LaserScan& msg, const core::Pose2& laser);

msgs::geometry_msgs::Twist toTwist(const core::Velocity& cmd);
msgs::geometry_msgs::TwistStamped toTwistStamped(const core::Velocity& cmd, double stamp,
                                                 const std::string& frame);

/// The IDL constant of a mode (dtrrt_msgs/ControllerStatus), spelled out: the wire contract does not follow
/// the enum's order.
std::uint8_t toMsgMode(ControlMode mode);

}  // namespace dtrrt::controller
