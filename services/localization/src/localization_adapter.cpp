#include "localization_adapter.hpp"

#include "dtrrt/runtime/node_runtime.hpp"

namespace dtrrt::localization {

TruthSample toTruth(const msgs::nav_msgs::Odometry& msg) {
  return {runtime::toNs(msg.header.stamp), msg.pose.pose.position.x, msg.pose.pose.position.y,
          runtime::yawOf(msg.pose.pose.orientation)};
}

msgs::geometry_msgs::PoseWithCovarianceStamped toPoseMessage(const PoseSample& sample,
                                                             std::int64_t stamp_shift_ns) {
  msgs::geometry_msgs::PoseWithCovarianceStamped msg;
  msg.header.stamp = runtime::fromNs(sample.stamp_ns + stamp_shift_ns);
  msg.header.frame_id = sample.frame_id;
  msg.pose.pose.position.x = sample.x;
  msg.pose.pose.position.y = sample.y;
  msg.pose.pose.orientation = runtime::quaternionFromYaw(sample.theta);
  msg.pose.covariance = sample.covariance;
  return msg;
}

PoseSample fromPoseMessage(const msgs::geometry_msgs::PoseWithCovarianceStamped& msg,
                           std::int64_t receive_ns) {
  PoseSample s;
  s.stamp_ns = runtime::toNs(msg.header.stamp);
  s.receive_time_ns = receive_ns;
  s.x = msg.pose.pose.position.x;
  s.y = msg.pose.pose.position.y;
  s.theta = runtime::yawOf(msg.pose.pose.orientation);
  s.covariance = msg.pose.covariance;
  s.frame_id = msg.header.frame_id;
  return s;
}

}  // namespace dtrrt::localization
