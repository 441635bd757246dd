// The QoS that ROS 2 programs offer or ask for, as rmw_fastrtps and rmw_cyclonedds hand it to DDS. Tests and
// tools use them to act as an outsider would (rviz2, nav2's map_server and AMCL, drivers, `ros2 topic echo`).
#pragma once

#include "dtrrt/transport/qos.hpp"

namespace dtrrt::transport::ros2 {

// rclcpp::QoS(10), rmw_qos_profile_default: reliable, volatile, keep-last 10, no deadline, infinite lease.
// rviz2's goal tool publishes goal_pose with it; `ros2 topic echo` subscribes with it.
inline QosSettings defaultProfile() {
  QosSettings q;
  q.reliability = Reliability::kReliable;
  q.durability = Durability::kVolatile;
  q.depth = 10;
  return q;
}

// rclcpp::QoS(KeepLast(1)).transient_local().reliable(): nav2 map_server's map and AMCL's amcl_pose.
inline QosSettings latchedProfile() {
  QosSettings q = defaultProfile();
  q.durability = Durability::kTransientLocal;
  q.depth = 1;
  return q;
}

// rclcpp::SensorDataQoS: best-effort, volatile, keep-last 5 (laser and odometry drivers).
inline QosSettings sensorDataProfile() {
  QosSettings q = defaultProfile();
  q.reliability = Reliability::kBestEffort;
  q.depth = 5;
  return q;
}

}  // namespace dtrrt::transport::ros2
