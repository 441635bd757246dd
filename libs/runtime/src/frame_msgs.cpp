#include "dtrrt/runtime/frame_msgs.hpp"

#include <cmath>

#include "dtrrt/runtime/node_runtime.hpp"

namespace dtrrt::runtime {

Expected<OdometryReading> odometryFromMsg(const msgs::nav_msgs::Odometry& msg) {
  using R = Expected<OdometryReading>;
  const auto& tw = msg.twist.twist;
  if (!isFinite(msg.pose.pose) || !std::isfinite(tw.linear.x) || !std::isfinite(tw.angular.z)) {
    return R::failure("odometry holds a NaN or infinite value");
  }
  const auto yaw = unitYaw(msg.pose.pose.orientation);
  if (!yaw) return R::failure("odometry " + yaw.error());
  OdometryReading r;
  r.state = {msg.pose.pose.position.x, msg.pose.pose.position.y, *yaw, tw.linear.x, tw.angular.z};
  r.stamp = toSeconds(msg.header.stamp);
  r.frame = msg.header.frame_id;
  r.childFrame = msg.child_frame_id;
  return r;
}

Expected<core::Pose2> planarTransform(const msgs::geometry_msgs::Transform& t) {
  using R = Expected<core::Pose2>;
  if (!std::isfinite(t.translation.x) || !std::isfinite(t.translation.y) || !std::isfinite(t.translation.z)) {
    return R::failure("transform translation holds a NaN or infinite value");
  }
  const auto yaw = unitYaw(t.rotation);
  if (!yaw) return R::failure("transform rotation " + yaw.error());
  return core::Pose2{t.translation.x, t.translation.y, *yaw};
}

std::optional<Expected<StampedPose>> findTransform(const msgs::tf2_msgs::TFMessage& msg,
                                                   const std::string& parent, const std::string& child) {
  std::optional<Expected<StampedPose>> found;
  for (const auto& t : msg.transforms) {
    if (t.header.frame_id != parent || t.child_frame_id != child) continue;
    auto pose = planarTransform(t.transform);
    if (!pose) {
      found = Expected<StampedPose>::failure(parent + " -> " + child + ": " + pose.error());
    } else {
      found = StampedPose{*pose, toSeconds(t.header.stamp)};
    }
  }
  return found;
}

}  // namespace dtrrt::runtime
