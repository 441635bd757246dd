#include "sim_adapter.hpp"

#include <cmath>

#include "dtrrt/runtime/node_runtime.hpp"

namespace dtrrt::sim {

msgs::nav_msgs::Odometry toOdometry(const core::State& s, double stamp, const std::string& frame,
                                    const std::string& childFrame) {
  msgs::nav_msgs::Odometry odom;
  odom.header.stamp = toStamp(stamp);
  odom.header.frame_id = frame;
  odom.child_frame_id = childFrame;
  odom.pose.pose.position.x = s.x;
  odom.pose.pose.position.y = s.y;
  odom.pose.pose.orientation = runtime::quaternionFromYaw(s.theta);
  odom.twist.twist.linear.x = s.v;
  odom.twist.twist.angular.z = s.omega;
  return odom;
}

msgs::geometry_msgs::TransformStamped toTransform(const core::State& childPose, double stamp,
                                                  const std::string& parent, const std::string& child) {
  msgs::geometry_msgs::TransformStamped t;
  t.header.stamp = toStamp(stamp);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = childPose.x;
  t.transform.translation.y = childPose.y;
  t.transform.rotation = runtime::quaternionFromYaw(childPose.theta);
  return t;
}

}  // namespace dtrrt::sim
