// Odometry and tf messages <-> the core's planar poses, in one place for every node that places the robot
// (REP 105: map -> odom from a localization, odom -> base_link from the base).
#pragma once

#include <optional>
#include <string>

#include "dtrrt/core/frames.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::runtime {

/// What an odometry message says: the child frame's pose in the parent frame, velocities in the child.
struct OdometryReading {
  double stamp = 0.0;  // s
  core::State state;   // x, y, theta in header.frame_id; v = twist.linear.x, omega = twist.angular.z
  std::string frame;
  std::string childFrame;
};
/// Refuses NaN or infinite values and orientations that are not unit quaternions, naming the field.
Expected<OdometryReading> odometryFromMsg(const msgs::nav_msgs::Odometry& msg);

/// The planar part of a transform (x, y, yaw); refuses NaN and non-unit rotations.
Expected<core::Pose2> planarTransform(const msgs::geometry_msgs::Transform& t);

/// The latest transform parent -> child in a TFMessage, if it holds one (and it is valid).
struct StampedPose {
  core::Pose2 pose;
  double stamp = 0.0;
};
std::optional<Expected<StampedPose>> findTransform(const msgs::tf2_msgs::TFMessage& msg,
                                                   const std::string& parent, const std::string& child);

}  // namespace dtrrt::runtime
